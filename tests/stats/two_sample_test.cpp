#include "mightysim/stats/two_sample.hpp"

#include <gtest/gtest.h>

#include "mightysim/stats/compare.hpp"
#include "mightysim/stats/effect_size.hpp"
#include "mightysim/stats/error.hpp"
#include "mightysim/stats/rank_tests.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

constexpr double kRtol = 1e-9;

TEST(TwoSample, MatchesSciPyReference) {
  for (const auto& ref : reference::kTwoSample) {
    SCOPED_TRACE(ref.name);
    EXPECT_TRUE(RelNear(summarize(ref.a).mean, ref.mean_a, 1e-14));
    EXPECT_TRUE(RelNear(summarize(ref.a).variance, ref.var_a, 1e-12));
    EXPECT_TRUE(RelNear(summarize(ref.b).mean, ref.mean_b, 1e-14));
    EXPECT_TRUE(RelNear(summarize(ref.b).variance, ref.var_b, 1e-12));
    // The tests on data summarize around a common shift (exact mean difference).
    const auto [a, b] = summarize_pair(ref.a, ref.b);

    const FTestResult f = f_test(ref.a, ref.b, ref.alpha);
    EXPECT_TRUE(RelNear(f.f, ref.f, kRtol));
    EXPECT_EQ(f.df_a, static_cast<double>(ref.a.size() - 1));
    EXPECT_EQ(f.df_b, static_cast<double>(ref.b.size() - 1));
    EXPECT_TRUE(RelNear(f.p_lower, ref.f_p_lower, kRtol));
    EXPECT_TRUE(RelNear(f.p_upper, ref.f_p_upper, kRtol));
    EXPECT_TRUE(RelNear(f.p_two_sided, ref.f_p_two_sided, kRtol));
    EXPECT_TRUE(RelNear(f.f_critical_lower, ref.f_crit_lower, kRtol));
    EXPECT_TRUE(RelNear(f.f_critical_upper, ref.f_crit_upper, kRtol));
    // ToolPak: the tail on F's side.
    if (ref.f < 1.0) {
      EXPECT_EQ(f.tail, Tail::Lower);
      EXPECT_TRUE(RelNear(f.p_one_tail, ref.f_p_lower, kRtol));
      EXPECT_TRUE(RelNear(f.f_critical_one_tail, ref.f_crit_lower, kRtol));
    } else {
      EXPECT_EQ(f.tail, Tail::Upper);
      EXPECT_TRUE(RelNear(f.p_one_tail, ref.f_p_upper, kRtol));
      EXPECT_TRUE(RelNear(f.f_critical_one_tail, ref.f_crit_upper, kRtol));
    }

    const double d0 = ref.hypothesized_difference;
    const PooledTTestResult p = pooled_t_test(ref.a, ref.b, d0, ref.alpha);
    EXPECT_TRUE(RelNear(p.pooled_variance, ref.pooled_variance, 1e-12));
    EXPECT_TRUE(RelNear(p.t, ref.pooled_t, kRtol, 1e-14));
    EXPECT_EQ(p.df, ref.pooled_df);
    EXPECT_TRUE(RelNear(p.p_one_tail, ref.pooled_p_one, kRtol));
    EXPECT_TRUE(RelNear(p.p_two_tail, ref.pooled_p_two, kRtol));
    EXPECT_TRUE(RelNear(p.t_critical_one_tail, ref.pooled_crit_one, kRtol));
    EXPECT_TRUE(RelNear(p.t_critical_two_tail, ref.pooled_crit_two, kRtol));

    const WelchTTestResult w = welch_t_test(ref.a, ref.b, d0, ref.alpha);
    EXPECT_TRUE(RelNear(w.t, ref.welch_t, kRtol, 1e-14));
    EXPECT_TRUE(RelNear(w.df, ref.welch_df, kRtol));
    EXPECT_EQ(w.df_rounded, ref.welch_df_rounded);
    EXPECT_TRUE(RelNear(w.p_one_tail, ref.welch_p_one_rounded, kRtol));
    EXPECT_TRUE(RelNear(w.p_two_tail, ref.welch_p_two_rounded, kRtol));
    EXPECT_TRUE(RelNear(w.t_critical_one_tail, ref.welch_crit_one_rounded, kRtol));
    EXPECT_TRUE(RelNear(w.t_critical_two_tail, ref.welch_crit_two_rounded, kRtol));
    EXPECT_TRUE(RelNear(w.p_two_tail_unrounded, ref.welch_p_two_unrounded, kRtol));

    const MannWhitneyResult mw = mann_whitney_u(ref.a, ref.b);
    EXPECT_EQ(mw.u, ref.mw_u);
    EXPECT_EQ(mw.u_b, static_cast<double>(ref.a.size() * ref.b.size()) - ref.mw_u);
    EXPECT_EQ(mw.method, ref.mw_exact ? MannWhitneyMethod::Exact : MannWhitneyMethod::Asymptotic);
    EXPECT_TRUE(RelNear(mw.p_two_sided, ref.mw_p, kRtol));

    EXPECT_TRUE(RelNear(cohen_d(a, b), ref.cohen_d, kRtol, 1e-15));
    EXPECT_TRUE(RelNear(hedges_g(a, b), ref.hedges_g, kRtol, 1e-15));
    EXPECT_TRUE(RelNear(vargha_delaney_a12(ref.a, ref.b), ref.a12, 1e-15));
  }
}

