#include "mightysim/stats/power.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mightysim/stats/error.hpp"
#include "mightysim/stats/random.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

PowerOptions options(double alpha, double power, std::size_t pairs = 1) {
  PowerOptions o;
  o.alpha = alpha;
  o.power = power;
  o.pairs = pairs;
  return o;
}

// R: power.t.test(delta = 0.5, sd = 1, sig.level = 0.05, power = 0.8) gives n = 63.76576 per
// group (the value quoted by issue 13 from R; R is not installed here). R's uniroot stops at
// tol = 1.2e-4, so R's root is good to about 2e-6 relative.
TEST(Power, TTestRunsMatchesR) {
  EXPECT_TRUE(RelNear(t_test_runs(0.5, options(0.05, 0.8)), 63.76576, 5e-6));
}

// R's help page example ?power.t.test: power.t.test(n = 20, delta = 1) gives
// power = 0.8689528 (sd = 1, sig.level = 0.05, two-sided).
TEST(Power, TTestPowerMatchesRsHelpPageExample) {
  EXPECT_TRUE(RelNear(t_test_power(20.0, 1.0, 0.05), 0.8689528, 1e-6));
}

TEST(Power, TTestInverseRoundTrips) {
  const auto o = options(0.05, 0.8);
  const double n = t_test_runs(0.5, o);
  EXPECT_TRUE(RelNear(t_test_detectable_d(n, o), 0.5, 1e-9));
  EXPECT_TRUE(RelNear(t_test_power(n, 0.5, 0.05), 0.8, 1e-12));
  // The other way round, at 30 runs and with 3 pairs (alpha 0.05 / 3 per comparison).
  const auto o3 = options(0.05, 0.8, 3);
  const double d = t_test_detectable_d(30.0, o3);
  EXPECT_TRUE(RelNear(t_test_power(30.0, d, 0.05 / 3.0), 0.8, 1e-12));
  EXPECT_TRUE(RelNear(t_test_runs(d, o3), 30.0, 1e-9));
  // More pairs need a larger effect at the same runs.
  EXPECT_GT(d, t_test_detectable_d(30.0, o));
}

// The golden report's case (3 runs, 3 pairs): d = 4.18396, for which the independent
// quadrature `python3 tests/stats/reference/power_check.py 3,4.183959878481385,0.0166666666667`
// gives power 0.8000011 (its error at df = 4 is about 1e-6), and 30 runs, 1 pair: d = 0.735622,
// power 0.8000000 by the same script.
TEST(Power, TTestDetectableDMatchesAnIndependentQuadrature) {
  EXPECT_TRUE(RelNear(t_test_detectable_d(3.0, options(0.05, 0.8, 3)), 4.183960, 1e-5));
  EXPECT_TRUE(RelNear(t_test_detectable_d(30.0, options(0.05, 0.8)), 0.7356220, 1e-6));
}

TEST(Power, TTestLargeEffectNeedsTheMinimumOfTwoRuns) {
  const auto a = runs_for_effect(PowerTest::Welch, 50.0, options(0.05, 0.8));
  EXPECT_EQ(a.exact_runs, 2.0);
  EXPECT_EQ(a.runs, 2u);
  EXPECT_EQ(a.notes.size(), 1u);
}

// Noether's formula, the worked example of issue 13: A12 = 0.3, alpha = 0.05, power = 0.9.
// By hand: z(0.975) = 1.959964, z(0.9) = 1.281552; (1.959964 + 1.281552)^2 = 3.241516^2 =
// 10.50742; 6 (0.3 - 0.5)^2 = 0.24; n = 10.50742 / 0.24 = 43.781 per group. Python's
// statistics.NormalDist().inv_cdf (an independent quantile) gives 43.7809294.
TEST(Power, NoetherMatchesTheWorkedExample) {
  EXPECT_TRUE(RelNear(noether_runs(0.3, options(0.05, 0.9)), 43.7809294, 1e-7));
  // Symmetric about 0.5.
  EXPECT_TRUE(RelNear(noether_runs(0.7, options(0.05, 0.9)), 43.7809294, 1e-7));
  // Issue 13's figures at 80 % power: about 30, 67 and 364 runs for A12 = 0.71, 0.64, 0.56
  // (the same Python: 29.6632, 66.7422, 363.374).
  const auto o = options(0.05, 0.8);
  EXPECT_TRUE(RelNear(noether_runs(0.71, o), 29.6632, 1e-5));
  EXPECT_TRUE(RelNear(noether_runs(0.64, o), 66.7422, 1e-5));
  EXPECT_TRUE(RelNear(noether_runs(0.56, o), 363.374, 1e-5));
  EXPECT_EQ(runs_for_effect(PowerTest::MannWhitney, 0.3, options(0.05, 0.9)).runs, 44u);
}

TEST(Power, NoetherInverseRoundTrips) {
  const auto o = options(0.05, 0.8);
  // By hand: (1.959964 + 0.841621) / sqrt(6 * 30) = 2.801585 / 13.416408 = 0.208818.
  EXPECT_TRUE(RelNear(noether_detectable_a12_delta(30.0, o), 0.208818, 1e-5));
  const auto a = effect_for_runs(PowerTest::MannWhitney, 30, o);
  EXPECT_TRUE(RelNear(a.effect, 0.708818, 1e-5));
  EXPECT_TRUE(RelNear(a.effect_low, 0.291182, 1e-5));
  EXPECT_TRUE(RelNear(noether_runs(a.effect, o), 30.0, 1e-12));
  EXPECT_TRUE(RelNear(noether_runs(a.effect_low, o), 30.0, 1e-12));
}

