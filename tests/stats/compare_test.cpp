#include "mightysim/stats/compare.hpp"

#include <gtest/gtest.h>

#include "mightysim/stats/error.hpp"
#include "reference/reference_values.hpp"
#include "test_util.hpp"

namespace mightysim::stats {
namespace {

using testing::RelNear;

TEST(Compare, FromValuesHasEverything) {
  const auto& ref = reference::kTwoSample[0];
  const auto r = compare(SampleInput::from_values(ref.a), SampleInput::from_values(ref.b), {});
  ASSERT_TRUE(r.describe_a && r.describe_b);
  ASSERT_TRUE(r.mann_whitney);
  EXPECT_TRUE(RelNear(r.welch.t, ref.welch_t));
  EXPECT_TRUE(RelNear(r.pooled.t, ref.pooled_t));
  EXPECT_TRUE(RelNear(r.effect.a12, ref.a12, 1e-15));
  EXPECT_TRUE(r.effect.a12_magnitude);
  EXPECT_TRUE(RelNear(r.mann_whitney->p_two_sided, ref.mw_p));
  EXPECT_EQ(r.choice.chosen, ref.f_p_two_sided < 0.05 ? TTestKind::Welch : TTestKind::Pooled);
  EXPECT_TRUE(r.notes.empty());
}

TEST(Compare, FromSummarySkipsRankTests) {
  const auto r = compare(SampleInput::from_summary({8602.905, 2030651, 1001}),
                         SampleInput::from_summary({8507.866, 2143944, 1001}), {});
  EXPECT_FALSE(r.mann_whitney);
  EXPECT_FALSE(r.effect.a12);
  EXPECT_TRUE(r.effect.cohen_d);
  EXPECT_FALSE(r.notes.empty());
  EXPECT_EQ(r.choice.chosen, TTestKind::Pooled);
  EXPECT_EQ(r.choice.paper_rule, TTestKind::Welch);
  EXPECT_EQ(r.choice.conclusion_differs, false);
}

TEST(Compare, ConstantSamplesReportWhatStaysDefined) {
  const auto r =
      compare(SampleInput::from_values({3.0, 3.0, 3.0}), SampleInput::from_values({4.0, 4.0}), {});
  EXPECT_FALSE(r.f_test.f);
  EXPECT_FALSE(r.pooled.t);
  EXPECT_FALSE(r.welch.t);
  EXPECT_FALSE(r.effect.cohen_d);
  ASSERT_TRUE(r.mann_whitney);
  EXPECT_EQ(r.mann_whitney->u, 0.0);  // still defined: every a < b
  EXPECT_TRUE(r.mann_whitney->p_two_sided);
  EXPECT_EQ(*r.effect.a12, 0.0);
  EXPECT_GE(r.notes.size(), 4u);
}

TEST(Compare, RejectsBadOptions) {
  const auto a = SampleInput::from_values({1.0, 2.0, 3.0});
  CompareOptions o;
  o.alpha = 1.5;
  EXPECT_THROW(compare(a, a, o), InputError);
  EXPECT_THROW(SampleInput::from_values({1.0}), InputError);
  EXPECT_THROW(SampleInput::from_summary({1.0, 1.0, 1}), InputError);
}

TEST(Groups, PairsKruskalAnovaAndHolm) {
  const auto& ref = reference::kWelchAnova[1];  // four groups
  const auto r = compare_groups(ref.groups);
  ASSERT_EQ(r.groups.size(), 4u);
  ASSERT_EQ(r.pairs.size(), 6u);
  EXPECT_TRUE(RelNear(r.welch_anova.f, ref.f));
  EXPECT_TRUE(r.kruskal_wallis.h);
  std::vector<double> pw;
  for (const auto& p : r.pairs) pw.push_back(*p.welch.p_two_tail_unrounded);
  // Holm by hand over the 6 Welch p-values.
  std::vector<std::size_t> order(6);
  for (std::size_t i = 0; i < 6; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return pw[i] < pw[j]; });
  double running = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    running = std::max(running, std::min(1.0, (6.0 - k) * pw[order[k]]));
    EXPECT_DOUBLE_EQ(*r.pairs[order[k]].p_welch_holm, running);
  }
  EXPECT_EQ(r.pairs[0].first, 0u);
  EXPECT_EQ(r.pairs[0].second, 1u);
  EXPECT_EQ(r.pairs[5].first, 2u);
  EXPECT_EQ(r.pairs[5].second, 3u);
  EXPECT_THROW(compare_groups(std::vector<std::vector<double>>{{1.0, 2.0}}), InputError);
}

}  // namespace
}  // namespace mightysim::stats
