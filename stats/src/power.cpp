#include "mightysim/stats/power.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "distributions.hpp"
#include "format.hpp"
#include "mightysim/stats/error.hpp"
#include "mightysim/stats/rank_tests.hpp"

namespace mightysim::stats {

namespace {

constexpr double kMaxRuns = 1e9;

// The root of an increasing f on [lo, hi] with f(lo) < 0 <= f(hi), to ~15 significant digits.
template <class F>
double increasing_root(F f, double lo, double hi) {
  std::uintmax_t iterations = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, lo, hi, boost::math::tools::eps_tolerance<double>(50), iterations);
  return (a + b) / 2.0;
}

// z(1 - alpha/2) + z(power): the numerator of the normal-approximation sample sizes.
double z_sum(const PowerOptions& o) {
  return detail::norm_ppf(1.0 - per_comparison_alpha(o) / 2.0) + detail::norm_ppf(o.power);
}

std::size_t runs_to_use(double exact) {
  return exact <= 2.0 ? 2 : static_cast<std::size_t>(std::ceil(exact));
}

void note_mann_whitney_minimum(PowerAnalysis& r) {
  const std::size_t minimum = mann_whitney_minimum_runs(r.alpha_per_comparison);
  if (r.runs < minimum)
    r.notes.push_back("the exact two-sided Mann-Whitney test cannot reject at alpha = " +
                      detail::g6(r.alpha_per_comparison) + " with fewer than " +
                      std::to_string(minimum) + " runs per group, whatever the effect");
}

}  // namespace

const char* to_string(PowerTest test) {
  return test == PowerTest::Welch ? "welch" : "mann-whitney";
}

void check_alpha(double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0))
    throw InputError("alpha must lie strictly between 0 and 1 (got " + detail::g6(alpha) + ")");
}
void check_power(double power) {
  if (!(power > 0.0 && power < 1.0))
    throw InputError("power must lie strictly between 0 and 1 (got " + detail::g6(power) + ")");
}
void check_pairs(std::size_t pairs) {
  if (pairs < 1) throw InputError("the number of pairs must be at least 1 (got 0)");
}
void check_cohen_d(double d) {
  if (!(d > 0.0 && std::isfinite(d)))
    throw InputError("Cohen's d must be positive and finite (got " + detail::g6(d) + ")");
}
void check_a12(double a12) {
  if (!(a12 > 0.0 && a12 < 1.0))
    throw InputError("A12 must lie strictly between 0 and 1 (got " + detail::g6(a12) + ")");
  if (a12 == 0.5) throw InputError("A12 = 0.5 is no effect: no number of runs detects it");
}
void check_runs(double n) {
  if (!(n >= 2.0 && std::isfinite(n)))
    throw InputError("runs per group must be at least 2 (got " + detail::g6(n) + ")");
}

void validate(const PowerOptions& o) {
  check_alpha(o.alpha);
  check_power(o.power);
  check_pairs(o.pairs);
  if (!(o.power > per_comparison_alpha(o)))
    throw InputError("power (" + detail::g6(o.power) + ") must exceed the per-comparison alpha (" +
                     detail::g6(per_comparison_alpha(o)) + ")");
}

double per_comparison_alpha(const PowerOptions& o) {
  return o.alpha / static_cast<double>(o.pairs);
}

double t_test_power(double n, double d, double alpha) {
  check_alpha(alpha);
  if (!(n > 1.0)) throw InputError("t-test power: n must exceed 1 (got " + detail::g6(n) + ")");
  const double df = 2.0 * (n - 1.0);
  return detail::noncentral_t_sf(df, d * std::sqrt(n / 2.0), detail::t_ppf(df, 1.0 - alpha / 2.0));
}

double t_test_runs(double d, const PowerOptions& o) {
  validate(o);
  check_cohen_d(d);
  const double alpha = per_comparison_alpha(o);
  const auto f = [&](double n) { return t_test_power(n, d, alpha) - o.power; };
  if (f(2.0) >= 0.0) return 2.0;
  double hi = 4.0;
  while (f(hi) < 0.0) {
    if (hi >= kMaxRuns)
      throw InputError("Cohen's d = " + detail::g6(d) + " needs more than 1e9 runs per group");
    hi = std::min(2.0 * hi, kMaxRuns);
  }
  return increasing_root(f, hi == 4.0 ? 2.0 : hi / 2.0, hi);
}

