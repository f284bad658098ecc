// Every printed number of the paper's Tables 2-4, recomputed from the printed summary statistics.
//
// Tolerance: the printed inputs are rounded (means to 3 decimals: +-0.0005; variances to
// integers: +-0.5), so any value in that box could have produced the table. The test evaluates
// each statistic at all 16 corners of the box (the statistics are monotone in each input over
// so small a box) and allows the largest deviation from the centre value, plus half a unit in
// the last digit of the printed output. The t critical values depend on df only: they get the
// printed half unit, and are the known exception (the spreadsheet's inverse t is ~1e-6 off).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

#include "mightysim/stats/paper.hpp"
#include "mightysim/stats/two_sample.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

struct Printed {
  double mean_a, var_a, mean_b, var_b;
  bool welch;
  double f, p_f, f_crit, pooled_var, df, t, p_one, t_crit_one, p_two, t_crit_two;
  // Decimals printed for each output (Excel trims trailing zeros: 0.32531 has 5).
  int dec_f, dec_p_f, dec_f_crit, dec_t, dec_p_one, dec_p_two;
};

constexpr std::array<Printed, 3> kTables = {{
    // Table 2: No Delay vs Delay = 1, Welch.
    {8602.905, 2030651,  8507.866, 2143944,  true, 0.947157, 0.195407, 0.901154, 0, 1999, 1.471676,
     0.070633, 1.645617, 0.141266, 1.961153, 6,    6,        6,        6,        6, 6},
    // Table 3: No Delay vs Delay = 2, pooled.
    {8602.905, 2030651, 8538.431, 2268166,  false,    0.895284, 0.040224,
     0.901154, 2149409, 2000,     0.983846, 0.162655, 1.645617, 0.32531,
     1.961153, 6,       6,        6,        6,        6,        5},
    // Table 4: Delay = 1 vs Delay = 2, Welch.
    {8507.866, 2143944,  8538.431, 2268166,  true, 0.945233, 0.186657, 0.901154, 0, 1998, -0.46038,
     0.322645, 1.645617, 0.64529,  1.961153, 6,    6,        6,        5,        6, 5},
}};

struct Out {
  FTestResult f;
  PooledTTestResult p;
  WelchTTestResult w;
};

Out run(double ma, double va, double mb, double vb) {
  const SampleSummary a{ma, va, 1001};
  const SampleSummary b{mb, vb, 1001};
  return {f_test(a, b), pooled_t_test(a, b), welch_t_test(a, b)};
}

double half_unit(int decimals) {
  return 0.5 * std::pow(10.0, -decimals);
}

// Max |q(corner) - q(centre)| over the 16 corners of the input rounding box.
double input_spread(const Printed& t, const std::function<double(const Out&)>& q) {
  const double centre = q(run(t.mean_a, t.var_a, t.mean_b, t.var_b));
  double spread = 0.0;
  for (int m = 0; m < 16; ++m) {
    const Out o = run(t.mean_a + (m & 1 ? 5e-4 : -5e-4), t.var_a + (m & 2 ? 0.5 : -0.5),
                      t.mean_b + (m & 4 ? 5e-4 : -5e-4), t.var_b + (m & 8 ? 0.5 : -0.5));
    spread = std::max(spread, std::abs(q(o) - centre));
  }
  return spread;
}

void expect_printed(const Printed& t, const char* what, double printed, int decimals,
                    const std::function<double(const Out&)>& q) {
  const double value = q(run(t.mean_a, t.var_a, t.mean_b, t.var_b));
  const double tol = input_spread(t, q) + half_unit(decimals);
  EXPECT_NEAR(value, printed, tol) << what;
  // The tolerance stays meaningful: well below the size of the printed digit that matters.
  EXPECT_LT(tol, 1e-4 * std::max(1.0, std::abs(printed))) << what;
}

