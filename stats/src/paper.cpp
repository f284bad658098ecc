#include "mightysim/stats/paper.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "format.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

namespace {

double to_double(std::string_view s) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    throw InputError("paper table: not a number: " + std::string(s));
  }
  return v;
}

std::string g10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The recomputed rows of one table at one point of the input box.
struct Outputs {
  FTestResult f;
  PooledTTestResult pooled;
  WelchTTestResult welch;
};

Outputs compute(double ma, double va, double mb, double vb, std::size_t na, std::size_t nb,
                double alpha) {
  const SampleSummary a{ma, va, na};
  const SampleSummary b{mb, vb, nb};
  return {f_test(a, b, alpha), pooled_t_test(a, b, 0.0, alpha), welch_t_test(a, b, 0.0, alpha)};
}

}  // namespace

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::Match:
      return "match";
    case CheckStatus::KnownDifference:
      return "known difference";
    case CheckStatus::Mismatch:
      return "MISMATCH";
  }
  return "?";
}

double printed_half_unit(std::string_view printed) {
  const auto dot = printed.find('.');
  const int decimals =
      dot == std::string_view::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals);
}

const std::vector<PaperArchitecture>& paper_architectures() {
  static const std::vector<PaperArchitecture> architectures = {
      {"ff", "Feed-Forward", 9671, {"No Delay", "8602.905", "2030651", 1001}},
      {"td1", "Recurrent, Td= 1", 9677, {"Delay = 1", "8507.866", "2143944", 1001}},
      {"td2", "Recurrent, Td= 2", 9676, {"Delay = 2", "8538.431", "2268166", 1001}},
  };
  return architectures;
}

const std::vector<PaperTable>& paper_tables() {
  static const std::vector<PaperTable> tables = [] {
    const PaperSample& no_delay = paper_architectures()[0].curve;
    const PaperSample& delay1 = paper_architectures()[1].curve;
    const PaperSample& delay2 = paper_architectures()[2].curve;
    std::vector<PaperTable> t(3);
    t[0] = {2,
            no_delay,
            delay1,
            "0.947157",
            "0.195407",
            "0.901154",
            "F > F Critical - Unequal Variances",
            TTestKind::Welch,
            std::nullopt,
            "1999",
            "1.471676",
            "0.070633",
            "1.645617",
            "0.141266",
            "1.961153",
            "tStat < tCritical - No Difference"};
    t[1] = {3,
            no_delay,
            delay2,
            "0.895284",
            "0.040224",
            "0.901154",
            "F < F Critical - Equal Variance",
            TTestKind::Pooled,
            "2149409",
            "2000",
            "0.983846",
            "0.162655",
            "1.645617",
            "0.32531",
            "1.961153",
            "tStat < tCritical - No Difference"};
    t[2] = {4,
            delay1,
            delay2,
            "0.945233",
            "0.186657",
            "0.901154",
            "F > F Critical - Unequal Variance",
            TTestKind::Welch,
            std::nullopt,
            "1998",
            "-0.46038",
            "0.322645",
            "1.645617",
            "0.64529",
            "1.961153",
            "t Stat < tCritical - No Difference"};
    return t;
  }();
  return tables;
}

