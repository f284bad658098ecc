#include "mightysim/stats/effect_size.hpp"

#include <algorithm>
#include <cmath>

#include <boost/math/special_functions/gamma.hpp>

#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

std::optional<double> cohen_d(const SampleSummary& a, const SampleSummary& b) {
  validate(a, "sample A");
  validate(b, "sample B");
  const double na = static_cast<double>(a.n);
  const double nb = static_cast<double>(b.n);
  const double pooled = ((na - 1.0) * a.variance + (nb - 1.0) * b.variance) / (na + nb - 2.0);
  if (pooled == 0.0) return std::nullopt;
  const double d = (a.mean - b.mean) / std::sqrt(pooled);
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

double hedges_correction(double df) {
  if (!(df > 1.0)) throw InputError("Hedges' correction needs df > 1");
  // Gamma(df/2) / Gamma((df-1)/2) as one ratio: the two gammas overflow separately for df > 340.
  return boost::math::tgamma_ratio(df / 2.0, (df - 1.0) / 2.0) / std::sqrt(df / 2.0);
}

std::optional<double> hedges_g(const SampleSummary& a, const SampleSummary& b) {
  const auto d = cohen_d(a, b);
  if (!d) return std::nullopt;
  return hedges_correction(static_cast<double>(a.n + b.n - 2)) * *d;
}

double vargha_delaney_a12(std::span<const double> a, std::span<const double> b) {
  validate_sample(a, "sample A");
  validate_sample(b, "sample B");
  // Count with b sorted: for each a, the b values below and equal, by binary search.
  std::vector<double> sorted(b.begin(), b.end());
  std::sort(sorted.begin(), sorted.end());
  double wins = 0.0;
  double ties = 0.0;
  for (double v : a) {
    const auto lo = std::lower_bound(sorted.begin(), sorted.end(), v);
    const auto hi = std::upper_bound(lo, sorted.end(), v);
    wins += static_cast<double>(lo - sorted.begin());
    ties += static_cast<double>(hi - lo);
  }
  return (wins + 0.5 * ties) / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

const char* to_string(Magnitude m) {
  switch (m) {
    case Magnitude::Negligible:
      return "negligible";
    case Magnitude::Small:
      return "small";
    case Magnitude::Medium:
      return "medium";
    case Magnitude::Large:
      return "large";
  }
  return "?";
}

Magnitude a12_magnitude(double a12) {
  const double m = std::max(a12, 1.0 - a12);
  if (m < 0.56) return Magnitude::Negligible;
  if (m < 0.64) return Magnitude::Small;
  if (m < 0.71) return Magnitude::Medium;
  return Magnitude::Large;
}

}  // namespace mightysim::stats
