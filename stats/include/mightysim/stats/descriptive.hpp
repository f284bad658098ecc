#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mightysim::stats {

// A sample reduced to what the ToolPak tests need. Built from data (summarize) or given
// directly (the paper prints only these; the CLI's --summary-a).
struct SampleSummary {
  double mean = 0.0;
  double variance = 0.0;  // sample variance, divisor n - 1
  std::size_t n = 0;
};

// Throws InputError unless n >= 2, the mean is finite and the variance finite and >= 0.
// `what` names the sample in the message ("sample A").
void validate(const SampleSummary& s, std::string_view what = "sample");

// Throws InputError unless the sample has at least 2 values, all finite.
void validate_sample(std::span<const double> x, std::string_view what = "sample");

// Mean, computed around the first value with compensated (Neumaier) summation so that large
// offsets (values near 1e9) cost no precision.
double mean(std::span<const double> x);

// Mean of x[i] - shift (without adding shift back). Two samples summarized with a common shift
// keep the full precision of their mean difference even when both means are near 1e9, where
// the means themselves are rounded to about 1e-7.
double mean_shifted(std::span<const double> x, double shift);

// Sample variance (divisor n - 1), corrected two-pass algorithm: sum of squared deviations
// from the mean minus the square of the summed deviations over n, which cancels the
// first-order error of the computed mean. Needs n >= 2 (throws InputError).
double variance(std::span<const double> x);

// Quantile by R's default definition (type 7, numpy's "linear"): with the values sorted
// x[0] <= ... <= x[n-1] and h = (n - 1) p, Q(p) = x[floor h] + (h - floor h)(x[floor h + 1] -
// x[floor h]). `sorted` must be sorted ascending and non-empty; 0 <= p <= 1.
double quantile_sorted(std::span<const double> sorted, double p);
double quantile(std::span<const double> x, double p);

struct Descriptive {
  std::size_t n = 0;
  double mean = 0.0;
  double variance = 0.0;  // divisor n - 1
  double sd = 0.0;
  double se = 0.0;  // sd / sqrt(n)
  double min = 0.0;
  double q1 = 0.0;  // type-7 quantiles
  double median = 0.0;
  double q3 = 0.0;
  double max = 0.0;
  double ci_level = 0.95;
  double ci_low = 0.0;  // mean -/+ t(1 - (1 - level)/2, n - 1) * se
  double ci_high = 0.0;
  std::vector<std::string> notes;
};

// Descriptive statistics of a sample of at least 2 finite values (throws InputError).
Descriptive describe(std::span<const double> x, double ci_level = 0.95);

SampleSummary summarize(std::span<const double> x);

// The summary of x - shift (variance unchanged); see mean_shifted.
SampleSummary summarize_shifted(std::span<const double> x, double shift);

}  // namespace mightysim::stats
