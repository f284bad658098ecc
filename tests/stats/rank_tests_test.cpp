#include "mightysim/stats/rank_tests.hpp"

#include <gtest/gtest.h>

#include "mightysim/stats/error.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

TEST(Midranks, TiesShareTheirMeanRank) {
  const std::vector<double> x = {3.0, 1.0, 3.0, 2.0, 3.0};
  const std::vector<double> expected = {4.0, 1.0, 4.0, 2.0, 4.0};
  EXPECT_EQ(midranks(x), expected);
}

TEST(MannWhitney, ExactDistributionByHand) {
  // m = n = 2: the C(4, 2) = 6 arrangements give U = 0, 1, 2, 2, 3, 4.
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(0, 2, 2), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(1, 2, 2), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(2, 2, 2), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(4, 2, 2), 1.0);
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(-1, 2, 2), 0.0);
  // m = 1, n = 3: U uniform on 0..3.
  EXPECT_DOUBLE_EQ(mann_whitney_cdf(1, 1, 3), 0.5);
  // Largest exact case, 49 vs 49: symmetric about 49 * 49 / 2 = 1200.5, so P(U <= 1200) = 1/2
  // and P(U <= 1000) = P(U >= 1401) = 1 - P(U <= 1400).
  EXPECT_NEAR(mann_whitney_cdf(1200, 49, 49), 0.5, 1e-14);
  EXPECT_NEAR(mann_whitney_cdf(1000, 49, 49) + mann_whitney_cdf(1400, 49, 49), 1.0, 1e-14);
}

TEST(MannWhitney, CompletelySeparatedSmallSamples) {
  // u = 0 for A entirely below B; exact p = 2 / C(7, 3) = 2 / 35.
  const std::vector<double> a = {1.0, 2.0, 3.0};
  const std::vector<double> b = {4.0, 5.0, 6.0, 7.0};
  const auto r = mann_whitney_u(a, b);
  EXPECT_EQ(r.u, 0.0);
  EXPECT_EQ(r.method, MannWhitneyMethod::Exact);
  EXPECT_TRUE(RelNear(r.p_two_sided, 2.0 / 35.0, 1e-14));
  const auto s = mann_whitney_u(b, a);
  EXPECT_EQ(s.u, 12.0);
  EXPECT_TRUE(RelNear(s.p_two_sided, 2.0 / 35.0, 1e-14));
}

TEST(MannWhitney, FiftyValuesSwitchToAsymptotic) {
  std::vector<double> a, b;
  for (int i = 0; i < 50; ++i) a.push_back(i * 2.0);
  for (int i = 0; i < 10; ++i) b.push_back(i * 2.0 + 1.0);
  EXPECT_EQ(mann_whitney_u(a, b).method, MannWhitneyMethod::Asymptotic);
  a.pop_back();
  EXPECT_EQ(mann_whitney_u(a, b).method, MannWhitneyMethod::Exact);
}

TEST(MannWhitney, AllTiedIsUndefined) {
  const std::vector<double> a = {2.0, 2.0, 2.0};
  const auto r = mann_whitney_u(a, a);
  EXPECT_EQ(r.u, 4.5);
  EXPECT_EQ(r.method, MannWhitneyMethod::Asymptotic);
  EXPECT_FALSE(r.p_two_sided);
  EXPECT_FALSE(r.notes.empty());
}

TEST(KruskalWallis, MatchesSciPyReference) {
  for (const auto& ref : reference::kKruskalWallis) {
    SCOPED_TRACE(ref.name);
    const auto r = kruskal_wallis(ref.groups);
    EXPECT_TRUE(RelNear(r.h, ref.h, 1e-9));
    EXPECT_TRUE(RelNear(r.p, ref.p, 1e-9));
    EXPECT_EQ(r.df, static_cast<double>(ref.groups.size() - 1));
  }
}

TEST(KruskalWallis, DegenerateInput) {
  const std::vector<std::vector<double>> tied = {{1.0, 1.0}, {1.0, 1.0, 1.0}};
  const auto r = kruskal_wallis(tied);
  EXPECT_FALSE(r.h);
  EXPECT_FALSE(r.p);
  EXPECT_FALSE(r.notes.empty());
  const std::vector<std::vector<double>> one = {{1.0, 2.0}};
  EXPECT_THROW(kruskal_wallis(one), InputError);
  const std::vector<std::vector<double>> small = {{1.0, 2.0}, {3.0}};
  EXPECT_THROW(kruskal_wallis(small), InputError);
}

}  // namespace
}  // namespace mightysim::stats
