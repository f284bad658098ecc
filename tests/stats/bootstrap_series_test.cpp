#include <gtest/gtest.h>

#include <cmath>

#include "mightysim/stats/bootstrap.hpp"
#include "mightysim/stats/error.hpp"
#include "mightysim/stats/random.hpp"
#include "mightysim/stats/series.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

TEST(Random, SplitMix64PublishedVector) {
  SplitMix64 sm(0);
  EXPECT_EQ(sm.next(), 0xe220a8397b1dcdafULL);
}

// uniform_open01 is (top 53 bits + 0.5) / 2^53 of the next output; standard_normal inverts
// Phi on it, so it is the normal quantile of that number.
TEST(Random, OpenUniformAndNormalDrawsFollowTheEngine) {
  Xoshiro256StarStar rng(42), draws(42), normals(42);
  const double u = (static_cast<double>(reference::kXoshiroSeed42[0] >> 11) + 0.5) * 0x1.0p-53;
  EXPECT_EQ(draws.uniform_open01(), u);
  EXPECT_EQ(rng.next(), reference::kXoshiroSeed42[0]);
  const double z = standard_normal(normals);
  EXPECT_TRUE(RelNear(0.5 * std::erfc(-z / std::sqrt(2.0)), u, 1e-14));  // Phi(z) = u
  // 100000 draws: mean within 4 standard errors (4 / sqrt(1e5) = 0.0126) of 0, variance of 1
  // (its standard error is sqrt(2 / 1e5) = 0.0045).
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = standard_normal(normals);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / 1e5, 0.0, 0.0126);
  EXPECT_NEAR(sum2 / 1e5, 1.0, 4 * 0.0045);
}

TEST(Random, XoshiroMatchesIndependentImplementation) {
  Xoshiro256StarStar rng(42);
  for (auto expected : reference::kXoshiroSeed42) EXPECT_EQ(rng.next(), expected);
  Xoshiro256StarStar idx(7);
  const std::uint64_t ns[] = {1, 2, 3, 7, 10, 1000, (1ULL << 63) + 5, ~0ULL};
  for (std::size_t i = 0; i < std::size(ns); ++i) {
    EXPECT_EQ(idx.uniform_index(ns[i]), reference::kUniformIndexSeed7[i]) << "n = " << ns[i];
  }
  EXPECT_THROW(idx.uniform_index(0), InputError);
}

TEST(Random, UniformIndexCoversRangeEvenly) {
  Xoshiro256StarStar rng(1);
  std::vector<int> counts(6);
  for (int i = 0; i < 60000; ++i) ++counts[rng.uniform_index(6)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);  // ~5 sigma
}

TEST(Bootstrap, MatchesIndependentImplementation) {
  const auto& ref = reference::kTwoSample[0];
  const auto reps = bootstrap_replicates(ref.a, ref.b, 500, 12345);
  ASSERT_EQ(reps.size(), 500u);
  EXPECT_TRUE(RelNear(reps.front(), reference::kBootstrapFirstReplicate, 1e-12));
  EXPECT_TRUE(RelNear(reps.back(), reference::kBootstrapLastReplicate, 1e-12));
  const auto r = bootstrap_mean_difference(ref.a, ref.b, 500, 12345);
  EXPECT_TRUE(RelNear(r.ci_low, reference::kBootstrapCiLow, 1e-12));
  EXPECT_TRUE(RelNear(r.ci_high, reference::kBootstrapCiHigh, 1e-12));
  EXPECT_TRUE(RelNear(r.standard_error, reference::kBootstrapSe, 1e-10));
  EXPECT_TRUE(RelNear(r.observed_difference, ref.mean_a - ref.mean_b, 1e-13));
  EXPECT_FALSE(r.notes.empty());  // fewer than 1000 resamples
}

TEST(Bootstrap, SameSeedSameResultOtherSeedDiffers) {
  const auto& ref = reference::kTwoSample[3];
  const auto r1 = bootstrap_mean_difference(ref.a, ref.b, 2000, 99);
  const auto r2 = bootstrap_mean_difference(ref.a, ref.b, 2000, 99);
  const auto r3 = bootstrap_mean_difference(ref.a, ref.b, 2000, 100);
  EXPECT_EQ(r1.ci_low, r2.ci_low);
  EXPECT_EQ(r1.ci_high, r2.ci_high);
  EXPECT_EQ(r1.standard_error, r2.standard_error);
  EXPECT_NE(r1.ci_low, r3.ci_low);
  EXPECT_NE(r1.ci_high, r3.ci_high);
  EXPECT_LT(r1.ci_low, r1.observed_difference);
  EXPECT_GT(r1.ci_high, r1.observed_difference);
  EXPECT_TRUE(r1.notes.empty());
}

TEST(Bootstrap, BadArgumentsThrow) {
  const std::vector<double> a = {1.0, 2.0, 3.0};
  EXPECT_THROW(bootstrap_mean_difference(a, a, 1, 1), InputError);
  EXPECT_THROW(bootstrap_mean_difference(a, a, 100, 1, 1.0), InputError);
  EXPECT_THROW(bootstrap_mean_difference(a, std::vector<double>{1.0}, 100, 1), InputError);
}

TEST(Series, MatchesReference) {
  for (const auto& ref : reference::kSeries) {
    SCOPED_TRACE(ref.name);
    const auto r = analyze_series(ref.x);
    EXPECT_EQ(r.n, ref.x.size());
    EXPECT_TRUE(RelNear(r.lag1_autocorrelation, ref.r1, 1e-12));
    EXPECT_TRUE(RelNear(r.effective_sample_size, ref.n_eff, 1e-11));
  }
}

TEST(Series, StronglyCorrelatedSeriesHasFewEffectiveSamples) {
  std::vector<double> x;
  for (int i = 0; i < 1001; ++i) x.push_back(8000.0 + 0.6 * i);  // a rising mean curve
  const auto r = analyze_series(x);
  ASSERT_TRUE(r.effective_sample_size);
  EXPECT_GT(*r.lag1_autocorrelation, 0.99);
  EXPECT_LT(*r.effective_sample_size, 5.0);
}

TEST(Series, ConstantSeriesIsUndefined) {
  const auto r = analyze_series(std::vector<double>{4.0, 4.0, 4.0});
  EXPECT_FALSE(r.lag1_autocorrelation);
  EXPECT_FALSE(r.effective_sample_size);
  EXPECT_FALSE(r.notes.empty());
  EXPECT_THROW(analyze_series(std::vector<double>{1.0}), InputError);
}

TEST(Series, NegativeAutocorrelationIsNoted) {
  const auto r = analyze_series(std::vector<double>{1.0, 3.0, 1.5, 2.75, 0.5, 3.25, 1.0, 2.5});
  EXPECT_GT(*r.effective_sample_size, 8.0);
  EXPECT_FALSE(r.notes.empty());
}

}  // namespace
}  // namespace mightysim::stats