TEST(TwoSample, SwappingSamplesFlipsTAndInvertsF) {
  for (const auto& ref : reference::kTwoSample) {
    SCOPED_TRACE(ref.name);
    const auto [a, b] = summarize_pair(ref.a, ref.b);
    const auto fab = f_test(a, b);
    const auto fba = f_test(b, a);
    EXPECT_TRUE(RelNear(*fab.f * *fba.f, 1.0, 1e-15));
    EXPECT_TRUE(RelNear(fab.p_two_sided, *fba.p_two_sided, 1e-9));
    if (*fab.f != 1.0) {
      EXPECT_NE(fab.tail, fba.tail);
      EXPECT_TRUE(RelNear(fab.p_one_tail, *fba.p_one_tail, 1e-9));
    }
    const auto pab = pooled_t_test(a, b);
    const auto pba = pooled_t_test(b, a);
    EXPECT_EQ(*pab.t, -*pba.t);
    EXPECT_EQ(pab.p_two_tail, pba.p_two_tail);
    const auto wab = welch_t_test(a, b);
    const auto wba = welch_t_test(b, a);
    EXPECT_EQ(*wab.t, -*wba.t);
    EXPECT_TRUE(RelNear(wab.df, *wba.df, 1e-14));
    const auto mab = mann_whitney_u(ref.a, ref.b);
    const auto mba = mann_whitney_u(ref.b, ref.a);
    EXPECT_EQ(mab.u, mba.u_b);
    EXPECT_TRUE(RelNear(mab.p_two_sided, *mba.p_two_sided, 1e-12));
    EXPECT_TRUE(RelNear(vargha_delaney_a12(ref.a, ref.b), 1.0 - vargha_delaney_a12(ref.b, ref.a),
                        1e-15, 1e-15));
    EXPECT_TRUE(RelNear(cohen_d(a, b), -*cohen_d(b, a), 1e-15, 1e-15));
  }
}

TEST(TwoSample, IdenticalSamplesGiveTZeroAndPOne) {
  const std::vector<double> x = {3.1, 4.7, 2.2, 5.9, 4.0, 3.3};
  const SampleSummary s = summarize(x);
  const auto p = pooled_t_test(s, s);
  const auto w = welch_t_test(s, s);
  EXPECT_EQ(*p.t, 0.0);
  EXPECT_EQ(*p.p_two_tail, 1.0);
  EXPECT_EQ(*p.p_one_tail, 0.5);
  EXPECT_EQ(*w.t, 0.0);
  EXPECT_EQ(*w.p_two_tail, 1.0);
  EXPECT_EQ(*w.p_two_tail_unrounded, 1.0);
  const auto f = f_test(s, s);
  EXPECT_EQ(*f.f, 1.0);
  EXPECT_TRUE(RelNear(f.p_two_sided, 1.0, 1e-12));
  const auto mw = mann_whitney_u(x, x);
  EXPECT_EQ(mw.u, 18.0);
  EXPECT_EQ(*mw.p_two_sided, 1.0);
  EXPECT_EQ(vargha_delaney_a12(x, x), 0.5);
  EXPECT_EQ(*cohen_d(s, s), 0.0);
}

TEST(TwoSample, HypothesizedDifferenceShiftsT) {
  const SampleSummary a{10.0, 4.0, 10};
  const SampleSummary b{7.0, 4.0, 10};
  // se = sqrt(4 (1/10 + 1/10)) = sqrt(0.8); with d0 = 3 the statistic is 0.
  EXPECT_EQ(*pooled_t_test(a, b, 3.0).t, 0.0);
  EXPECT_TRUE(RelNear(pooled_t_test(a, b, 1.0).t, 2.0 / std::sqrt(0.8), 1e-15));
  EXPECT_TRUE(RelNear(welch_t_test(a, b, 1.0).t, 2.0 / std::sqrt(0.8), 1e-15));
  // Equal variances and n: Welch df = 2 (n - 1).
  EXPECT_TRUE(RelNear(welch_t_test(a, b).df, 18.0, 1e-15));
}

