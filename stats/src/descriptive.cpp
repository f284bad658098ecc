#include "mightysim/stats/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "distributions.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

namespace {

// Neumaier's compensated sum of x[i] - shift.
double compensated_sum(std::span<const double> x, double shift) {
  double sum = 0.0;
  double c = 0.0;
  for (double v : x) {
    const double d = v - shift;
    const double t = sum + d;
    if (std::abs(sum) >= std::abs(d)) {
      c += (sum - t) + d;
    } else {
      c += (d - t) + sum;
    }
    sum = t;
  }
  return sum + c;
}

}  // namespace

void validate(const SampleSummary& s, std::string_view what) {
  const std::string name(what);
  if (s.n < 2) {
    throw InputError(name + ": n = " + std::to_string(s.n) +
                     "; at least 2 observations are needed");
  }
  if (!std::isfinite(s.mean)) throw InputError(name + ": the mean is not a finite number");
  if (!std::isfinite(s.variance) || s.variance < 0.0) {
    throw InputError(name + ": the variance must be a finite number >= 0");
  }
}

void validate_sample(std::span<const double> x, std::string_view what) {
  const std::string name(what);
  if (x.size() < 2) {
    throw InputError(name + ": " + std::to_string(x.size()) +
                     (x.size() == 1 ? " value" : " values") + "; at least 2 are needed");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError(name + ": value " + std::to_string(i + 1) + " is not a finite number");
    }
  }
}

double mean(std::span<const double> x) {
  if (x.empty()) throw InputError("mean of an empty sample");
  // Summing deviations from the first value keeps the digits that matter when all values
  // share a large offset.
  const double shift = x[0];
  return shift + compensated_sum(x, shift) / static_cast<double>(x.size());
}

double mean_shifted(std::span<const double> x, double shift) {
  if (x.empty()) throw InputError("mean of an empty sample");
  // Around x[0] first, so that the deviations are exact for clustered values.
  return (x[0] - shift) + compensated_sum(x, x[0]) / static_cast<double>(x.size());
}

double variance(std::span<const double> x) {
  if (x.size() < 2) throw InputError("variance: at least 2 values are needed");
  const double m = mean(x);
  double ss = 0.0;
  double c = 0.0;
  double sum_dev = 0.0;
  for (double v : x) {
    const double d = v - m;
    // Compensated sum of squares: the squares are all >= 0, so plain Kahan suffices.
    const double y = d * d - c;
    const double t = ss + y;
    c = (t - ss) - y;
    ss = t;
    sum_dev += d;
  }
  const double n = static_cast<double>(x.size());
  const double var = (ss - sum_dev * sum_dev / n) / (n - 1.0);
  return var < 0.0 ? 0.0 : var;
}

double quantile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw InputError("quantile of an empty sample");
  if (!(p >= 0.0 && p <= 1.0)) throw InputError("quantile: p must lie in [0, 1]");
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = h - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

double quantile(std::span<const double> x, double p) {
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  return quantile_sorted(sorted, p);
}

SampleSummary summarize(std::span<const double> x) {
  validate_sample(x);
  return {mean(x), variance(x), x.size()};
}

SampleSummary summarize_shifted(std::span<const double> x, double shift) {
  validate_sample(x);
  return {mean_shifted(x, shift), variance(x), x.size()};
}

Descriptive describe(std::span<const double> x, double ci_level) {
  validate_sample(x);
  if (!(ci_level > 0.0 && ci_level < 1.0)) {
    throw InputError("confidence level must lie strictly between 0 and 1");
  }
  Descriptive d;
  d.n = x.size();
  d.mean = mean(x);
  d.variance = variance(x);
  d.sd = std::sqrt(d.variance);
  const double n = static_cast<double>(d.n);
  d.se = d.sd / std::sqrt(n);
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  d.min = sorted.front();
  d.max = sorted.back();
  d.q1 = quantile_sorted(sorted, 0.25);
  d.median = quantile_sorted(sorted, 0.5);
  d.q3 = quantile_sorted(sorted, 0.75);
  d.ci_level = ci_level;
  const double half = detail::t_ppf(n - 1.0, 1.0 - (1.0 - ci_level) / 2.0) * d.se;
  d.ci_low = d.mean - half;
  d.ci_high = d.mean + half;
  if (d.variance == 0.0) {
    d.notes.push_back("all values are equal: variance 0, the confidence interval is a point");
  }
  return d;
}

}  // namespace mightysim::stats