TEST(PaperTables, EveryPrintedNumberIsReproduced) {
  for (std::size_t i = 0; i < kTables.size(); ++i) {
    const Printed& t = kTables[i];
    SCOPED_TRACE("Table " + std::to_string(i + 2));
    expect_printed(t, "F", t.f, t.dec_f, [](const Out& o) { return *o.f.f; });
    expect_printed(t, "P(F<=f) one-tail", t.p_f, t.dec_p_f,
                   [](const Out& o) { return *o.f.p_one_tail; });
    expect_printed(t, "F Critical one-tail", t.f_crit, t.dec_f_crit,
                   [](const Out& o) { return *o.f.f_critical_one_tail; });
    // All three F are below 1: ToolPak's lower tail, critical value the 0.05 quantile.
    const Out c = run(t.mean_a, t.var_a, t.mean_b, t.var_b);
    EXPECT_EQ(c.f.tail, Tail::Lower);
    EXPECT_TRUE(testing::RelNear(c.f.f_critical_one_tail, reference::kFQuantile05Df1000, 1e-9));
    if (t.welch) {
      EXPECT_EQ(*c.w.df_rounded, t.df);
      expect_printed(t, "t Stat", t.t, t.dec_t, [](const Out& o) { return *o.w.t; });
      expect_printed(t, "P(T<=t) one-tail", t.p_one, t.dec_p_one,
                     [](const Out& o) { return *o.w.p_one_tail; });
      expect_printed(t, "P(T<=t) two-tail", t.p_two, t.dec_p_two,
                     [](const Out& o) { return *o.w.p_two_tail; });
    } else {
      EXPECT_EQ(c.p.df, t.df);
      expect_printed(t, "Pooled Variance", t.pooled_var, 0,
                     [](const Out& o) { return o.p.pooled_variance; });
      expect_printed(t, "t Stat", t.t, t.dec_t, [](const Out& o) { return *o.p.t; });
      expect_printed(t, "P(T<=t) one-tail", t.p_one, t.dec_p_one,
                     [](const Out& o) { return *o.p.p_one_tail; });
      expect_printed(t, "P(T<=t) two-tail", t.p_two, t.dec_p_two,
                     [](const Out& o) { return *o.p.p_two_tail; });
    }
    // Known exception: t critical values within 1e-5 of the printed ones, and equal to SciPy's.
    const double crit1 = t.welch ? *c.w.t_critical_one_tail : c.p.t_critical_one_tail;
    const double crit2 = t.welch ? *c.w.t_critical_two_tail : c.p.t_critical_two_tail;
    EXPECT_NEAR(crit1, t.t_crit_one, kKnownTCriticalBound);
    EXPECT_NEAR(crit2, t.t_crit_two, kKnownTCriticalBound);
    const double ref1 = t.df == 1998   ? reference::kTQuantile95Df1998
                        : t.df == 1999 ? reference::kTQuantile95Df1999
                                       : reference::kTQuantile95Df2000;
    const double ref2 = t.df == 1998   ? reference::kTQuantile975Df1998
                        : t.df == 1999 ? reference::kTQuantile975Df1999
                                       : reference::kTQuantile975Df2000;
    EXPECT_TRUE(testing::RelNear(crit1, ref1, 1e-12));
    EXPECT_TRUE(testing::RelNear(crit2, ref2, 1e-12));
  }
}

TEST(PaperTables, WelchDfIsRoundedFromUnrounded) {
  // Table 2: Welch-Satterthwaite df = 1998.53 -> 1999; Table 4: 1998.42 -> 1998.
  const Out t2 = run(8602.905, 2030651, 8507.866, 2143944);
  EXPECT_NEAR(*t2.w.df, 1998.528, 1e-3);
  EXPECT_EQ(*t2.w.df_rounded, 1999.0);
  const Out t4 = run(8507.866, 2143944, 8538.431, 2268166);
  EXPECT_NEAR(*t4.w.df, 1998.416, 1e-3);
  EXPECT_EQ(*t4.w.df_rounded, 1998.0);
}

TEST(PaperTables, VerifyPaperPassesWithKnownDifferences) {
  const PaperVerification v = verify_paper();
  EXPECT_TRUE(v.ok);
  int known = 0, match = 0, numeric = 0;
  for (const auto& c : v.checks) {
    SCOPED_TRACE("Table " + std::to_string(c.table) + " " + c.quantity);
    EXPECT_NE(c.status, CheckStatus::Mismatch) << c.printed << " vs " << c.recomputed;
    if (c.status == CheckStatus::KnownDifference) {
      ++known;
      EXPECT_NE(c.quantity.find("t Critical"), std::string::npos);
    }
    if (c.status == CheckStatus::Match) ++match;
    if (c.recomputed_value) ++numeric;
  }
  // Exact quantiles: df 1999 and 2000 differ from 1.645617 and 1.961153 by more than the
  // printed half unit (5e-7); df 1998's one-tail value 1.6456166 rounds to the printed one.
  EXPECT_EQ(known, 5);
  // 3 tables x (F, p, F crit, df, t, p1, t crit 1, p2, t crit 2) + 1 pooled variance.
  EXPECT_EQ(numeric, 28);
  EXPECT_EQ(match + known, static_cast<int>(v.checks.size()));
  EXPECT_EQ(v.checks.size(), 28u + 6u);  // + F and t decision rows
}

TEST(PaperTables, PrintedHalfUnit) {
  EXPECT_DOUBLE_EQ(printed_half_unit("0.947157"), 5e-7);
  EXPECT_DOUBLE_EQ(printed_half_unit("0.32531"), 5e-6);
  EXPECT_DOUBLE_EQ(printed_half_unit("2030651"), 0.5);
  EXPECT_DOUBLE_EQ(printed_half_unit("8602.905"), 5e-4);
}

}  // namespace
}  // namespace mightysim::stats
