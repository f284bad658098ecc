// Section "Run-level comparison": one observation per run (its final fitness), Welch and
// Mann-Whitney per pair with Holm's adjustment, Kruskal-Wallis, the verdict and what the runs
// can detect; run_level_pairs.csv and run_level_kruskal_wallis.csv.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mightysim/stats/compare.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/power.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

namespace st = mightysim::stats;
using markup::escape;
using markup::join;
using markup::significant;

// What the run-level comparison could detect at 80 % power: "no significant difference" means
// little without it. Planned with the smallest group and alpha / pairs (docs/report.md).
std::string detectable_effects_text(const std::vector<std::vector<double>>& groups,
                                    std::size_t pairs, double alpha) {
  std::size_t runs = groups.front().size();
  for (const auto& g : groups) runs = std::min(runs, g.size());
  st::PowerOptions o;
  o.alpha = alpha;
  o.power = 0.8;
  o.pairs = pairs;
  if (!(o.power > st::per_comparison_alpha(o))) return "";
  const auto d = st::effect_for_runs(st::PowerTest::Welch, runs, o);
  const auto a = st::effect_for_runs(st::PowerTest::MannWhitney, runs, o);
  const std::string mann_whitney =
      a.effect < 1.0
          ? fmt::format(" and A12 >= {:.3f} or A12 <= {:.3f} (Mann-Whitney U, Noether's formula)",
                        a.effect, a.effect_low)
          : std::string(
                "; the Mann-Whitney U test (Noether's formula) detects no A12 at all "
                "with so few runs");
  return fmt::format(
      "**Power.** With {} runs per condition and {} pair(s), each pair tested at alpha / {} = {} "
      "(Bonferroni, the first step of Holm), the comparison detects at 80 % power (two-sided) "
      "only Cohen's |d| >= {:.3f} (Welch t-test, normal data with equal variances){}. Smaller "
      "differences can go undetected; `mightysim stats power` gives the runs a smaller effect "
      "needs.\n\n",
      runs, pairs, pairs, fmt::format("{:.4g}", st::per_comparison_alpha(o)), d.effect,
      mann_whitney);
}

// The clauses of the verdict, one per pair, sorted by what the numbers say.
struct Clauses {
  std::vector<std::string> differ, same, untestable, mw_disagree;
};

// Whether the Mann-Whitney U test agrees with Welch's decision on every pair; the pairs where
// it does not are named, up to `named` of them.
std::string mann_whitney_sentence(const Clauses& c, std::size_t pairs, std::size_t named) {
  if (c.mw_disagree.empty())
    return pairs ? "The Mann-Whitney U test (Holm-adjusted) reaches the same decision on every "
                   "pair. "
                 : "";
  if (c.mw_disagree.size() <= named)
    return fmt::format(
        "The Mann-Whitney U test disagrees at alpha on {}; treat those pairs as uncertain. ",
        join(c.mw_disagree, "; ", "; and "));
  const std::vector<std::string> first(c.mw_disagree.begin(), c.mw_disagree.begin() + named);
  return fmt::format(
      "The Mann-Whitney U test disagrees at alpha on {} of the {} pairs (the first: {}); treat "
      "those pairs as uncertain (`run_level_pairs.csv` has every pair). ",
      c.mw_disagree.size(), pairs, join(first, "; ", "; and "));
}

// The verdicts' last sentence: what Kruskal-Wallis finds across all conditions.
std::string kruskal_wallis_sentence(const Context& ctx, const st::GroupsResult& g,
                                    std::size_t conditions) {
  const auto& kw = g.kruskal_wallis;
  if (!kw.p) return "";
  return fmt::format(
      "Across all {} conditions the Kruskal-Wallis test {} (p = {}).", conditions,
      *kw.p < ctx.alpha ? "finds a significant difference" : "finds no significant difference",
      significant(kw.p, 3));
}