double t_test_detectable_d(double n, const PowerOptions& o) {
  validate(o);
  check_runs(n);
  const double alpha = per_comparison_alpha(o);
  // f(0) = alpha/2 - power < 0 (validate: power > alpha).
  const auto f = [&](double d) { return t_test_power(n, d, alpha) - o.power; };
  double hi = 1.0;
  while (f(hi) < 0.0) {
    if (hi > 1e6) throw InputError("no detectable Cohen's d found below 1e6");
    hi *= 2.0;
  }
  return increasing_root(f, hi == 1.0 ? 0.0 : hi / 2.0, hi);
}

double noether_runs(double a12, const PowerOptions& o) {
  validate(o);
  check_a12(a12);
  const double z = z_sum(o);
  return z * z / (6.0 * (a12 - 0.5) * (a12 - 0.5));
}

double noether_detectable_a12_delta(double n, const PowerOptions& o) {
  validate(o);
  check_runs(n);
  return z_sum(o) / std::sqrt(6.0 * n);
}

std::size_t mann_whitney_minimum_runs(double alpha) {
  check_alpha(alpha);
  // The smallest p-value is 2 P(U = 0) = 2 / C(2n, n); C(2n + 2, n + 1) = C(2n, n) (2n + 1)
  // (2n + 2) / (n + 1)^2. Every n here is below 50, where mann_whitney_u uses the exact test.
  double central = 2.0;  // C(2, 1)
  std::size_t n = 1;
  while (2.0 / central > alpha) {
    const double m = static_cast<double>(n);
    central *= (2.0 * m + 1.0) * (2.0 * m + 2.0) / ((m + 1.0) * (m + 1.0));
    ++n;
  }
  return n;
}

double normal_shift_for_a12(double a12) {
  check_a12(a12);
  return std::sqrt(2.0) * detail::norm_ppf(a12);
}

PowerSimulation simulate_mann_whitney_power(std::size_t runs, double a12, double alpha,
                                            std::size_t replicates, Xoshiro256StarStar& rng) {
  check_runs(static_cast<double>(runs));
  check_alpha(alpha);
  if (replicates < 1) throw InputError("the simulation needs at least 1 replicate");
  PowerSimulation s;
  s.runs = runs;
  s.a12 = a12;
  s.shift_d = normal_shift_for_a12(a12);
  s.alpha = alpha;
  s.replicates = replicates;
  std::vector<double> a(runs), b(runs);
  for (std::size_t r = 0; r < replicates; ++r) {
    for (auto& v : a) v = s.shift_d + standard_normal(rng);
    for (auto& v : b) v = standard_normal(rng);
    const auto test = mann_whitney_u(a, b);
    if (test.p_two_sided && *test.p_two_sided <= alpha) ++s.rejections;
  }
  s.power = static_cast<double>(s.rejections) / static_cast<double>(replicates);
  s.standard_error = std::sqrt(s.power * (1.0 - s.power) / static_cast<double>(replicates));
  return s;
}

PowerAnalysis runs_for_effect(PowerTest test, double effect, const PowerOptions& options) {
  PowerAnalysis r;
  r.test = test;
  r.options = options;
  r.alpha_per_comparison = per_comparison_alpha(options);
  r.solve_for_runs = true;
  r.effect = effect;
  if (test == PowerTest::Welch) {
    r.exact_runs = t_test_runs(effect, options);
    if (r.exact_runs == 2.0)
      r.notes.push_back("2 runs per group (the fewest a t-test can use) already give power " +
                        detail::g6(t_test_power(2.0, effect, r.alpha_per_comparison)));
  } else {
    r.exact_runs = noether_runs(effect, options);
  }
  r.runs = runs_to_use(r.exact_runs);
  if (test == PowerTest::MannWhitney) note_mann_whitney_minimum(r);
  return r;
}

PowerAnalysis effect_for_runs(PowerTest test, std::size_t runs, const PowerOptions& options) {
  PowerAnalysis r;
  r.test = test;
  r.options = options;
  r.alpha_per_comparison = per_comparison_alpha(options);
  r.solve_for_runs = false;
  r.exact_runs = static_cast<double>(runs);
  r.runs = runs;
  if (test == PowerTest::Welch) {
    r.effect = t_test_detectable_d(r.exact_runs, options);
  } else {
    const double delta = noether_detectable_a12_delta(r.exact_runs, options);
    r.effect = 0.5 + delta;
    r.effect_low = 0.5 - delta;
    if (delta >= 0.5)
      r.notes.push_back("Noether's formula finds no A12 in (0, 1) detectable with " +
                        std::to_string(runs) + " runs per group");
    note_mann_whitney_minimum(r);
  }
  return r;
}

}  // namespace mightysim::stats
