#include "mightysim/stats/rank_tests.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "distributions.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::stats {

namespace {

// Sum over tie groups of t^3 - t, for the tie corrections.
double tie_term(std::span<const double> x) {
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  double term = 0.0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const double t = static_cast<double>(j - i);
    term += t * t * t - t;
    i = j;
  }
  return term;
}

// Number of arrangements giving each U = 0 .. m n, for samples of m and n values without ties.
// Recurrence on the largest of the m + n values: it belongs to the first sample (and beats all
// n values of the second) or to the second: c(m, n; k) = c(m - 1, n; k - n) + c(m, n - 1; k).
// Only additions of non-negative numbers, so the counts (up to C(98, 49) ~ 2.5e28) keep full
// relative precision in doubles.
std::vector<double> u_counts(std::size_t m, std::size_t n) {
  std::vector<std::vector<double>> prev(n + 1, std::vector<double>{1.0});
  for (std::size_t i = 1; i <= m; ++i) {
    std::vector<std::vector<double>> cur(n + 1);
    cur[0] = {1.0};
    for (std::size_t j = 1; j <= n; ++j) {
      std::vector<double>& c = cur[j];
      c.assign(i * j + 1, 0.0);
      const std::vector<double>& left = cur[j - 1];  // (i, j - 1)
      const std::vector<double>& up = prev[j];       // (i - 1, j)
      for (std::size_t k = 0; k < left.size(); ++k) c[k] += left[k];
      for (std::size_t k = 0; k < up.size(); ++k) c[k + j] += up[k];
    }
    prev = std::move(cur);
  }
  return prev[n];
}

// u_counts of the last sizes asked for in this thread: a simulation tests many samples of one
// size, and the table costs O(m^2 n^2) to build.
const std::vector<double>& u_counts_cached(std::size_t m, std::size_t n) {
  thread_local std::size_t cached_m = 0, cached_n = 0;
  thread_local std::vector<double> cached;
  if (cached.empty() || cached_m != m || cached_n != n) {
    cached = u_counts(m, n);
    cached_m = m;
    cached_n = n;
  }
  return cached;
}

}  // namespace

const char* to_string(MannWhitneyMethod m) {
  return m == MannWhitneyMethod::Exact ? "exact" : "asymptotic";
}

std::vector<double> midranks(std::span<const double> x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return x[i] < x[j]; });
  std::vector<double> ranks(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && x[order[j]] == x[order[i]]) ++j;
    // Ranks i+1 .. j share their mean.
    const double r = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = r;
    i = j;
  }
  return ranks;
}

double mann_whitney_cdf(double q, std::size_t m, std::size_t n) {
  if (m == 0 || n == 0) throw InputError("Mann-Whitney: empty sample");
  const auto& counts = u_counts_cached(m, n);
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  if (q < 0.0) return 0.0;
  const auto last = static_cast<std::size_t>(std::floor(q));
  double sum = 0.0;
  for (std::size_t k = 0; k <= last && k < counts.size(); ++k) sum += counts[k];
  return sum / total;
}

MannWhitneyResult mann_whitney_u(std::span<const double> a, std::span<const double> b) {
  validate_sample(a, "sample A");
  validate_sample(b, "sample B");
  std::vector<double> all(a.begin(), a.end());
  all.insert(all.end(), b.begin(), b.end());
  const auto ranks = midranks(all);
  const double na = static_cast<double>(a.size());
  const double nb = static_cast<double>(b.size());
  const double rank_sum_a = std::accumulate(ranks.begin(), ranks.begin() + a.size(), 0.0);
  MannWhitneyResult r;
  r.u = rank_sum_a - na * (na + 1.0) / 2.0;
  r.u_b = na * nb - r.u;
  const double ties = tie_term(all);
  r.ties = ties > 0.0;
  const double mu = na * nb / 2.0;
  if (!r.ties && a.size() < 50 && b.size() < 50) {
    r.method = MannWhitneyMethod::Exact;
    const auto& counts = u_counts_cached(a.size(), b.size());
    const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
    const auto u = static_cast<std::size_t>(std::llround(r.u));
    double tail = 0.0;
    if (r.u > mu) {
      for (std::size_t k = u; k < counts.size(); ++k) tail += counts[k];  // P(U >= u)
    } else {
      for (std::size_t k = 0; k <= u; ++k) tail += counts[k];  // P(U <= u)
    }
    r.p_two_sided = std::min(1.0, 2.0 * tail / total);
    return r;
  }
  r.method = MannWhitneyMethod::Asymptotic;
  const double n = na + nb;
  const double var = na * nb / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
  if (!(var > 0.0)) {
    r.notes.push_back(
        "Mann-Whitney: all values are tied, the variance of U is 0 and the p-value undefined");
    return r;
  }
  const double diff = r.u - mu;
  const double correction = diff > 0.0 ? 0.5 : (diff < 0.0 ? -0.5 : 0.0);
  const double z = (diff - correction) / std::sqrt(var);
  r.z = z;
  r.p_two_sided = std::min(1.0, 2.0 * std::min(detail::norm_cdf(z), detail::norm_sf(z)));
  return r;
}

KruskalWallisResult kruskal_wallis(std::span<const std::vector<double>> groups) {
  if (groups.size() < 2) throw InputError("Kruskal-Wallis: at least 2 groups are needed");
  std::vector<double> all;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    validate_sample(groups[g], "group " + std::to_string(g + 1));
    all.insert(all.end(), groups[g].begin(), groups[g].end());
  }
  const auto ranks = midranks(all);
  const double n = static_cast<double>(all.size());
  KruskalWallisResult r;
  r.df = static_cast<double>(groups.size() - 1);
  // sum n_i (mean rank_i - (N + 1) / 2)^2: the same as sum R_i^2 / n_i - N (N + 1)^2 / 4
  // without the cancellation.
  double between = 0.0;
  std::size_t offset = 0;
  for (const auto& g : groups) {
    double sum = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) sum += ranks[offset + i];
    offset += g.size();
    const double ni = static_cast<double>(g.size());
    const double dev = sum / ni - (n + 1.0) / 2.0;
    between += ni * dev * dev;
  }
  const double correction = 1.0 - tie_term(all) / (n * n * n - n);
  if (!(correction > 0.0)) {
    r.notes.push_back("Kruskal-Wallis: all values are tied, H is undefined");
    return r;
  }
  r.h = 12.0 / (n * (n + 1.0)) * between / correction;
  r.p = detail::chi2_sf(r.df, *r.h);
  return r;
}

}  // namespace mightysim::stats
