#pragma once
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mightysim/stats/descriptive.hpp"

// The three tests of the paper's Tables 2-4 in the Excel Analysis ToolPak's conventions.
// Every difference is A minus B. Undefined values are empty optionals with a note saying why.
namespace mightysim::stats {

enum class Tail { Lower, Upper };

// F-Test Two-Sample for Variances. F = var(A) / var(B) with (n_A - 1, n_B - 1) df.
struct FTestResult {
  std::optional<double> f;
  double df_a = 0.0;
  double df_b = 0.0;
  // ToolPak convention: the tail on the side of F. F < 1: lower tail, P(F <= f), and the
  // critical value is the alpha quantile; F >= 1: upper tail, P(F >= f), critical value the
  // 1 - alpha quantile.
  std::optional<Tail> tail;
  std::optional<double> p_one_tail;
  std::optional<double> f_critical_one_tail;
  double f_critical_lower = 0.0;  // alpha quantile
  double f_critical_upper = 0.0;  // 1 - alpha quantile
  std::optional<double> p_lower;
  std::optional<double> p_upper;
  // R's var.test: 2 * min(P(F <= f), P(F >= f)).
  std::optional<double> p_two_sided;
  std::vector<std::string> notes;
};

FTestResult f_test(const SampleSummary& a, const SampleSummary& b, double alpha = 0.05);

// t-Test: Two-Sample Assuming Equal Variances. Pooled variance
// sp2 = ((n_A - 1) var A + (n_B - 1) var B) / (n_A + n_B - 2), t = (mean A - mean B - d0) /
// sqrt(sp2 (1/n_A + 1/n_B)), df = n_A + n_B - 2.
// ToolPak's "P(T<=t) one-tail" is P(T >= |t|); "two-tail" is twice that.
struct PooledTTestResult {
  std::optional<double> t;
  double df = 0.0;
  double pooled_variance = 0.0;
  double mean_difference = 0.0;  // mean A - mean B
  double hypothesized_difference = 0.0;
  std::optional<double> p_one_tail;
  std::optional<double> p_two_tail;
  double t_critical_one_tail = 0.0;  // t quantile at 1 - alpha
  double t_critical_two_tail = 0.0;  // t quantile at 1 - alpha / 2
  std::vector<std::string> notes;
};

PooledTTestResult pooled_t_test(const SampleSummary& a, const SampleSummary& b,
                                double hypothesized_difference = 0.0, double alpha = 0.05);

// t-Test: Two-Sample Assuming Unequal Variances (Welch). t = (mean A - mean B - d0) /
// sqrt(var A / n_A + var B / n_B), Welch-Satterthwaite df. As ToolPak does, the p-values and
// critical values are computed with the df rounded to the nearest integer (halves away from
// zero); the *_unrounded values use the exact df, as R's t.test does.
struct WelchTTestResult {
  std::optional<double> t;
  std::optional<double> df;  // unrounded
  std::optional<double> df_rounded;
  double mean_difference = 0.0;
  double hypothesized_difference = 0.0;
  std::optional<double> p_one_tail;
  std::optional<double> p_two_tail;
  std::optional<double> t_critical_one_tail;
  std::optional<double> t_critical_two_tail;
  std::optional<double> p_one_tail_unrounded;
  std::optional<double> p_two_tail_unrounded;
  std::optional<double> t_critical_two_tail_unrounded;
  std::vector<std::string> notes;
};

WelchTTestResult welch_t_test(const SampleSummary& a, const SampleSummary& b,
                              double hypothesized_difference = 0.0, double alpha = 0.05);

// The same tests on data. The samples are summarized with a common shift (the first value of
// A), so that the mean difference keeps its precision for values with a large common offset.
FTestResult f_test(std::span<const double> a, std::span<const double> b, double alpha = 0.05);
PooledTTestResult pooled_t_test(std::span<const double> a, std::span<const double> b,
                                double hypothesized_difference = 0.0, double alpha = 0.05);
WelchTTestResult welch_t_test(std::span<const double> a, std::span<const double> b,
                              double hypothesized_difference = 0.0, double alpha = 0.05);

// Summaries of a and b around their common shift (see mean_shifted); validates both samples.
std::pair<SampleSummary, SampleSummary> summarize_pair(std::span<const double> a,
                                                       std::span<const double> b);

// Student t quantile and upper tail, exposed for the paper check and the tests.
double t_quantile(double df, double p);
double t_upper_tail(double df, double t);

enum class VarianceTest {
  TwoSided,  // reject equal variances when the two-sided p < alpha (the proper test)
  OneTail,   // the paper's comparison applied correctly: ToolPak one-tail p < alpha
};

enum class TTestKind { Pooled, Welch };

const char* to_string(TTestKind kind);     // "pooled" / "welch"
const char* to_string(VarianceTest test);  // "two-sided" / "one-tail"

struct TestChoice {
  VarianceTest variance_test = VarianceTest::TwoSided;
  bool variances_unequal = false;
  TTestKind chosen = TTestKind::Pooled;
  // The paper's literal rule: "F > F Critical - Unequal Variances" (Welch), else pooled. It
  // is inverted when F < 1 (F above the lower critical value is no evidence of unequal
  // variances). Empty when F is undefined.
  std::optional<TTestKind> paper_rule;
  std::optional<bool> choice_differs;
  // Whether "means differ at alpha" (two-tail p < alpha of the chosen test) changes between
  // the chosen test and the paper rule's test; empty when either p is undefined.
  std::optional<bool> conclusion_differs;
  std::optional<bool> means_differ;  // chosen test's two-tail p < alpha
  std::string reason;
};

// The F-test decides: variances count as unequal only when it rejects at alpha (then Welch).
// When F is undefined because exactly one variance is zero, the variances are unequal (the
// F-test rejects in the limit); when both are zero, pooled (the t statistic is undefined in
// both tests anyway).
TestChoice choose_t_test(const FTestResult& f, const PooledTTestResult& pooled,
                         const WelchTTestResult& welch, const SampleSummary& a,
                         const SampleSummary& b, double alpha, VarianceTest variance_test);

}  // namespace mightysim::stats