TEST(Power, PairsDivideAlpha) {
  const auto o = options(0.05, 0.8, 10);
  EXPECT_DOUBLE_EQ(per_comparison_alpha(o), 0.005);
  EXPECT_TRUE(RelNear(noether_runs(0.3, o), noether_runs(0.3, options(0.005, 0.8)), 1e-15));
  EXPECT_TRUE(RelNear(t_test_runs(0.5, o), t_test_runs(0.5, options(0.005, 0.8)), 1e-12));
}

// 2 / C(2n, n): n = 3 gives 2/20 = 0.1, n = 4 gives 2/70 = 0.0286, n = 5 gives 2/252 = 0.0079.
TEST(Power, MannWhitneyMinimumRuns) {
  EXPECT_EQ(mann_whitney_minimum_runs(0.05), 4u);
  EXPECT_EQ(mann_whitney_minimum_runs(0.1), 3u);
  EXPECT_EQ(mann_whitney_minimum_runs(0.01), 5u);
  // Noether at power 0.5: 1.959964^2 / (6 * 0.49^2) = 3.841459 / 1.4406 = 2.667, so 3 runs,
  // at which the exact test cannot reject at 0.05: a note says so.
  const auto a = runs_for_effect(PowerTest::MannWhitney, 0.99, options(0.05, 0.5));
  EXPECT_TRUE(RelNear(a.exact_runs, 2.666569, 1e-5));
  EXPECT_EQ(a.runs, 3u);
  ASSERT_EQ(a.notes.size(), 1u);
  EXPECT_NE(a.notes[0].find("fewer than 4 runs"), std::string::npos) << a.notes[0];
}

TEST(Power, NormalShiftForA12) {
  // Phi(d / sqrt 2) = A12: A12 = Phi(1/sqrt 2) = 0.760250 for d = 1 (Python NormalDist).
  EXPECT_TRUE(RelNear(normal_shift_for_a12(0.7602499389065233), 1.0, 1e-12));
  EXPECT_TRUE(RelNear(normal_shift_for_a12(0.3), -std::sqrt(2.0) * 0.5244005127080407, 1e-12));
}

TEST(Power, BadInputThrows) {
  EXPECT_THROW(t_test_runs(0.0, options(0.05, 0.8)), InputError);
  EXPECT_THROW(t_test_runs(-1.0, options(0.05, 0.8)), InputError);
  EXPECT_THROW(t_test_runs(0.5, options(1.0, 0.8)), InputError);
  EXPECT_THROW(t_test_runs(0.5, options(0.0, 0.8)), InputError);
  EXPECT_THROW(t_test_runs(0.5, options(0.05, 1.0)), InputError);
  EXPECT_THROW(t_test_runs(0.5, options(0.05, 0.8, 0)), InputError);
  EXPECT_THROW(t_test_runs(0.5, options(0.5, 0.2)), InputError);  // power below alpha
  EXPECT_THROW(noether_runs(0.5, options(0.05, 0.8)), InputError);
  EXPECT_THROW(noether_runs(1.0, options(0.05, 0.8)), InputError);
  EXPECT_THROW(t_test_detectable_d(1.0, options(0.05, 0.8)), InputError);
  EXPECT_THROW(t_test_runs(1e-6, options(0.05, 0.8)), InputError);  // > 1e9 runs
}

// The simulation's standard error at power p and R replicates is sqrt(p (1 - p) / R).
TEST(Power, SimulationIsDeterministicPerSeed) {
  Xoshiro256StarStar r1(11), r2(11), r3(12);
  const auto a = simulate_mann_whitney_power(20, 0.7, 0.05, 300, r1);
  const auto b = simulate_mann_whitney_power(20, 0.7, 0.05, 300, r2);
  const auto c = simulate_mann_whitney_power(20, 0.7, 0.05, 300, r3);
  EXPECT_EQ(a.rejections, b.rejections);
  EXPECT_NE(a.rejections, c.rejections);
  EXPECT_TRUE(RelNear(a.shift_d, std::sqrt(2.0) * 0.5244005127080407, 1e-12));
}

// At the worked example's 44 runs per group (A12 = 0.3, alpha = 0.05) Noether's formula
// predicts power Phi(sqrt(6 * 44) * 0.2 - 1.959964) = Phi(1.289651) = 0.90141 (Python
// NormalDist). With R = 2000 replicates the estimate's standard error is
// sqrt(0.9 * 0.1 / 2000) = 0.0067; the tolerance is 4 of them, 0.027. Noether's formula is a
// normal approximation, conservative for a normal shift: a long run (`mightysim stats power
// --test mann-whitney --effect 0.3 --power 0.9 --simulate 20000 --seed 1`) gives 0.91875 with
// standard error 0.0019, 0.017 above it, inside the tolerance.
TEST(Power, SimulationLandsNearNoethersPower) {
  for (std::uint64_t seed : {1u, 2u}) {
    Xoshiro256StarStar rng(seed);
    const auto s = simulate_mann_whitney_power(44, 0.3, 0.05, 2000, rng);
    EXPECT_NEAR(s.power, 0.90141, 4 * std::sqrt(0.9 * 0.1 / 2000)) << "seed " << seed;
    EXPECT_TRUE(RelNear(s.standard_error, std::sqrt(s.power * (1 - s.power) / 2000), 1e-12));
  }
}

}  // namespace
}  // namespace mightysim::stats
