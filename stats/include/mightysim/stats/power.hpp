#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mightysim/stats/random.hpp"

// Power analysis of a two-sided comparison of two groups of equal size n ("runs per group"):
// the runs needed to detect an effect, and the smallest effect the runs detect. docs/stats.md,
// "Power analysis", gives the formulas and their sources.
namespace mightysim::stats {

enum class PowerTest { Welch, MannWhitney };
const char* to_string(PowerTest test);  // "welch" / "mann-whitney"

// alpha is family-wise over `pairs` comparisons; each comparison is planned at alpha / pairs
// (Bonferroni, which is also the first step of Holm: Holm rejects every hypothesis that
// Bonferroni rejects, so the power under Holm is at least the planned one).
struct PowerOptions {
  double alpha = 0.05;
  double power = 0.8;
  std::size_t pairs = 1;
};

// Range checks, each throwing InputError that names the value: 0 < alpha < 1; 0 < power < 1;
// pairs >= 1; d > 0 and finite; 0 < A12 < 1 and A12 != 0.5; runs >= 2 and finite.
void check_alpha(double alpha);
void check_power(double power);
void check_pairs(std::size_t pairs);
void check_cohen_d(double d);
void check_a12(double a12);
void check_runs(double n);
// All of the options, and power > alpha / pairs (below it no effect size is needed).
void validate(const PowerOptions& options);

double per_comparison_alpha(const PowerOptions& options);  // alpha / pairs

// Power of the two-sided two-sample t-test with n runs per group, equal variances (where
// Welch's df equals the pooled 2 (n - 1)) and standardised difference d, as R's power.t.test
// (strict = FALSE): P(T' > t(1 - alpha/2, df)) with T' noncentral t, df = 2 (n - 1) and
// noncentrality d sqrt(n / 2). The rejection in the wrong tail (below alpha / 2) is left out.
double t_test_power(double n, double d, double alpha);

// The continuous n per group at which t_test_power reaches options.power (the root, to full
// precision, of an increasing function of n on [2, 1e9]). Throws InputError when more than 1e9
// runs are needed.
double t_test_runs(double d, const PowerOptions& options);

// The smallest d that n runs per group detect with options.power.
double t_test_detectable_d(double n, const PowerOptions& options);

// Noether's (1987) formula for the Mann-Whitney test with equal groups:
// n = (z(1 - alpha/2) + z(power))^2 / (6 (A12 - 0.5)^2) runs per group.
double noether_runs(double a12, const PowerOptions& options);

// Its inverse: the distance delta = (z(1 - alpha/2) + z(power)) / sqrt(6 n) from 0.5 that n
// runs per group detect: A12 >= 0.5 + delta or A12 <= 0.5 - delta. Can exceed 0.5 for tiny n
// (then no A12 is detectable).
double noether_detectable_a12_delta(double n, const PowerOptions& options);

// The smallest n per group at which the exact two-sided Mann-Whitney test can reject at all at
// alpha (its smallest p-value, 2 / C(2n, n), is <= alpha).
std::size_t mann_whitney_minimum_runs(double alpha);

// The location shift of two unit-variance normal distributions that gives A12:
// A12 = Phi(d / sqrt(2)), so d = sqrt(2) Phi^-1(A12).
double normal_shift_for_a12(double a12);

// A Monte Carlo estimate of the power of the actual test (mann_whitney_u, rank_tests.hpp) at n
// runs per group: each replicate draws sample A from N(d, 1) and sample B from N(0, 1) (n values
// each, A first, standard_normal on `rng`), with d = normal_shift_for_a12(a12), and rejects
// when the two-sided p-value is <= alpha. The estimate is rejections / replicates, with the
// binomial standard error sqrt(p (1 - p) / replicates).
struct PowerSimulation {
  std::size_t runs = 0;
  double a12 = 0.5;
  double shift_d = 0.0;
  double alpha = 0.05;  // per comparison
  std::size_t replicates = 0;
  std::size_t rejections = 0;
  double power = 0.0;
  double standard_error = 0.0;
};

PowerSimulation simulate_mann_whitney_power(std::size_t runs, double a12, double alpha,
                                            std::size_t replicates, Xoshiro256StarStar& rng);

// Everything `mightysim stats power` prints: either the runs for an effect or the effect for
// the runs (the other one of effect / runs is then the computed value).
struct PowerAnalysis {
  PowerTest test = PowerTest::Welch;
  PowerOptions options;
  double alpha_per_comparison = 0.05;
  bool solve_for_runs = true;
  double effect = 0.0;      // Cohen's d (welch) or A12 (mann-whitney); given or the smallest found
  double effect_low = 0.0;  // mann-whitney, runs given: 0.5 - delta (A12 <= it is detected too)
  double exact_runs = 0.0;  // continuous n per group; given or computed
  std::size_t runs = 0;     // runs per group to use: ceil(exact_runs), at least 2
  std::vector<std::string> notes;
};

PowerAnalysis runs_for_effect(PowerTest test, double effect, const PowerOptions& options);
PowerAnalysis effect_for_runs(PowerTest test, std::size_t runs, const PowerOptions& options);

}  // namespace mightysim::stats
