#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mightysim::stats {

// Lag-1 autocorrelation of a series (the ACF estimator of R's acf):
// r1 = sum_{t<n} (x_t - m)(x_{t+1} - m) / sum_t (x_t - m)^2,
// and the AR(1) effective sample size n_eff = n (1 - r1) / (1 + r1): about how many
// independent observations the n correlated points are worth for estimating the mean.
struct SeriesResult {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> lag1_autocorrelation;
  std::optional<double> effective_sample_size;
  std::vector<std::string> notes;
};

SeriesResult analyze_series(std::span<const double> x);

}  // namespace mightysim::stats
