#include "mightysim/stats/two_sample.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "distributions.hpp"
#include "format.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

namespace {

void validate_alpha(double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw InputError("alpha must lie strictly between 0 and 1 (got " + detail::g6(alpha) + ")");
  }
}

void validate_difference(double d) {
  if (!std::isfinite(d)) throw InputError("the hypothesized mean difference must be finite");
}

}  // namespace

double t_quantile(double df, double p) {
  return detail::t_ppf(df, p);
}
double t_upper_tail(double df, double t) {
  return detail::t_sf(df, t);
}

const char* to_string(TTestKind kind) {
  return kind == TTestKind::Pooled ? "pooled" : "welch";
}
const char* to_string(VarianceTest test) {
  return test == VarianceTest::TwoSided ? "two-sided" : "one-tail";
}

FTestResult f_test(const SampleSummary& a, const SampleSummary& b, double alpha) {
  validate(a, "sample A");
  validate(b, "sample B");
  validate_alpha(alpha);
  FTestResult r;
  r.df_a = static_cast<double>(a.n - 1);
  r.df_b = static_cast<double>(b.n - 1);
  r.f_critical_lower = detail::f_ppf(r.df_a, r.df_b, alpha);
  r.f_critical_upper = detail::f_ppf(r.df_a, r.df_b, 1.0 - alpha);
  if (b.variance == 0.0) {
    r.notes.push_back(a.variance == 0.0
                          ? "F-test: both variances are 0, F = 0/0 is undefined"
                          : "F-test: var(B) = 0, F = var(A)/var(B) is infinite (undefined)");
    return r;
  }
  const double f = a.variance / b.variance;
  if (!std::isfinite(f)) {
    r.notes.push_back("F-test: var(A)/var(B) overflows the double range (undefined)");
    return r;
  }
  r.f = f;
  r.p_lower = detail::f_cdf(r.df_a, r.df_b, f);
  r.p_upper = detail::f_sf(r.df_a, r.df_b, f);
  r.tail = f < 1.0 ? Tail::Lower : Tail::Upper;
  r.p_one_tail = *r.tail == Tail::Lower ? *r.p_lower : *r.p_upper;
  r.f_critical_one_tail = *r.tail == Tail::Lower ? r.f_critical_lower : r.f_critical_upper;
  r.p_two_sided = std::min(1.0, 2.0 * std::min(*r.p_lower, *r.p_upper));
  return r;
}

PooledTTestResult pooled_t_test(const SampleSummary& a, const SampleSummary& b,
                                double hypothesized_difference, double alpha) {
  validate(a, "sample A");
  validate(b, "sample B");
  validate_alpha(alpha);
  validate_difference(hypothesized_difference);
  PooledTTestResult r;
  const double na = static_cast<double>(a.n);
  const double nb = static_cast<double>(b.n);
  r.df = na + nb - 2.0;
  r.pooled_variance = ((na - 1.0) * a.variance + (nb - 1.0) * b.variance) / r.df;
  r.mean_difference = a.mean - b.mean;
  r.hypothesized_difference = hypothesized_difference;
  r.t_critical_one_tail = detail::t_ppf(r.df, 1.0 - alpha);
  r.t_critical_two_tail = detail::t_ppf(r.df, 1.0 - alpha / 2.0);
  const double se = std::sqrt(r.pooled_variance * (1.0 / na + 1.0 / nb));
  if (se == 0.0) {
    r.notes.push_back(
        "pooled t-test: both samples have zero variance, the standard error is 0 and t is "
        "undefined");
    return r;
  }
  const double t = (r.mean_difference - hypothesized_difference) / se;
  if (!std::isfinite(t)) {
    r.notes.push_back("pooled t-test: t overflows the double range (undefined)");
    return r;
  }
  r.t = t;
  r.p_one_tail = detail::t_sf(r.df, std::abs(t));
  r.p_two_tail = std::min(1.0, 2.0 * *r.p_one_tail);
  return r;
}