// The verdict: every clause comes from the numbers of the table.
std::string verdict(const Context& ctx, const st::GroupsResult& g,
                    const std::vector<std::string>& names, const Clauses& c) {
  std::string v = fmt::format(
      "**Verdict.** Comparing the final fitness of {} runs per condition at alpha = {}, "
      "after Holm adjustment over the {} pair(s) (Welch t-test): ",
      ctx.min_runs, ctx.alpha_text, g.pairs.size());
  if (c.differ.empty() && c.untestable.empty()) {
    v += fmt::format("no pair differs significantly: {}. ", join(c.same, "; ", "; and "));
    v += "The data give no evidence that one condition trains better than another; this is not "
         "proof that they "
         "are equal (with few runs only large differences can be detected). ";
  } else {
    if (!c.differ.empty())
      v += fmt::format("{} {} significantly: {}. ",
                       c.differ.size() == 1 ? "one pair" : fmt::format("{} pairs", c.differ.size()),
                       c.differ.size() == 1 ? "differs" : "differ", join(c.differ, "; ", "; and "));
    if (!c.same.empty())
      v += fmt::format("No significant difference for {}. ", join(c.same, "; ", "; and "));
    if (!c.untestable.empty())
      v += fmt::format("Not testable: {}. ", join(c.untestable, "; ", "; and "));
  }
  v += mann_whitney_sentence(c, g.pairs.size(), c.mw_disagree.size());
  v += kruskal_wallis_sentence(ctx, g, names.size());
  return v;
}

// Up to this many pairs (4 conditions) the report lists each pair; beyond it a matrix.
constexpr std::size_t kListedPairs = 6;
// Up to this many conditions the matrix stands in report.md; beyond it in kMatrixFile.
constexpr std::size_t kMatrixInReport = 12;
constexpr const char* kMatrixFile = "run_level_matrix.md";

// The conditions numbered C1..Ck with their runs, and the k x k matrix of Holm-adjusted Welch
// p-values with the row's A12 over the column's, for studies with many conditions.
std::string pair_matrix(const Context& ctx, const st::GroupsResult& g,
                        const std::vector<std::size_t>& indices,
                        const std::vector<std::vector<double>>& groups) {
  const std::size_t k = groups.size();
  // Above kMatrixInReport conditions the matrix is too wide to read in report.md: the legend
  // then says which conditions each differs from, and the matrix goes to its own file.
  const bool in_report = k <= kMatrixInReport;
  std::vector<std::vector<std::string>> above(k), below(k);
  for (const auto& p : g.pairs)
    if (p.p_welch_holm && *p.p_welch_holm < ctx.alpha) {
      const bool first_higher = p.a12 >= 0.5;
      const std::size_t hi = first_higher ? p.first : p.second,
                        lo = first_higher ? p.second : p.first;
      above[hi].push_back(fmt::format("C{}", lo + 1));
      below[lo].push_back(fmt::format("C{}", hi + 1));
    }
  const std::vector<std::string> factors = ctx.factor_names();
  markup::Table legend{{"#", "Condition"}, {false, false}, {}};
  for (const auto& f : factors) {
    legend.header.push_back("`" + f + "`");
    legend.right.push_back(false);
  }
  for (const char* h : {"Runs", "Mean final", "SD"}) {
    legend.header.push_back(h);
    legend.right.push_back(true);
  }
  if (!in_report)
    for (const char* h : {"Significantly above", "Significantly below"}) {
      legend.header.push_back(h);
      legend.right.push_back(false);
    }
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<std::string> row = {fmt::format("C{}", i + 1),
                                    escape(ctx.condition_name(indices[i]))};
    for (std::size_t f = 0; f < factors.size(); ++f)
      row.push_back(escape(ctx.factor_level(indices[i], f)));
    row.push_back(fmt::format("{}", groups[i].size()));
    row.push_back(markup::three_decimals(st::mean(groups[i])));
    row.push_back(markup::three_decimals(std::sqrt(st::variance(groups[i]))));
    if (!in_report) {
      row.push_back(above[i].empty() ? "none" : join(above[i], ", ", ", "));
      row.push_back(below[i].empty() ? "none" : join(below[i], ", ", ", "));
    }
    legend.rows.push_back(std::move(row));
  }
  markup::Table m{{""}, {false}, {}};
  for (std::size_t j = 0; j < k; ++j) {
    m.header.push_back(fmt::format("C{}", j + 1));
    m.right.push_back(true);
  }
  std::vector<std::vector<std::string>> cells(k, std::vector<std::string>(k, markup::kUndefined));
  for (const auto& p : g.pairs) {
    const auto cell = [&](double a12) {
      if (!p.p_welch_holm) return fmt::format("— / {}", significant(a12, 2));
      return fmt::format("{}{} / {}", significant(p.p_welch_holm, 2),
                         *p.p_welch_holm < ctx.alpha ? "\\*" : "", significant(a12, 2));
    };
    cells[p.first][p.second] = cell(p.a12);
    cells[p.second][p.first] = cell(1.0 - p.a12);
  }
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<std::string> row = {fmt::format("**C{}**", i + 1)};
    for (std::size_t j = 0; j < k; ++j) row.push_back(i == j ? "" : cells[i][j]);
    m.rows.push_back(std::move(row));
  }
  const std::string cell_text = fmt::format(
      "Each cell: the Holm-adjusted Welch p of the row's condition against the column's "
      "(`*`: below alpha = {}) / the A12 of the row over the column (the probability that "
      "a run of the row ends above one of the column). Every pair's full line is in "
      "`run_level_pairs.csv`.\n\n",
      ctx.alpha_text);
  if (in_report) return legend.text() + "\n" + cell_text + m.text() + "\n";
  ctx.files.write(kMatrixFile,
                  fmt::format("# Run-level matrix: {}\n\n{}\n{}{}", ctx.results.manifest.study_name,
                              legend.text(), cell_text, m.text()));
  return legend.text() + "\n" +
         fmt::format(
             "*Significantly above* / *below*: the conditions from which the row's differs with "
             "a Holm-adjusted Welch p below alpha = {}, on the side its A12 gives. With {} "
             "conditions the {} x {} matrix of adjusted p-values and A12 is too wide for this "
             "page: it is in `{}`.\n\n",
             ctx.alpha_text, k, k, k, kMatrixFile);
}