TEST(TwoSample, ZeroVarianceIsUndefinedNotGarbage) {
  const SampleSummary constant{5.0, 0.0, 4};
  const SampleSummary other{6.0, 2.0, 5};
  // var(B) = 0: F undefined, t tests still defined.
  const auto f = f_test(other, constant);
  EXPECT_FALSE(f.f);
  EXPECT_FALSE(f.p_one_tail);
  EXPECT_FALSE(f.p_two_sided);
  EXPECT_FALSE(f.notes.empty());
  EXPECT_GT(f.f_critical_upper, 1.0);
  const auto w = welch_t_test(other, constant);
  ASSERT_TRUE(w.t);
  EXPECT_TRUE(RelNear(w.df, 4.0, 1e-15));  // all the variance comes from the 5-value sample
  // var(A) = 0, var(B) > 0: F = 0 is a defined value.
  const auto f0 = f_test(constant, other);
  EXPECT_EQ(*f0.f, 0.0);
  EXPECT_EQ(*f0.p_lower, 0.0);
  EXPECT_EQ(*f0.p_two_sided, 0.0);
  // Both constant: nothing of F or t is defined, with notes.
  const SampleSummary c2{7.0, 0.0, 3};
  const auto ff = f_test(constant, c2);
  const auto pp = pooled_t_test(constant, c2);
  const auto ww = welch_t_test(constant, c2);
  EXPECT_FALSE(ff.f);
  EXPECT_FALSE(pp.t);
  EXPECT_FALSE(pp.p_two_tail);
  EXPECT_FALSE(ww.t);
  EXPECT_FALSE(ww.df);
  EXPECT_FALSE(pp.notes.empty());
  EXPECT_FALSE(ww.notes.empty());
  EXPECT_FALSE(cohen_d(constant, c2));
  EXPECT_FALSE(hedges_g(constant, c2));
}

TEST(TwoSample, BadParametersThrow) {
  const SampleSummary a{1.0, 1.0, 5};
  EXPECT_THROW(f_test(a, a, 0.0), InputError);
  EXPECT_THROW(f_test(a, a, 1.0), InputError);
  EXPECT_THROW(pooled_t_test(a, a, std::nan("")), InputError);
  EXPECT_THROW(welch_t_test(a, SampleSummary{1.0, 1.0, 1}), InputError);
}

TEST(TestChoice, TwoSidedAndOneTailAndPaperRule) {
  // Table 3 of the paper: F = 0.895 < F crit (lower) = 0.901, one-tail p = 0.040.
  const SampleSummary a{8602.905, 2030651, 1001};
  const SampleSummary b{8538.431, 2268166, 1001};
  const auto f = f_test(a, b);
  const auto p = pooled_t_test(a, b);
  const auto w = welch_t_test(a, b);
  const auto two = choose_t_test(f, p, w, a, b, 0.05, VarianceTest::TwoSided);
  EXPECT_FALSE(two.variances_unequal);  // two-sided p = 0.080
  EXPECT_EQ(two.chosen, TTestKind::Pooled);
  EXPECT_EQ(two.paper_rule, TTestKind::Pooled);  // F < F Critical -> "Equal Variance"
  EXPECT_EQ(two.choice_differs, false);
  EXPECT_EQ(two.conclusion_differs, false);
  EXPECT_EQ(two.means_differ, false);
  const auto one = choose_t_test(f, p, w, a, b, 0.05, VarianceTest::OneTail);
  EXPECT_TRUE(one.variances_unequal);  // one-tail p = 0.040 < 0.05
  EXPECT_EQ(one.chosen, TTestKind::Welch);
  EXPECT_EQ(one.choice_differs, true);  // the paper's rule is inverted for F < 1
  EXPECT_EQ(one.conclusion_differs, false);

  // Table 2: F = 0.947 > F crit = 0.901 -> the paper says "Unequal", which is inverted.
  const SampleSummary b2{8507.866, 2143944, 1001};
  const auto f2 = f_test(a, b2);
  const auto c2 = choose_t_test(f2, pooled_t_test(a, b2), welch_t_test(a, b2), a, b2, 0.05,
                                VarianceTest::OneTail);
  EXPECT_FALSE(c2.variances_unequal);
  EXPECT_EQ(c2.chosen, TTestKind::Pooled);
  EXPECT_EQ(c2.paper_rule, TTestKind::Welch);
  EXPECT_EQ(c2.choice_differs, true);

  // F > 1 and significant: the paper's rule and the correct one agree.
  const SampleSummary big{0.0, 9.0, 20};
  const SampleSummary small{0.0, 1.0, 20};
  const auto f3 = f_test(big, small);
  const auto c3 = choose_t_test(f3, pooled_t_test(big, small), welch_t_test(big, small), big, small,
                                0.05, VarianceTest::OneTail);
  EXPECT_EQ(f3.tail, Tail::Upper);
  EXPECT_EQ(c3.chosen, TTestKind::Welch);
  EXPECT_EQ(c3.paper_rule, TTestKind::Welch);
  EXPECT_EQ(c3.choice_differs, false);
}

TEST(TestChoice, UndefinedFStillChooses) {
  const SampleSummary constant{5.0, 0.0, 4};
  const SampleSummary other{6.0, 2.0, 5};
  const auto f = f_test(other, constant);
  const auto c = choose_t_test(f, pooled_t_test(other, constant), welch_t_test(other, constant),
                               other, constant, 0.05, VarianceTest::TwoSided);
  EXPECT_TRUE(c.variances_unequal);
  EXPECT_EQ(c.chosen, TTestKind::Welch);
  EXPECT_FALSE(c.paper_rule);
  EXPECT_FALSE(c.conclusion_differs);
  EXPECT_TRUE(c.means_differ.has_value());
}

}  // namespace
}  // namespace mightysim::stats
