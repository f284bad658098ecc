#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mightysim::stats {

enum class MannWhitneyMethod { Exact, Asymptotic };
const char* to_string(MannWhitneyMethod m);  // "exact" / "asymptotic"

// Mann-Whitney U (Wilcoxon rank-sum), two-sided. u is the U of sample A: the pairs (a, b)
// with a > b plus half the ties. As R's wilcox.test decides: exact null distribution when
// there are no ties and both samples have fewer than 50 values (p = min(1, 2 P(U <= u)) for
// u <= n_A n_B / 2, else min(1, 2 P(U >= u))); otherwise the normal approximation with the
// tie-corrected variance and a continuity correction of 0.5 towards the mean.
struct MannWhitneyResult {
  double u = 0.0;
  double u_b = 0.0;  // n_A n_B - u
  MannWhitneyMethod method = MannWhitneyMethod::Exact;
  bool ties = false;
  std::optional<double> z;  // asymptotic only
  std::optional<double> p_two_sided;
  std::vector<std::string> notes;
};

MannWhitneyResult mann_whitney_u(std::span<const double> a, std::span<const double> b);

// P(U <= q) under H0 for samples of sizes m and n without ties (R's pwilcox).
double mann_whitney_cdf(double q, std::size_t m, std::size_t n);

// Kruskal-Wallis H across k >= 2 groups, tie-corrected:
// H = (12 / (N (N + 1)) sum R_i^2 / n_i - 3 (N + 1)) / (1 - sum (t^3 - t) / (N^3 - N)),
// chi-squared with k - 1 df.
struct KruskalWallisResult {
  std::optional<double> h;
  double df = 0.0;
  std::optional<double> p;
  std::vector<std::string> notes;
};

KruskalWallisResult kruskal_wallis(std::span<const std::vector<double>> groups);

// Mid-ranks (1-based; ties get the mean of their ranks) of the values, in input order.
std::vector<double> midranks(std::span<const double> x);

}  // namespace mightysim::stats
