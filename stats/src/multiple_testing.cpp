#include "mightysim/stats/multiple_testing.hpp"

#include <algorithm>
#include <numeric>

#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

std::vector<double> holm_adjust(std::span<const double> p) {
  for (double v : p) {
    if (!(v >= 0.0 && v <= 1.0)) throw InputError("Holm: p-values must lie in [0, 1]");
  }
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adjusted(m);
  double running = 0.0;  // enforces monotonicity in the sorted order
  for (std::size_t rank = 0; rank < m; ++rank) {
    const double factor = static_cast<double>(m - rank);
    running = std::max(running, std::min(1.0, factor * p[order[rank]]));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

std::vector<std::optional<double>> holm_adjust(std::span<const std::optional<double>> p) {
  std::vector<double> defined;
  for (const auto& v : p) {
    if (v) defined.push_back(*v);
  }
  const auto adjusted = holm_adjust(defined);
  std::vector<std::optional<double>> out(p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i]) out[i] = adjusted[k++];
  }
  return out;
}

}  // namespace mightysim::stats
