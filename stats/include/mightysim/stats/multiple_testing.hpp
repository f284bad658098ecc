#pragma once
#include <optional>
#include <span>
#include <vector>

namespace mightysim::stats {

// Holm-Bonferroni adjusted p-values, in input order (R's p.adjust(method = "holm")): with
// the m p-values sorted ascending p_(1) <= ... <= p_(m), adj_(i) = max over j <= i of
// min(1, (m - j + 1) p_(j)). Throws InputError for a value outside [0, 1] or NaN.
std::vector<double> holm_adjust(std::span<const double> p);

// As above, where undefined p-values stay undefined and do not count in m (as R's NA).
std::vector<std::optional<double>> holm_adjust(std::span<const std::optional<double>> p);

}  // namespace mightysim::stats