// The verdict of a study with many pairs: how many differ, and the largest effects.
std::string many_pairs_verdict(const Context& ctx, const st::GroupsResult& g,
                               const std::vector<std::string>& names, const Clauses& c) {
  std::size_t differ = 0, untestable = 0;
  std::vector<const st::PairComparison*> significant_pairs;
  for (const auto& p : g.pairs) {
    if (!p.p_welch_holm)
      ++untestable;
    else if (*p.p_welch_holm < ctx.alpha) {
      ++differ;
      significant_pairs.push_back(&p);
    }
  }
  std::sort(significant_pairs.begin(), significant_pairs.end(), [](const auto* a, const auto* b) {
    return std::fabs(a->a12 - 0.5) > std::fabs(b->a12 - 0.5);
  });
  std::string v = fmt::format(
      "**Verdict.** Comparing the final fitness of {} runs per condition at alpha = {}, after "
      "Holm adjustment over the {} pairs (Welch t-test): {} of them differ significantly",
      ctx.min_runs, ctx.alpha_text, g.pairs.size(), differ);
  if (untestable) v += fmt::format(", {} are not testable (constant samples)", untestable);
  if (!significant_pairs.empty()) {
    std::vector<std::string> largest;
    for (std::size_t i = 0; i < significant_pairs.size() && i < 5; ++i) {
      const auto& p = *significant_pairs[i];
      const bool first_higher = p.a12 >= 0.5;
      largest.push_back(fmt::format("{} above {} (A12 = {})",
                                    escape(names[first_higher ? p.first : p.second]),
                                    escape(names[first_higher ? p.second : p.first]),
                                    significant(first_higher ? p.a12 : 1.0 - p.a12, 3)));
    }
    v += fmt::format("; the largest effects: {}", join(largest, "; ", "; and "));
  }
  v += ". ";
  v += mann_whitney_sentence(c, g.pairs.size(), 3);
  v += kruskal_wallis_sentence(ctx, g, names.size());
  return v;
}

