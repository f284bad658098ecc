#include "mightysim/stats/anova.hpp"

#include <string>

#include "distributions.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

WelchAnovaResult welch_anova(std::span<const SampleSummary> groups) {
  if (groups.size() < 2) throw InputError("Welch ANOVA: at least 2 groups are needed");
  for (std::size_t g = 0; g < groups.size(); ++g) {
    validate(groups[g], "group " + std::to_string(g + 1));
  }
  const double k = static_cast<double>(groups.size());
  WelchAnovaResult r;
  r.df1 = k - 1.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].variance == 0.0) {
      r.notes.push_back("Welch ANOVA: group " + std::to_string(g + 1) +
                        " has zero variance, its weight n/s^2 and so F are undefined");
      return r;
    }
  }
  double w_sum = 0.0;
  double wm_sum = 0.0;
  for (const auto& g : groups) {
    const double w = static_cast<double>(g.n) / g.variance;
    w_sum += w;
    wm_sum += w * g.mean;
  }
  const double grand = wm_sum / w_sum;
  double between = 0.0;
  double lambda = 0.0;
  for (const auto& g : groups) {
    const double w = static_cast<double>(g.n) / g.variance;
    const double d = g.mean - grand;
    between += w * d * d;
    const double share = 1.0 - w / w_sum;
    lambda += share * share / static_cast<double>(g.n - 1);
  }
  const double numerator = between / (k - 1.0);
  const double denominator = 1.0 + 2.0 * (k - 2.0) * lambda / (k * k - 1.0);
  r.f = numerator / denominator;
  if (lambda == 0.0) {
    r.notes.push_back("Welch ANOVA: df2 is infinite (undefined)");
    return r;
  }
  r.df2 = (k * k - 1.0) / (3.0 * lambda);
  r.p = detail::f_sf(r.df1, *r.df2, *r.f);
  return r;
}

}  // namespace mightysim::stats
