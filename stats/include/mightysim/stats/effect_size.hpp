#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mightysim/stats/descriptive.hpp"

namespace mightysim::stats {

// Cohen's d = (mean A - mean B) / sp with sp the pooled sd (df n_A + n_B - 2). Empty when
// sp = 0.
std::optional<double> cohen_d(const SampleSummary& a, const SampleSummary& b);

// Hedges' exact small-sample correction J(df) = Gamma(df/2) / (sqrt(df/2) Gamma((df-1)/2))
// with df = n_A + n_B - 2 (not the 1 - 3/(4 df - 1) approximation).
double hedges_correction(double df);

// Hedges' g = J(n_A + n_B - 2) * d.
std::optional<double> hedges_g(const SampleSummary& a, const SampleSummary& b);

// Vargha-Delaney A12 = P(a > b) + 0.5 P(a = b) over all pairs.
double vargha_delaney_a12(std::span<const double> a, std::span<const double> b);

enum class Magnitude { Negligible, Small, Medium, Large };
const char* to_string(Magnitude m);

// Vargha and Delaney's thresholds on max(A12, 1 - A12): < 0.56 negligible, < 0.64 small,
// < 0.71 medium, otherwise large.
Magnitude a12_magnitude(double a12);

}  // namespace mightysim::stats