void write_comparison(const Context& ctx, markup::Csv& pcsv, markup::Csv& kcsv, std::string& md) {
  const auto& r = ctx.results;
  const std::size_t k = r.conditions.size();
  const double alpha = ctx.alpha;
  if (ctx.with_runs.size() < k) {
    std::vector<std::string> left;
    for (std::size_t i = 0; i < k; ++i)
      if (r.conditions[i].trials.size() < 2) left.push_back(escape(ctx.condition_name(i)));
    md += fmt::format("Left out (fewer than 2 complete runs): {}.\n\n", join(left, ", ", ", "));
  }
  std::vector<std::vector<double>> groups;
  std::vector<std::string> names;
  for (std::size_t i : ctx.with_runs) {
    std::vector<double> f;
    for (const auto& t : r.conditions[i].trials) f.push_back(t.fitness);
    groups.push_back(std::move(f));
    names.push_back(ctx.condition_name(i));
  }
  const st::GroupsResult g = st::compare_groups(groups);
  markup::Table pt{{"Pair", "Mean first", "Mean second", "Welch t", "df", "p", "p (Holm)", "MW U",
                    "MW p", "MW p (Holm)", "Hedges' g", "A12", "Magnitude"},
                   {false, true, true, true, true, true, true, true, true, true, true, true, false},
                   {}};
  const auto mean_of = [&](std::size_t i) { return st::mean(groups[i]); };
  Clauses clauses;
  for (const auto& p : g.pairs) {
    const std::string pn = pair_name(names[p.first], names[p.second]);
    const std::string mag = st::to_string(p.a12_magnitude);
    pt.rows.push_back({escape(pn), markup::three_decimals(mean_of(p.first)),
                       markup::three_decimals(mean_of(p.second)), markup::statistic(p.welch.t),
                       significant(p.welch.df, 4), significant(p.welch.p_two_tail_unrounded, 4),
                       significant(p.p_welch_holm, 4), significant(p.mann_whitney.u, 6),
                       significant(p.mann_whitney.p_two_sided, 4),
                       significant(p.p_mann_whitney_holm, 4), markup::statistic(p.hedges_g),
                       significant(p.a12, 3), mag});
    pcsv.rows.push_back(
        {names[p.first], names[p.second], fmt::format("{}", groups[p.first].size()),
         fmt::format("{}", groups[p.second].size()), markup::csv_number(mean_of(p.first)),
         markup::csv_number(mean_of(p.second)), markup::csv_number(p.welch.t),
         markup::csv_number(p.welch.df), markup::csv_number(p.welch.p_two_tail_unrounded),
         markup::csv_number(p.p_welch_holm), markup::csv_number(p.mann_whitney.u),
         st::to_string(p.mann_whitney.method), markup::csv_number(p.mann_whitney.p_two_sided),
         markup::csv_number(p.p_mann_whitney_holm), markup::csv_number(p.hedges_g),
         markup::csv_number(p.a12), mag});
    // The verdict's clause for the pair, from its numbers.
    const std::string hi = p.a12 >= 0.5 ? names[p.first] : names[p.second];
    const std::string lo = p.a12 >= 0.5 ? names[p.second] : names[p.first];
    const std::string effect =
        p.a12_magnitude == st::Magnitude::Negligible
            ? fmt::format("A12 = {}, negligible", significant(p.a12, 3))
            : fmt::format("A12 = {}, {}: {} tends to end higher than {}", significant(p.a12, 3),
                          mag, escape(hi), escape(lo));
    if (!p.p_welch_holm) {
      clauses.untestable.push_back(
          fmt::format("{} (Welch t undefined: both samples are constant; {})", escape(pn), effect));
    } else {
      (*p.p_welch_holm < alpha ? clauses.differ : clauses.same)
          .push_back(fmt::format("{} (Holm-adjusted p = {}; {})", escape(pn),
                                 significant(p.p_welch_holm, 3), effect));
    }
    if (p.p_welch_holm && p.p_mann_whitney_holm &&
        ((*p.p_welch_holm < alpha) != (*p.p_mann_whitney_holm < alpha)))
      clauses.mw_disagree.push_back(fmt::format("{} (Mann-Whitney Holm-adjusted p = {})",
                                                escape(pn), significant(p.p_mann_whitney_holm, 3)));
  }
  const bool listed = g.pairs.size() <= kListedPairs;
  md += listed ? pt.text() + "\n" : pair_matrix(ctx, g, ctx.with_runs, groups);
  const auto& kw = g.kruskal_wallis;
  md += fmt::format("Kruskal-Wallis across the {} conditions: H = {}, df = {}, p = {}.\n\n",
                    names.size(), significant(kw.h, 5), significant(kw.df), significant(kw.p, 4));
  kcsv.rows.push_back({"kruskal_wallis", markup::csv_number(kw.h), markup::csv_number(kw.df),
                       markup::csv_number(kw.p), join(names, " ", " ")});
  const auto& wa = g.welch_anova;
  const std::optional<double> wa_df =
      wa.df2 && std::isfinite(wa.df1) ? std::optional<double>(wa.df1) : std::nullopt;
  kcsv.rows.push_back({"welch_anova", markup::csv_number(wa.f), markup::csv_number(wa_df),
                       markup::csv_number(wa.p), join(names, " ", " ")});
  md += (listed ? verdict(ctx, g, names, clauses) : many_pairs_verdict(ctx, g, names, clauses)) +
        "\n\n";
  md += detectable_effects_text(groups, g.pairs.size(), alpha);
  if (!g.notes.empty()) {
    md += "Notes from the statistics:\n\n";
    for (const auto& n : g.notes) md += fmt::format("- {}\n", n);
    md += "\n";
  }
}

