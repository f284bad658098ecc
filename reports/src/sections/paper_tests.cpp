// Section "Tables 2..": the paper's analysis, the ToolPak's F-test and t-test on each pair of
// mean curves, with the correct variance rule beside the paper's, and the warning that the
// curves' points are not independent; one table{N}_{A}_vs_{B}.csv per pair and
// series_autocorrelation.csv.
#include <fmt/core.h>

#include <cctype>
#include <cmath>
#include <limits>

#include "mightysim/reports/toolpak.hpp"
#include "mightysim/stats/series.hpp"
#include "mightysim/stats/two_sample.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

namespace st = mightysim::stats;
using markup::significant;

std::string file_safe(std::string_view s) {
  std::string out;
  for (const char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return out;
}

// The number of the last pair table: the pairs follow Table 1.
std::size_t last_table(const Context& ctx) {
  const std::size_t n = ctx.with_data.size();
  return 1 + std::max<std::size_t>(1, n * (n - 1) / 2);
}

using SeriesResults = std::vector<std::optional<st::SeriesResult>>;

// The decision line of the F-test under the correct one-tail rule.
std::string f_decision(const Context& ctx, const st::FTestResult& f, const st::TestChoice& choice) {
  if (!(f.f && f.p_one_tail && f.f_critical_one_tail)) return "**" + choice.reason + "**";
  const bool lower = f.tail && *f.tail == st::Tail::Lower;
  const bool unequal = choice.variances_unequal;
  const char* sign = lower ? (unequal ? "<" : ">=") : (unequal ? ">" : "<=");
  return fmt::format(
      "F = {} {} F Critical one-tail = {} ({} tail; one-tail p = {} {} {}; two-sided "
      "p = {}): **{} variances**",
      significant(f.f), sign, significant(f.f_critical_one_tail), lower ? "lower" : "upper",
      significant(f.p_one_tail), unequal ? "<" : ">=", ctx.alpha_text, significant(f.p_two_sided),
      unequal ? "unequal" : "equal");
}

// What the paper's printed rule would have chosen.
std::string paper_rule_note(const st::FTestResult& f, const st::PooledTTestResult& pooled,
                            const st::WelchTTestResult& welch, const st::TestChoice& choice) {
  const bool paper_welch = *choice.paper_rule == st::TTestKind::Welch;
  std::string note = fmt::format(
      "*The paper's rule* (\"F > F Critical - Unequal Variances\": F = {} {} {}) would have "
      "chosen the {} t-test",
      significant(f.f), paper_welch ? ">" : "<=", significant(f.f_critical_one_tail),
      paper_welch ? "unequal-variances (Welch)" : "equal-variances (pooled)");
  if (!choice.choice_differs || !*choice.choice_differs) return note + ", the same test.";
  const auto pp = paper_welch ? welch.p_two_tail : pooled.p_two_tail;
  note +=
      fmt::format(", not the one the correct rule chose (its two-tail p = {}); ", significant(pp));
  return note + (choice.conclusion_differs && *choice.conclusion_differs
                     ? "**that would change the conclusion**."
                     : "the conclusion would be the same.");
}

// A pair's line in the summary that replaces the tables of a study with many pairs.
struct PairLine {
  std::string f = markup::kUndefined, variances = markup::kUndefined, test = markup::kUndefined,
              t = markup::kUndefined, p = markup::kUndefined, decision = "no test";
  bool means_differ = false;
};

// Up to this many pairs (4 conditions) report.md prints every table; beyond it a summary, with
// the tables in paper_tables.md.
constexpr std::size_t kListedPairs = 6;
// Beyond this many conditions (66 pairs) even the one-line summary goes to paper_tables.md.
constexpr std::size_t kSummarisedConditions = 12;

// Table N for conditions a and b, and its CSV.
PairLine write_pair(const Context& ctx, std::size_t table_no, std::size_t a, std::size_t b,
                    const SeriesResults& series, std::string& md) {
  PairLine line;
  const std::string& an = ctx.condition_name(a);
  const std::string& bn = ctx.condition_name(b);
  md += fmt::format("### Table {}: {}\n\n", table_no, markup::escape(pair_name(an, bn)));
  const std::string csv_name =
      fmt::format("table{}_{}_vs_{}.csv", table_no, file_safe(an), file_safe(bn));
  markup::Csv csv{{"section", "row", an, bn}, {}};
  const auto& ma = ctx.curves[a].mean;
  const auto& mb = ctx.curves[b].mean;
  if (ma.size() < 2 || mb.size() < 2) {
    md +=
        "A mean curve of a single generation (pso.generations = 0) has no variance: the tests "
        "need at least 2 points.\n\n";
    ctx.files.write(csv_name, csv);
    return line;
  }
  const double alpha = ctx.alpha;
  const st::SampleSummary sa = st::summarize(ma), sb = st::summarize(mb);
  const st::FTestResult f = st::f_test(sa, sb, alpha);
  const st::PooledTTestResult pooled = st::pooled_t_test(sa, sb, 0.0, alpha);
  const st::WelchTTestResult welch = st::welch_t_test(sa, sb, 0.0, alpha);
  const st::TestChoice choice =
      st::choose_t_test(f, pooled, welch, sa, sb, alpha, st::VarianceTest::OneTail);
  const std::string a_md = markup::escape(an), b_md = markup::escape(bn);

  const toolpak::Table ft = toolpak::f_test(sa, sb, f);
  md += ft.markdown(a_md, b_md) + "\n";
  ft.add_csv_rows(csv);
  const bool w = choice.chosen == st::TTestKind::Welch;
  const toolpak::Table tt =
      w ? toolpak::welch_t_test(sa, sb, welch) : toolpak::pooled_t_test(sa, sb, pooled);
  md += fmt::format("Decision: {} → {}.\n\n", f_decision(ctx, f, choice), tt.title);
  csv.rows.push_back({toolpak::kFTestTitle, "Decision",
                      choice.variances_unequal ? "Unequal Variances" : "Equal Variances", ""});

  md += tt.markdown(a_md, b_md) + "\n";
  tt.add_csv_rows(csv);
  line.f = significant(f.f);
  line.variances = choice.variances_unequal ? "unequal" : "equal";
  line.test = w ? "Welch" : "pooled";
  const std::optional<double> t = w ? welch.t : pooled.t;
  const std::optional<double> p2 = w ? welch.p_two_tail : pooled.p_two_tail;
  const std::optional<double> c2 =
      w ? welch.t_critical_two_tail : std::optional<double>(pooled.t_critical_two_tail);
  if (t && p2 && c2) {
    const bool differ = *p2 < alpha;
    md += fmt::format(
        "Decision: |t Stat| = {} {} t Critical two-tail = {} (two-tail p = {} {} {}): **{}**.\n\n",
        significant(std::fabs(*t)), differ ? ">" : "<=", significant(c2), significant(p2),
        differ ? "<" : ">=", ctx.alpha_text, differ ? "the means differ" : "no difference");
    csv.rows.push_back({tt.title, "Decision", differ ? "Means differ" : "No Difference", ""});
    line.t = significant(*t);
    line.p = significant(p2);
    line.decision = differ ? "**the means differ**" : "no difference";
    line.means_differ = differ;
  } else {
    md += "Decision: t is undefined (both curves are constant): no test.\n\n";
    csv.rows.push_back({tt.title, "Decision", "Undefined", ""});
  }
  if (choice.paper_rule) {
    md += paper_rule_note(f, pooled, welch, choice) + "\n\n";
    csv.rows.push_back(
        {"Paper rule", "Chosen test",
         *choice.paper_rule == st::TTestKind::Welch ? "Unequal Variances" : "Equal Variances", ""});
  }
  const auto series_text = [&](std::size_t i) {
    const auto& s = series[i];
    const std::string name = markup::escape(ctx.condition_name(i));
    if (!s || !s->lag1_autocorrelation) return fmt::format("{}: autocorrelation undefined", name);
    return fmt::format("{}: lag-1 autocorrelation {}, effective sample size {} of {}", name,
                       significant(s->lag1_autocorrelation, 3),
                       significant(s->effective_sample_size, 3), s->n);
  };
  md += fmt::format("Independence (see the warning below): {}; {}.\n\n", series_text(a),
                    series_text(b));
  ctx.files.write(csv_name, csv);
  return line;
}

// The curves are time series: their points are anything but independent.
void write_autocorrelation(const Context& ctx, const SeriesResults& series, std::string& md) {
  markup::Table at{{"Condition", "n (points)", "Lag-1 autocorrelation", "Effective sample size"},
                   {false, true, true, true},
                   {}};
  markup::Csv csv{{"condition", "n", "lag1_autocorrelation", "effective_sample_size"}, {}};
  double max_r1 = -2, min_neff = std::numeric_limits<double>::infinity();
  for (std::size_t i : ctx.with_data) {
    const auto& name = ctx.condition_name(i);
    if (!series[i]) {
      const std::string n = fmt::format("{}", ctx.curves[i].mean.size());
      at.rows.push_back({markup::escape(name), n, markup::kUndefined, markup::kUndefined});
      csv.rows.push_back({name, n, "", ""});
      continue;
    }
    const st::SeriesResult& s = *series[i];
    if (s.lag1_autocorrelation) max_r1 = std::max(max_r1, *s.lag1_autocorrelation);
    if (s.effective_sample_size) min_neff = std::min(min_neff, *s.effective_sample_size);
    at.rows.push_back({markup::escape(name), fmt::format("{}", s.n),
                       significant(s.lag1_autocorrelation, 4),
                       significant(s.effective_sample_size, 4)});
    csv.rows.push_back({name, fmt::format("{}", s.n), markup::csv_number(s.lag1_autocorrelation),
                        markup::csv_number(s.effective_sample_size)});
  }
  md += "**Warning: the points of a mean curve are not independent observations.** ";
  if (max_r1 > -2) {
    md += fmt::format(
        "The lag-1 autocorrelation of the mean curves reaches {}, so their {} points are "
        "worth only about {} independent ones (AR(1) effective sample size, the smallest over "
        "the conditions). The "
        "tests above assume independent observations; their df and p-values overstate the "
        "evidence, and with enough "
        "generations they can call any difference significant. They answer \"do the curves "
        "differ\", not \"does "
        "one architecture train better\". Use the run-level comparison below for that.\n\n",
        significant(max_r1, 4), ctx.curves[ctx.with_data.front()].mean.size(),
        std::isfinite(min_neff) ? significant(min_neff, 3) : std::string("?"));
  } else {
    md += "The autocorrelation is undefined here (constant curves).\n\n";
  }
  md += at.text() + "\n";
  ctx.files.write("series_autocorrelation.csv", csv);
}

class PaperTests final : public Section {
 public:
  std::string title(const Context& ctx) const override {
    return fmt::format("Tables 2-{}: the paper's F-test and t-test on the mean curves",
                       last_table(ctx));
  }
  std::optional<Mention> mention(const Context& ctx) const override {
    return Mention{fmt::format("Tables 2-{}", last_table(ctx)), true};
  }
  void render(const Context& ctx, std::string& md) const override {
    md += fmt::format(
        "As the paper did: for each pair of conditions, the Excel Analysis ToolPak's *F-Test "
        "Two-Sample for Variances* "
        "and then a two-sample t-test, both applied to the per-generation **mean curves** of "
        "Figure 8 (n = generations + "
        "1 points each, not the runs). The decision line uses the correct rule: the variances "
        "count as unequal only "
        "when the ToolPak one-tail p is below alpha = {} (F below the lower critical value when "
        "F < 1, above the upper "
        "one when F > 1). The paper's printed rule, \"F > F Critical - Unequal Variances\", is "
        "inverted when F < 1; "
        "what it would have chosen is noted under each table.\n\n",
        ctx.alpha_text);
    SeriesResults series(ctx.curves.size());
    for (std::size_t i : ctx.with_data)
      if (ctx.curves[i].mean.size() >= 2) series[i] = st::analyze_series(ctx.curves[i].mean);
    const auto& with_data = ctx.with_data;
    if (with_data.size() < 2)
      md += "Fewer than two conditions have complete trials: there is no pair to compare.\n\n";
    const std::size_t pairs = with_data.size() * (with_data.size() - 1) / 2;
    const bool listed = with_data.size() < 2 || pairs <= kListedPairs;
    std::string tables;  // report.md's text, or paper_tables.md's with many pairs
    markup::Table summary{
        {"Table", "Pair", "F", "Variances", "t-test", "t", "Two-tail p", "Decision"},
        {false, false, true, false, false, true, true, false},
        {}};
    std::size_t table_no = 2, differ = 0;
    for (std::size_t ai = 0; ai < with_data.size(); ++ai)
      for (std::size_t bi = ai + 1; bi < with_data.size(); ++bi, ++table_no) {
        const std::size_t a = with_data[ai], b = with_data[bi];
        const PairLine l = write_pair(ctx, table_no, a, b, series, tables);
        differ += l.means_differ;
        summary.rows.push_back(
            {fmt::format("{}", table_no),
             markup::escape(pair_name(ctx.condition_name(a), ctx.condition_name(b))), l.f,
             l.variances, l.test, l.t, l.p, l.decision});
      }
    if (listed) {
      md += tables;
      ctx.files.remove("paper_tables.md");  // a previous report's, of a study with more pairs
    } else {
      const std::string legend = fmt::format(
          "one line per pair: the F-test's F and the variances it decided, the t-test it chose, "
          "and that test's t and two-tail p.\n\n");
      const bool summarised = with_data.size() <= kSummarisedConditions;
      if (summarised)
        md += fmt::format(
            "With {} pairs the tables are in `paper_tables.md` (and one CSV file per pair); "
            "here {}{}\n",
            pairs, legend, summary.text());
      else
        md += fmt::format(
            "With {} conditions and {} pairs the tables are in `paper_tables.md`, which opens "
            "with one line per pair (and one CSV file per pair). By the paper's method {} of the "
            "{} pairs' mean curves differ (two-tail p below alpha = {}).\n\n",
            with_data.size(), pairs, differ, pairs, ctx.alpha_text);
      ctx.files.write("paper_tables.md",
                      fmt::format("# {}: the paper's tables, pair by pair\n\n",
                                  markup::escape(ctx.results.manifest.study_name)) +
                          (summarised ? "" : "Here " + legend + summary.text() + "\n") + tables);
    }
    if (!with_data.empty()) write_autocorrelation(ctx, series, md);
  }
};

}  // namespace

std::unique_ptr<Section> paper_tests_section() {
  return std::make_unique<PaperTests>();
}

}  // namespace mightysim::reports::sections