PaperVerification verify_paper(double alpha) {
  PaperVerification v;
  for (const auto& table : paper_tables()) {
    const double ma = to_double(table.a.mean);
    const double va = to_double(table.a.variance);
    const double mb = to_double(table.b.mean);
    const double vb = to_double(table.b.variance);
    const double hm_a = printed_half_unit(table.a.mean);
    const double hv_a = printed_half_unit(table.a.variance);
    const double hm_b = printed_half_unit(table.b.mean);
    const double hv_b = printed_half_unit(table.b.variance);
    const std::size_t na = table.a.n;
    const std::size_t nb = table.b.n;
    const Outputs center = compute(ma, va, mb, vb, na, nb, alpha);
    std::vector<Outputs> corners;
    for (int mask = 0; mask < 16; ++mask) {
      corners.push_back(compute(ma + ((mask & 1) ? hm_a : -hm_a), va + ((mask & 2) ? hv_a : -hv_a),
                                mb + ((mask & 4) ? hm_b : -hm_b), vb + ((mask & 8) ? hv_b : -hv_b),
                                na, nb, alpha));
    }
    const bool welch = table.printed_test == TTestKind::Welch;

    const auto numeric = [&](const std::string& quantity, const std::string& printed,
                             const std::function<double(const Outputs&)>& get,
                             bool t_critical = false) {
      PaperCheck c;
      c.table = table.number;
      c.quantity = quantity;
      c.printed = printed;
      const double p = to_double(printed);
      const double x = get(center);
      double spread = 0.0;
      for (const auto& o : corners) spread = std::max(spread, std::abs(get(o) - x));
      const double tol = spread + printed_half_unit(printed) + 1e-12 * std::max(1.0, std::abs(x));
      c.printed_value = p;
      c.recomputed_value = x;
      c.recomputed = g10(x);
      c.difference = x - p;
      c.tolerance = tol;
      if (std::abs(x - p) <= tol) {
        c.status = CheckStatus::Match;
      } else if (t_critical && std::abs(x - p) <= kKnownTCriticalBound) {
        c.status = CheckStatus::KnownDifference;
        c.comment =
            "known: the spreadsheet's inverse t is about 1e-6 off; the exact quantile is shown";
      } else {
        c.status = CheckStatus::Mismatch;
      }
      v.checks.push_back(std::move(c));
    };

    numeric("F", table.f, [](const Outputs& o) { return *o.f.f; });
    numeric("P(F<=f) one-tail", table.p_f_one_tail,
            [](const Outputs& o) { return *o.f.p_one_tail; });
    numeric("F Critical one-tail", table.f_critical_one_tail,
            [](const Outputs& o) { return *o.f.f_critical_one_tail; });

    {
      // The printed decision line against the paper's literal rule and the correct decision.
      PaperCheck c;
      c.table = table.number;
      c.quantity = "F decision";
      c.printed = table.f_decision;
      const SampleSummary a{ma, va, na};
      const SampleSummary b{mb, vb, nb};
      const auto two =
          choose_t_test(center.f, center.pooled, center.welch, a, b, alpha, VarianceTest::TwoSided);
      const auto one =
          choose_t_test(center.f, center.pooled, center.welch, a, b, alpha, VarianceTest::OneTail);
      const TTestKind literal = *two.paper_rule;
      c.recomputed = std::string(*center.f.f > *center.f.f_critical_one_tail ? "F > F Critical"
                                                                             : "F < F Critical") +
                     " -> paper's rule: " + to_string(literal) + " t-test";
      c.status = literal == table.printed_test ? CheckStatus::Match : CheckStatus::Mismatch;
      c.comment =
          "the printed test follows the paper's rule; correct: " + two.reason + " / " + one.reason;
      v.checks.push_back(std::move(c));
      const auto p_of = [&](TTestKind k) {
        return k == TTestKind::Welch ? *center.welch.p_two_tail : *center.pooled.p_two_tail;
      };
      v.notes.push_back("Table " + std::to_string(table.number) + ": the paper used the " +
                        to_string(table.printed_test) + " t-test (two-tail p = " +
                        detail::g6(p_of(table.printed_test)) + "); the two-sided F-test chooses " +
                        to_string(two.chosen) + " (p = " + detail::g6(p_of(two.chosen)) +
                        "), the one-tail F-test applied correctly chooses " +
                        to_string(one.chosen) + " (p = " + detail::g6(p_of(one.chosen)) + "); " +
                        ((p_of(table.printed_test) < alpha) == (p_of(two.chosen) < alpha) &&
                                 (p_of(table.printed_test) < alpha) == (p_of(one.chosen) < alpha)
                             ? "the conclusion (no difference of means at alpha " +
                                   detail::g6(alpha) + ") is the same"
                             : "the conclusion differs"));
    }

    if (table.pooled_variance) {
      numeric("Pooled Variance", *table.pooled_variance,
              [](const Outputs& o) { return o.pooled.pooled_variance; });
    }
    if (welch) {
      numeric("df", table.df, [](const Outputs& o) { return *o.welch.df_rounded; });
      numeric("t Stat", table.t, [](const Outputs& o) { return *o.welch.t; });
      numeric("P(T<=t) one-tail", table.p_one_tail,
              [](const Outputs& o) { return *o.welch.p_one_tail; });
      numeric(
          "t Critical one-tail", table.t_critical_one_tail,
          [](const Outputs& o) { return *o.welch.t_critical_one_tail; }, true);
      numeric("P(T<=t) two-tail", table.p_two_tail,
              [](const Outputs& o) { return *o.welch.p_two_tail; });
      numeric(
          "t Critical two-tail", table.t_critical_two_tail,
          [](const Outputs& o) { return *o.welch.t_critical_two_tail; }, true);
    } else {
      numeric("df", table.df, [](const Outputs& o) { return o.pooled.df; });
      numeric("t Stat", table.t, [](const Outputs& o) { return *o.pooled.t; });
      numeric("P(T<=t) one-tail", table.p_one_tail,
              [](const Outputs& o) { return *o.pooled.p_one_tail; });
      numeric(
          "t Critical one-tail", table.t_critical_one_tail,
          [](const Outputs& o) { return o.pooled.t_critical_one_tail; }, true);
      numeric("P(T<=t) two-tail", table.p_two_tail,
              [](const Outputs& o) { return *o.pooled.p_two_tail; });
      numeric(
          "t Critical two-tail", table.t_critical_two_tail,
          [](const Outputs& o) { return o.pooled.t_critical_two_tail; }, true);
    }
    {
      PaperCheck c;
      c.table = table.number;
      c.quantity = "t decision";
      c.printed = table.t_decision;
      const double t = welch ? *center.welch.t : *center.pooled.t;
      const double crit =
          welch ? *center.welch.t_critical_two_tail : center.pooled.t_critical_two_tail;
      const bool no_difference = std::abs(t) < crit;
      c.recomputed = no_difference ? "|t| < t Critical two-tail -> no difference"
                                   : "|t| >= t Critical two-tail -> difference";
      const bool printed_no_difference =
          table.t_decision.find("No Difference") != std::string::npos;
      c.status =
          no_difference == printed_no_difference ? CheckStatus::Match : CheckStatus::Mismatch;
      v.checks.push_back(std::move(c));
    }
  }
  for (const auto& c : v.checks) {
    if (c.status == CheckStatus::Mismatch) v.ok = false;
  }
  v.notes.push_back(
      "tolerance = spread of the recomputed value over the 16 corners of the input rounding box "
      "(means +-0.0005, variances +-0.5) + half a unit in the output's last printed digit");
  v.notes.push_back(
      "the paper's 1001 points per sample are per-generation means, which are autocorrelated; "
      "these tests treat them as independent, so their p-values are not valid evidence (see "
      "'stats series' and docs/stats.md)");
  return v;
}

}  // namespace mightysim::stats
