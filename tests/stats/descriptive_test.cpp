#include "mightysim/stats/descriptive.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "mightysim/stats/error.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

TEST(Descriptive, MatchesReference) {
  for (const auto& ref : reference::kDescriptive) {
    SCOPED_TRACE(ref.name);
    const Descriptive d = describe(ref.x);
    EXPECT_EQ(d.n, ref.x.size());
    EXPECT_TRUE(RelNear(d.mean, ref.mean, 1e-14));
    EXPECT_TRUE(RelNear(d.variance, ref.variance, 1e-12));
    EXPECT_TRUE(RelNear(d.sd, ref.sd, 1e-12));
    EXPECT_TRUE(RelNear(d.se, ref.se, 1e-12));
    EXPECT_EQ(d.min, ref.min);
    EXPECT_EQ(d.max, ref.max);
    EXPECT_TRUE(RelNear(d.q1, ref.q1, 1e-15));
    EXPECT_TRUE(RelNear(d.median, ref.median, 1e-15));
    EXPECT_TRUE(RelNear(d.q3, ref.q3, 1e-15));
    EXPECT_TRUE(RelNear(d.ci_low, ref.ci_low, 1e-12, 1e-12));
    EXPECT_TRUE(RelNear(d.ci_high, ref.ci_high, 1e-12, 1e-12));
    EXPECT_TRUE(d.notes.empty());
  }
}

TEST(Descriptive, VarianceIsStableForLargeOffsets) {
  // 1e9 + k * 1e-3 / 8 for k = 0..7: exactly representable (1e9 needs 30 bits, 2^-13 steps the
  // rest), so the exact variance is known: var of k (= 6) * (1e-3 / 8)^2.
  std::vector<double> x;
  for (int k = 0; k < 8; ++k) x.push_back(1e9 + k * (1.0 / 8192.0));
  const double step = 1.0 / 8192.0;
  EXPECT_TRUE(RelNear(variance(x), 6.0 * step * step, 1e-12));
  EXPECT_TRUE(RelNear(mean(x), 1e9 + 3.5 * step, 1e-16));
  // The naive sum-of-squares formula would give garbage here: check it is not what we do.
  double s = 0, s2 = 0;
  for (double v : x) {
    s += v;
    s2 += v * v;
  }
  const double naive = (s2 - s * s / 8) / 7;
  EXPECT_GT(std::abs(naive - 6.0 * step * step), 1e-3);
}

TEST(Descriptive, QuantileType7ByHand) {
  const std::vector<double> x = {4.0, 1.0, 3.0, 2.0};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(x, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(x, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(quantile(x, 0.9), 3.7);    // h = 2.7
  EXPECT_THROW(quantile(x, 1.5), InputError);
  EXPECT_THROW(quantile(std::vector<double>{}, 0.5), InputError);
}

TEST(Descriptive, ConstantSampleIsDefinedWithNote) {
  const std::vector<double> x = {2.5, 2.5, 2.5};
  const Descriptive d = describe(x);
  EXPECT_EQ(d.variance, 0.0);
  EXPECT_EQ(d.ci_low, 2.5);
  EXPECT_EQ(d.ci_high, 2.5);
  ASSERT_EQ(d.notes.size(), 1u);
}

TEST(Descriptive, TooFewOrNonFiniteValuesThrow) {
  EXPECT_THROW(describe(std::vector<double>{1.0}), InputError);
  EXPECT_THROW(describe(std::vector<double>{}), InputError);
  EXPECT_THROW(describe(std::vector<double>{1.0, std::nan("")}), InputError);
  EXPECT_THROW(describe(std::vector<double>{1.0, HUGE_VAL}), InputError);
  EXPECT_THROW(variance(std::vector<double>{1.0}), InputError);
  try {
    validate_sample(std::vector<double>{1.0}, "sample A");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sample A: 1 value; at least 2 are needed");
  }
}

TEST(Descriptive, SummaryValidation) {
  EXPECT_THROW(validate(SampleSummary{1.0, 1.0, 1}), InputError);
  EXPECT_THROW(validate(SampleSummary{1.0, -1.0, 5}), InputError);
  EXPECT_THROW(validate(SampleSummary{std::nan(""), 1.0, 5}), InputError);
  EXPECT_NO_THROW(validate(SampleSummary{1.0, 0.0, 2}));
}

}  // namespace
}  // namespace mightysim::stats
