#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mightysim::stats {

// Percentile bootstrap interval of mean(A) - mean(B). Each of the `resamples` replicates
// draws n_A indices into A, then n_B indices into B, with replacement, from one
// Xoshiro256StarStar(seed) stream (uniform_index), and records the difference of the
// resample means. The interval is the type-7 quantiles (1 - level)/2 and 1 - (1 - level)/2 of
// the replicates.
struct BootstrapResult {
  std::size_t resamples = 0;
  std::uint64_t seed = 0;
  double level = 0.95;
  double observed_difference = 0.0;
  double mean_of_replicates = 0.0;
  double standard_error = 0.0;  // sd of the replicates
  double ci_low = 0.0;
  double ci_high = 0.0;
  std::vector<std::string> notes;
};

// Throws InputError for samples with fewer than 2 values, resamples < 2 or a level outside
// (0, 1).
BootstrapResult bootstrap_mean_difference(std::span<const double> a, std::span<const double> b,
                                          std::size_t resamples, std::uint64_t seed,
                                          double level = 0.95);

// The replicates themselves (same stream as above), for tests.
std::vector<double> bootstrap_replicates(std::span<const double> a, std::span<const double> b,
                                         std::size_t resamples, std::uint64_t seed);

}  // namespace mightysim::stats
