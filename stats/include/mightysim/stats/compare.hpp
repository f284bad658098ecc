#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mightysim/stats/anova.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/effect_size.hpp"
#include "mightysim/stats/rank_tests.hpp"
#include "mightysim/stats/two_sample.hpp"

// The full two-sample and k-sample comparisons the CLI prints.
namespace mightysim::stats {

// A sample as data, or only as summary statistics (then the rank-based results are skipped).
struct SampleInput {
  SampleSummary summary;
  std::vector<double> values;  // empty when only the summary is known

  static SampleInput from_values(std::vector<double> values);  // validates (InputError)
  static SampleInput from_summary(const SampleSummary& s);     // validates (InputError)
  bool has_values() const { return !values.empty(); }
};

struct CompareOptions {
  double alpha = 0.05;
  double hypothesized_difference = 0.0;
  VarianceTest variance_test = VarianceTest::TwoSided;
};

// Throws InputError unless 0 < alpha < 1 and the difference is finite.
void validate(const CompareOptions& options);

struct EffectSizes {
  std::optional<double> cohen_d;
  std::optional<double> hedges_g;
  std::optional<double> a12;
  std::optional<Magnitude> a12_magnitude;
};

struct CompareResult {
  CompareOptions options;
  SampleSummary a;  // as given or summarized (the tests use a common shift, see summarize_pair)
  SampleSummary b;
  std::optional<Descriptive> describe_a;  // when the data are known
  std::optional<Descriptive> describe_b;
  FTestResult f_test;
  PooledTTestResult pooled;
  WelchTTestResult welch;
  TestChoice choice;
  std::optional<MannWhitneyResult> mann_whitney;  // both samples as data only
  EffectSizes effect;
  std::vector<std::string> notes;  // everything undefined, and why, collected
};

CompareResult compare(const SampleInput& a, const SampleInput& b, const CompareOptions& options);

struct PairComparison {
  std::size_t first = 0;  // group indices; differences are first minus second
  std::size_t second = 0;
  WelchTTestResult welch;
  MannWhitneyResult mann_whitney;
  std::optional<double> cohen_d;
  std::optional<double> hedges_g;
  double a12 = 0.5;
  Magnitude a12_magnitude = Magnitude::Negligible;
  // Holm over the k (k - 1) / 2 pairs, separately for each test family.
  std::optional<double> p_welch_holm;
  std::optional<double> p_mann_whitney_holm;
};

struct GroupsResult {
  std::vector<Descriptive> groups;
  KruskalWallisResult kruskal_wallis;
  WelchAnovaResult welch_anova;
  std::vector<PairComparison> pairs;  // (0,1), (0,2), ..., (1,2), ...
  std::vector<std::string> notes;
};

// k >= 2 groups of at least 2 finite values each (InputError otherwise). Welch t p-values
// are the unrounded-df ones (R's t.test).
GroupsResult compare_groups(std::span<const std::vector<double>> groups);

}  // namespace mightysim::stats