class RunLevel final : public Section {
 public:
  std::string title(const Context&) const override { return "Run-level comparison (recommended)"; }
  std::optional<Mention> mention(const Context&) const override {
    return Mention{"the recommended run-level comparison", false};
  }
  void render(const Context& ctx, std::string& md) const override {
    md += fmt::format(
        "The sound comparison: one observation per run, its final gbest fitness (n = runs per "
        "condition). Welch's t-test "
        "(unequal variances, exact df), the Mann-Whitney U test (two-sided), Hedges' g "
        "(bias-corrected standardised mean "
        "difference) and the Vargha-Delaney A12 (the probability that a run of the first "
        "condition ends above one of "
        "the second; 0.5 = no tendency) for each pair; p-values Holm-adjusted over the pairs, "
        "separately for each test; "
        "Kruskal-Wallis across all conditions. alpha = {}.\n\n",
        ctx.alpha_text);
    markup::Csv pcsv{
        {"first", "second", "n_first", "n_second", "mean_first", "mean_second", "welch_t",
         "welch_df", "welch_p", "welch_p_holm", "mann_whitney_u", "mann_whitney_method",
         "mann_whitney_p", "mann_whitney_p_holm", "hedges_g", "a12", "a12_magnitude"},
        {}};
    markup::Csv kcsv{{"test", "statistic", "df", "p", "conditions"}, {}};
    ctx.files.remove(kMatrixFile);  // a previous report's, of a study with more conditions
    if (ctx.with_runs.size() < 2) {
      const std::size_t min_runs = ctx.min_runs;
      md += fmt::format(
          "**Not possible with these results:** {}. Welch's t-test, the Mann-Whitney U test, "
          "Hedges' g, the A12 effect "
          "size, the Holm adjustment and the Kruskal-Wallis test need at least 2 complete runs "
          "in each of at least two "
          "conditions (with 1 run there is no spread to compare against). Run the study with "
          "`runs >= 2` (the paper used "
          "30).\n\n",
          min_runs < 2
              ? fmt::format("a condition has only {} complete run(s)",
                            min_runs == std::numeric_limits<std::size_t>::max() ? 0 : min_runs)
              : std::string("there is only one condition"));
    } else {
      write_comparison(ctx, pcsv, kcsv, md);
    }
    ctx.files.write("run_level_pairs.csv", pcsv);
    ctx.files.write("run_level_kruskal_wallis.csv", kcsv);
    md += fmt::format(
        "Files: `run_level_pairs.csv`, `run_level_kruskal_wallis.csv` (also Welch's ANOVA){}.\n\n",
        ctx.with_runs.size() > kMatrixInReport ? fmt::format(", `{}`", kMatrixFile) : "");
  }
};

}  // namespace

std::unique_ptr<Section> run_level_section() {
  return std::make_unique<RunLevel>();
}

}  // namespace mightysim::reports::sections