WelchTTestResult welch_t_test(const SampleSummary& a, const SampleSummary& b,
                              double hypothesized_difference, double alpha) {
  validate(a, "sample A");
  validate(b, "sample B");
  validate_alpha(alpha);
  validate_difference(hypothesized_difference);
  WelchTTestResult r;
  const double na = static_cast<double>(a.n);
  const double nb = static_cast<double>(b.n);
  r.mean_difference = a.mean - b.mean;
  r.hypothesized_difference = hypothesized_difference;
  const double sa = a.variance / na;
  const double sb = b.variance / nb;
  const double s = sa + sb;
  if (s == 0.0) {
    r.notes.push_back(
        "Welch t-test: both samples have zero variance, the standard error is 0 and t and "
        "df are undefined");
    return r;
  }
  // Welch-Satterthwaite in shares of the total, which cannot overflow or underflow.
  const double ra = sa / s;
  const double rb = sb / s;
  const double df = 1.0 / (ra * ra / (na - 1.0) + rb * rb / (nb - 1.0));
  r.df = df;
  r.df_rounded = std::max(1.0, std::round(df));
  r.t_critical_one_tail = detail::t_ppf(*r.df_rounded, 1.0 - alpha);
  r.t_critical_two_tail = detail::t_ppf(*r.df_rounded, 1.0 - alpha / 2.0);
  r.t_critical_two_tail_unrounded = detail::t_ppf(df, 1.0 - alpha / 2.0);
  const double t = (r.mean_difference - hypothesized_difference) / std::sqrt(s);
  if (!std::isfinite(t)) {
    r.notes.push_back("Welch t-test: t overflows the double range (undefined)");
    return r;
  }
  r.t = t;
  r.p_one_tail = detail::t_sf(*r.df_rounded, std::abs(t));
  r.p_two_tail = std::min(1.0, 2.0 * *r.p_one_tail);
  r.p_one_tail_unrounded = detail::t_sf(df, std::abs(t));
  r.p_two_tail_unrounded = std::min(1.0, 2.0 * *r.p_one_tail_unrounded);
  return r;
}

std::pair<SampleSummary, SampleSummary> summarize_pair(std::span<const double> a,
                                                       std::span<const double> b) {
  validate_sample(a, "sample A");
  validate_sample(b, "sample B");
  const double shift = a[0];
  return {summarize_shifted(a, shift), summarize_shifted(b, shift)};
}

FTestResult f_test(std::span<const double> a, std::span<const double> b, double alpha) {
  const auto [sa, sb] = summarize_pair(a, b);
  return f_test(sa, sb, alpha);
}

PooledTTestResult pooled_t_test(std::span<const double> a, std::span<const double> b,
                                double hypothesized_difference, double alpha) {
  const auto [sa, sb] = summarize_pair(a, b);
  return pooled_t_test(sa, sb, hypothesized_difference, alpha);
}

WelchTTestResult welch_t_test(std::span<const double> a, std::span<const double> b,
                              double hypothesized_difference, double alpha) {
  const auto [sa, sb] = summarize_pair(a, b);
  return welch_t_test(sa, sb, hypothesized_difference, alpha);
}

TestChoice choose_t_test(const FTestResult& f, const PooledTTestResult& pooled,
                         const WelchTTestResult& welch, const SampleSummary& a,
                         const SampleSummary& b, double alpha, VarianceTest variance_test) {
  validate_alpha(alpha);
  TestChoice c;
  c.variance_test = variance_test;
  const std::string alpha_text = detail::g6(alpha);
  if (f.f) {
    const double p = variance_test == VarianceTest::TwoSided ? *f.p_two_sided : *f.p_one_tail;
    const std::string p_name = variance_test == VarianceTest::TwoSided
                                   ? "two-sided F-test p = "
                                   : "one-tail F-test p (ToolPak, " +
                                         std::string(*f.tail == Tail::Lower ? "lower" : "upper") +
                                         " tail) = ";
    c.variances_unequal = p < alpha;
    c.reason = p_name + detail::g6(p) + (c.variances_unequal ? " < " : " >= ") + "alpha " +
               alpha_text +
               (c.variances_unequal ? ": variances unequal, Welch t-test"
                                    : ": no evidence of unequal variances, pooled t-test");
    // The paper: "F > F Critical - Unequal Variances", whatever the tail.
    c.paper_rule = *f.f > *f.f_critical_one_tail ? TTestKind::Welch : TTestKind::Pooled;
  } else if ((a.variance == 0.0) != (b.variance == 0.0)) {
    c.variances_unequal = true;
    c.reason =
        "one variance is 0 and the other is not: F is undefined but the variances plainly "
        "differ (the F-test rejects in the limit), Welch t-test";
  } else {
    c.variances_unequal = false;
    c.reason =
        "both variances are 0: the F-test is undefined, pooled t-test (t is undefined "
        "either way)";
  }
  c.chosen = c.variances_unequal ? TTestKind::Welch : TTestKind::Pooled;
  const auto p_of = [&](TTestKind k) {
    return k == TTestKind::Welch ? welch.p_two_tail : pooled.p_two_tail;
  };
  if (const auto p = p_of(c.chosen)) c.means_differ = *p < alpha;
  if (c.paper_rule) {
    c.choice_differs = *c.paper_rule != c.chosen;
    const auto p_paper = p_of(*c.paper_rule);
    if (c.means_differ && p_paper) c.conclusion_differs = (*p_paper < alpha) != *c.means_differ;
  }
  return c;
}

}  // namespace mightysim::stats
