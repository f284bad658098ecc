#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mightysim/stats/descriptive.hpp"

namespace mightysim::stats {

// Welch's one-way ANOVA (R's oneway.test, var.equal = FALSE). With w_i = n_i / s_i^2,
// W = sum w_i, m = sum w_i mean_i / W, L = sum (1 - w_i / W)^2 / (n_i - 1):
// F = [sum w_i (mean_i - m)^2 / (k - 1)] / [1 + 2 (k - 2) L / (k^2 - 1)],
// df1 = k - 1, df2 = (k^2 - 1) / (3 L). Undefined when a group has zero variance.
struct WelchAnovaResult {
  std::optional<double> f;
  double df1 = 0.0;
  std::optional<double> df2;
  std::optional<double> p;
  std::vector<std::string> notes;
};

WelchAnovaResult welch_anova(std::span<const SampleSummary> groups);

}  // namespace mightysim::stats
