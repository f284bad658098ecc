#include <gtest/gtest.h>

#include "mightysim/stats/anova.hpp"
#include "mightysim/stats/effect_size.hpp"
#include "mightysim/stats/error.hpp"
#include "mightysim/stats/multiple_testing.hpp"
#include "mightysim/stats/two_sample.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

std::vector<SampleSummary> summaries(const std::vector<std::vector<double>>& groups) {
  std::vector<SampleSummary> out;
  for (const auto& g : groups) out.push_back(summarize(g));
  return out;
}

TEST(WelchAnova, MatchesReference) {
  for (const auto& ref : reference::kWelchAnova) {
    SCOPED_TRACE(ref.name);
    const auto r = welch_anova(summaries(ref.groups));
    EXPECT_TRUE(RelNear(r.f, ref.f, 1e-9));
    EXPECT_EQ(r.df1, ref.df1);
    EXPECT_TRUE(RelNear(r.df2, ref.df2, 1e-9));
    EXPECT_TRUE(RelNear(r.p, ref.p, 1e-9));
  }
}

TEST(WelchAnova, TwoGroupsIsWelchTSquared) {
  const auto& ref = reference::kTwoSample[0];
  const auto a = summarize(ref.a);
  const auto b = summarize(ref.b);
  const std::vector<SampleSummary> g = {a, b};
  const auto r = welch_anova(g);
  const auto w = welch_t_test(a, b);
  EXPECT_TRUE(RelNear(r.f, *w.t * *w.t, 1e-12));
  EXPECT_TRUE(RelNear(r.df2, *w.df, 1e-12));
  EXPECT_TRUE(RelNear(r.p, *w.p_two_tail_unrounded, 1e-10));
}

TEST(WelchAnova, ZeroVarianceGroupIsUndefined) {
  const std::vector<SampleSummary> g = {{1.0, 1.0, 5}, {2.0, 0.0, 5}, {3.0, 1.0, 5}};
  const auto r = welch_anova(g);
  EXPECT_FALSE(r.f);
  EXPECT_FALSE(r.p);
  EXPECT_FALSE(r.notes.empty());
  EXPECT_THROW(welch_anova(std::vector<SampleSummary>{{1.0, 1.0, 5}}), InputError);
}

TEST(EffectSize, HedgesCorrectionIsExactGamma) {
  // J(2) = Gamma(1) / (1 * Gamma(1/2)) = 1 / sqrt(pi).
  EXPECT_TRUE(RelNear(hedges_correction(2.0), 1.0 / std::sqrt(M_PI), 1e-15));
  // J(4) = Gamma(2) / (sqrt 2 Gamma(3/2)) = 1 / (sqrt 2 * sqrt(pi) / 2) = sqrt(2 / pi).
  EXPECT_TRUE(RelNear(hedges_correction(4.0), std::sqrt(2.0 / M_PI), 1e-15));
  // Large df: close to the approximation 1 - 3 / (4 df - 1), and no overflow.
  EXPECT_NEAR(hedges_correction(2000.0), 1.0 - 3.0 / 7999.0, 1e-8);
  EXPECT_NE(hedges_correction(2000.0), 1.0 - 3.0 / 7999.0);
  EXPECT_THROW(hedges_correction(1.0), InputError);
}

TEST(EffectSize, CohenDByHand) {
  // Pooled variance ((4 - 1) 2 + (6 - 1) 4) / 8 = 3.25.
  const SampleSummary a{5.0, 2.0, 4};
  const SampleSummary b{3.0, 4.0, 6};
  EXPECT_TRUE(RelNear(cohen_d(a, b), 2.0 / std::sqrt(3.25), 1e-15));
  EXPECT_TRUE(RelNear(hedges_g(a, b), hedges_correction(8.0) * 2.0 / std::sqrt(3.25), 1e-15));
}

TEST(EffectSize, A12ByHand) {
  const std::vector<double> a = {1.0, 2.0, 3.0};
  const std::vector<double> b = {2.0, 4.0};
  // Pairs a > b: (3,2); ties: (2,2). A12 = (1 + 0.5) / 6.
  EXPECT_DOUBLE_EQ(vargha_delaney_a12(a, b), 1.5 / 6.0);
}

TEST(EffectSize, A12MagnitudeThresholds) {
  EXPECT_EQ(a12_magnitude(0.5), Magnitude::Negligible);
  EXPECT_EQ(a12_magnitude(0.5599), Magnitude::Negligible);
  EXPECT_EQ(a12_magnitude(0.56), Magnitude::Small);
  EXPECT_EQ(a12_magnitude(0.44), Magnitude::Small);  // symmetric: max(A, 1 - A)
  EXPECT_EQ(a12_magnitude(0.6399), Magnitude::Small);
  EXPECT_EQ(a12_magnitude(0.64), Magnitude::Medium);
  EXPECT_EQ(a12_magnitude(0.7099), Magnitude::Medium);
  EXPECT_EQ(a12_magnitude(0.71), Magnitude::Large);
  EXPECT_EQ(a12_magnitude(0.0), Magnitude::Large);
  EXPECT_STREQ(to_string(Magnitude::Medium), "medium");
}

TEST(Holm, HandComputed) {
  // Sorted: 0.01 (x4 = 0.04), 0.02 (x3 = 0.06), 0.03 (x2 = 0.06), 0.04 (x1 = 0.04 -> 0.06 by
  // monotonicity).
  const std::vector<double> p = {0.03, 0.01, 0.04, 0.02};
  const std::vector<double> expected = {0.06, 0.04, 0.06, 0.06};
  const auto adj = holm_adjust(p);
  ASSERT_EQ(adj.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(adj[i], expected[i], 1e-15);
  // Capped at 1.
  const std::vector<double> q = {0.5, 0.4, 0.9};
  const auto adj2 = holm_adjust(q);
  EXPECT_DOUBLE_EQ(adj2[0], 1.0);
  EXPECT_DOUBLE_EQ(adj2[1], 1.0);
  EXPECT_DOUBLE_EQ(adj2[2], 1.0);
  // Ties keep equal adjusted values.
  const std::vector<double> t = {0.01, 0.01, 0.5};
  const auto adj3 = holm_adjust(t);
  EXPECT_DOUBLE_EQ(adj3[0], 0.03);
  EXPECT_DOUBLE_EQ(adj3[1], 0.03);
  EXPECT_DOUBLE_EQ(adj3[2], 0.5);
  EXPECT_TRUE(holm_adjust(std::vector<double>{}).empty());
  EXPECT_THROW(holm_adjust(std::vector<double>{0.5, 1.5}), InputError);
  EXPECT_THROW(holm_adjust(std::vector<double>{std::nan("")}), InputError);
}

TEST(Holm, UndefinedValuesStayUndefinedAndDoNotCount) {
  const std::vector<std::optional<double>> p = {0.01, std::nullopt, 0.02};
  const auto adj = holm_adjust(std::span<const std::optional<double>>(p));
  EXPECT_DOUBLE_EQ(*adj[0], 0.02);
  EXPECT_FALSE(adj[1]);
  EXPECT_DOUBLE_EQ(*adj[2], 0.02);
}

}  // namespace
}  // namespace mightysim::stats
