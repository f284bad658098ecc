#include "mightysim/stats/bootstrap.hpp"

#include <algorithm>
#include <cmath>

#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/error.hpp"
#include "mightysim/stats/random.hpp"

namespace mightysim::stats {

std::vector<double> bootstrap_replicates(std::span<const double> a, std::span<const double> b,
                                         std::size_t resamples, std::uint64_t seed) {
  validate_sample(a, "sample A");
  validate_sample(b, "sample B");
  if (resamples < 2) throw InputError("bootstrap: at least 2 resamples are needed");
  Xoshiro256StarStar rng(seed);
  std::vector<double> ra(a.size());
  std::vector<double> rb(b.size());
  std::vector<double> out;
  out.reserve(resamples);
  for (std::size_t r = 0; r < resamples; ++r) {
    for (auto& v : ra) v = a[rng.uniform_index(a.size())];
    for (auto& v : rb) v = b[rng.uniform_index(b.size())];
    // Around a common shift, as the tests do, for values with a large common offset.
    out.push_back(mean_shifted(ra, a[0]) - mean_shifted(rb, a[0]));
  }
  return out;
}

BootstrapResult bootstrap_mean_difference(std::span<const double> a, std::span<const double> b,
                                          std::size_t resamples, std::uint64_t seed, double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw InputError("bootstrap: the confidence level must lie strictly between 0 and 1");
  }
  auto reps = bootstrap_replicates(a, b, resamples, seed);
  BootstrapResult r;
  r.resamples = resamples;
  r.seed = seed;
  r.level = level;
  r.observed_difference = mean_shifted(a, a[0]) - mean_shifted(b, a[0]);
  r.mean_of_replicates = mean(reps);
  r.standard_error = std::sqrt(variance(reps));
  std::sort(reps.begin(), reps.end());
  r.ci_low = quantile_sorted(reps, (1.0 - level) / 2.0);
  r.ci_high = quantile_sorted(reps, 1.0 - (1.0 - level) / 2.0);
  if (resamples < 1000) {
    r.notes.push_back("bootstrap: fewer than 1000 resamples, the interval ends are imprecise");
  }
  return r;
}

}  // namespace mightysim::stats
