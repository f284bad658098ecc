#include "mightysim/stats/compare.hpp"

#include <cmath>
#include <string>
#include <tuple>

#include "mightysim/stats/error.hpp"
#include "mightysim/stats/multiple_testing.hpp"

namespace mightysim::stats {

namespace {

void append(std::vector<std::string>& to, const std::vector<std::string>& from,
            const std::string& prefix = {}) {
  for (const auto& s : from) to.push_back(prefix + s);
}

}  // namespace

SampleInput SampleInput::from_values(std::vector<double> values) {
  validate_sample(values);
  SampleInput s;
  s.summary = summarize(values);
  s.values = std::move(values);
  return s;
}

SampleInput SampleInput::from_summary(const SampleSummary& summary) {
  validate(summary);
  SampleInput s;
  s.summary = summary;
  return s;
}

void validate(const CompareOptions& options) {
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) {
    throw InputError("alpha must lie strictly between 0 and 1");
  }
  if (!std::isfinite(options.hypothesized_difference)) {
    throw InputError("the hypothesized mean difference must be finite");
  }
}

CompareResult compare(const SampleInput& a, const SampleInput& b, const CompareOptions& options) {
  validate(options);
  validate(a.summary, "sample A");
  validate(b.summary, "sample B");
  CompareResult r;
  r.options = options;
  r.a = a.summary;
  r.b = b.summary;
  if (a.has_values()) r.describe_a = describe(a.values);
  if (b.has_values()) r.describe_b = describe(b.values);
  // With both samples as data, test on summaries around a common shift: the difference of
  // the means keeps its precision for values with a large common offset.
  SampleSummary ta = r.a;
  SampleSummary tb = r.b;
  if (a.has_values() && b.has_values()) std::tie(ta, tb) = summarize_pair(a.values, b.values);
  r.f_test = f_test(ta, tb, options.alpha);
  r.pooled = pooled_t_test(ta, tb, options.hypothesized_difference, options.alpha);
  r.welch = welch_t_test(ta, tb, options.hypothesized_difference, options.alpha);
  r.choice =
      choose_t_test(r.f_test, r.pooled, r.welch, ta, tb, options.alpha, options.variance_test);
  r.effect.cohen_d = cohen_d(ta, tb);
  r.effect.hedges_g = hedges_g(ta, tb);
  if (a.has_values() && b.has_values()) {
    r.mann_whitney = mann_whitney_u(a.values, b.values);
    r.effect.a12 = vargha_delaney_a12(a.values, b.values);
    r.effect.a12_magnitude = a12_magnitude(*r.effect.a12);
  }

  if (r.describe_a) append(r.notes, r.describe_a->notes, "sample A: ");
  if (r.describe_b) append(r.notes, r.describe_b->notes, "sample B: ");
  append(r.notes, r.f_test.notes);
  append(r.notes, r.pooled.notes);
  append(r.notes, r.welch.notes);
  if (!r.choice.paper_rule) {
    r.notes.push_back("test choice: the paper's rule (F > F Critical) is undefined without F");
  }
  if (r.mann_whitney) {
    append(r.notes, r.mann_whitney->notes);
  } else {
    r.notes.push_back(
        "Mann-Whitney U and A12 skipped: a sample is given as summary statistics only");
  }
  if (!r.effect.cohen_d) {
    r.notes.push_back("Cohen's d and Hedges' g undefined: the pooled standard deviation is 0");
  }
  return r;
}

GroupsResult compare_groups(std::span<const std::vector<double>> groups) {
  if (groups.size() < 2) throw InputError("groups: at least 2 groups are needed");
  GroupsResult r;
  std::vector<SampleSummary> summaries;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    validate_sample(groups[g], "group " + std::to_string(g + 1));
    r.groups.push_back(describe(groups[g]));
    // A common shift for all groups: every statistic below depends on differences of means.
    summaries.push_back(summarize_shifted(groups[g], groups[0][0]));
    append(r.notes, r.groups.back().notes, "group " + std::to_string(g + 1) + ": ");
  }
  r.kruskal_wallis = kruskal_wallis(groups);
  append(r.notes, r.kruskal_wallis.notes);
  r.welch_anova = welch_anova(summaries);
  append(r.notes, r.welch_anova.notes);

  std::vector<std::optional<double>> p_welch;
  std::vector<std::optional<double>> p_mw;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      PairComparison pair;
      pair.first = i;
      pair.second = j;
      pair.welch = welch_t_test(summaries[i], summaries[j]);
      pair.mann_whitney = mann_whitney_u(groups[i], groups[j]);
      pair.cohen_d = cohen_d(summaries[i], summaries[j]);
      pair.hedges_g = hedges_g(summaries[i], summaries[j]);
      pair.a12 = vargha_delaney_a12(groups[i], groups[j]);
      pair.a12_magnitude = a12_magnitude(pair.a12);
      const std::string prefix =
          "groups " + std::to_string(i + 1) + " vs " + std::to_string(j + 1) + ": ";
      append(r.notes, pair.welch.notes, prefix);
      append(r.notes, pair.mann_whitney.notes, prefix);
      if (!pair.cohen_d) {
        r.notes.push_back(prefix + "Cohen's d and Hedges' g undefined: pooled sd is 0");
      }
      p_welch.push_back(pair.welch.p_two_tail_unrounded);
      p_mw.push_back(pair.mann_whitney.p_two_sided);
      r.pairs.push_back(std::move(pair));
    }
  }
  const auto holm_welch = holm_adjust(p_welch);
  const auto holm_mw = holm_adjust(p_mw);
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    r.pairs[k].p_welch_holm = holm_welch[k];
    r.pairs[k].p_mann_whitney_holm = holm_mw[k];
  }
  return r;
}

}  // namespace mightysim::stats
