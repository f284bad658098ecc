// Section "Figure 8": the mean gbest curve of each condition with its confidence band, the early
// generations where the curves separate, and the paper's curve means; curves.csv.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mightysim/reports/plot.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

std::optional<double> defined(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// The chart of every condition with complete trials, and curves.csv with its data.
plot::LineChart write_chart(const Context& ctx) {
  plot::LineChart chart;
  chart.title =
      fmt::format("Mean gbest fitness per generation ({})", ctx.results.manifest.study_name);
  chart.x_label = "Generation";
  chart.y_label = "Mean gbest fitness across runs";
  markup::Csv csv{{"condition", "generation", "mean", "sd", "ci_low", "ci_high", "n"}, {}};
  for (std::size_t i : ctx.with_data) {
    const auto& name = ctx.condition_name(i);
    const Curve& cu = ctx.curves[i];
    plot::Series s;
    s.label = fmt::format("{} (n = {})", name, ctx.results.conditions[i].trials.size());
    bool band = true;
    for (std::size_t g = 0; g < cu.mean.size(); ++g) {
      s.x.push_back(static_cast<double>(g));
      s.y.push_back(cu.mean[g]);
      band = band && std::isfinite(cu.low[g]);
      csv.rows.push_back({name, fmt::format("{}", g), markup::csv_number(cu.mean[g]),
                          markup::csv_number(defined(cu.sd[g])),
                          markup::csv_number(defined(cu.low[g])),
                          markup::csv_number(defined(cu.high[g])), fmt::format("{}", cu.n[g])});
    }
    if (band) {
      s.low = cu.low, s.high = cu.high;
      // Drawn inside the feasible range: no fitness is below 0 (every function's components
      // are >= 0, docs/fitness.md) or above the function's fitness_max. curves.csv keeps the
      // band itself.
      if (const auto top = ctx.fitness_max(i)) {
        for (double& v : s.low) v = std::clamp(v, 0.0, *top);
        for (double& v : s.high) v = std::clamp(v, 0.0, *top);
      }
    }
    chart.series.push_back(std::move(s));
  }
  ctx.files.write("figure8_average_fitness.svg", plot::line_chart_svg(chart));
  ctx.files.write("curves.csv", csv);
  return chart;
}

// The early generations, where the curves leave the plateau and separate: the first 10 %, or up
// to the generation by which every curve has made 95 % of its gain, if later. Drawn only when
// that is at most half the generations.
void write_early_panel(const Context& ctx, const plot::LineChart& chart, std::string& md) {
  std::size_t last_generation = 0;
  for (const auto& sr : chart.series)
    last_generation = std::max(last_generation, sr.x.empty() ? 0 : sr.x.size() - 1);
  std::size_t early_end = (last_generation + 9) / 10;
  for (std::size_t i : ctx.with_data)
    if (const auto g = reach_generation(ctx.curves[i].mean, 0.95))
      early_end = std::max<std::size_t>(early_end, static_cast<std::size_t>(*g));
  if (!(last_generation >= 20 && early_end < last_generation / 2)) {
    ctx.files.remove("figure8_early_generations.svg");  // a previous report's
    return;
  }
  plot::LineChart early = chart;
  early.title = fmt::format("Generations 0-{}: where the curves separate", early_end);
  for (auto& sr : early.series) {
    const std::size_t n = std::min(sr.x.size(), early_end + 1);
    sr.x.resize(n);
    sr.y.resize(n);
    if (!sr.low.empty()) sr.low.resize(n), sr.high.resize(n);
  }
  ctx.files.write("figure8_early_generations.svg", plot::line_chart_svg(early));
  md += fmt::format(
      "![Figure 8, generations 0-{0}](figure8_early_generations.svg)\n\n"
      "*Figure 8, early generations.* The same curves and bands over generations 0-{0} (the "
      "first 10 % of the generations, or until every curve has made 95 % of its total "
      "improvement, whichever is later), where the curves leave the plateau.\n\n",
      early_end);
}

// How the band was clipped, for the caption.
std::string clip_sentence(const Context& ctx) {
  std::vector<std::string> tops, missing;
  std::optional<double> common;
  bool same = true;
  for (std::size_t i : ctx.with_data) {
    const auto top = ctx.fitness_max(i);
    if (!top) {
      missing.push_back(markup::escape(ctx.condition_name(i)));
      continue;
    }
    if (common && *common != *top) same = false;
    common = common.value_or(*top);
    tops.push_back(
        fmt::format("{} {}", markup::escape(ctx.condition_name(i)), markup::fitness(*top)));
  }
  std::string out;
  if (!tops.empty())
    out = fmt::format(
        " The band is clipped to the feasible range, from 0 (no fitness is negative) to the "
        "highest fitness the fitness function can give (`summary.json`'s `fitness_max`: {}); "
        "`curves.csv` keeps the band unclipped.",
        same ? markup::fitness(*common) : markup::join(tops, ", ", ", "));
  if (!missing.empty())
    out +=
        fmt::format(" The band of {} is not clipped: no trial of it records a `fitness_max`.",
                    missing.size() == ctx.with_data.size() ? std::string("every condition")
                                                           : markup::join(missing, ", ", " and "));
  return out;
}

// The paper's Tables 2-4 give each average curve's mean: ours beside them.
void write_paper_means(const Context& ctx, std::string& md) {
  if (!ctx.conditions_are_the_papers()) {
    md +=
        "No paper values apply: the paper's curve means (Tables 2-4) belong to conditions named "
        "ff, td1 and td2.\n\n";
    return;
  }
  std::vector<std::string> ours;
  for (std::size_t i : ctx.with_data) {
    const std::string& name = ctx.condition_name(i);
    const stats::PaperArchitecture* a = paper_architecture(name);
    const double mean = stats::mean(ctx.curves[i].mean);
    ours.push_back(fmt::format("{} {} (paper {}, difference {:+.3f})", markup::escape(name),
                               markup::three_decimals(mean), a->curve.mean,
                               mean - std::stod(a->curve.mean)));
  }
  md += fmt::format(
      "The paper's Tables 2-4 give the mean of each average curve over its 1001 generations. "
      "Ours, over generations 0-{}: {}. {}\n\n",
      ctx.value_across("pso.generations"),
      ours.empty() ? std::string("no condition has a complete run")
                   : markup::join(ours, "; ", "; "),
      ctx.profile_sentence());
}

class Figure8 final : public Section {
 public:
  std::string title(const Context&) const override {
    return "Figure 8: average fitness across runs";
  }
  std::optional<Mention> mention(const Context&) const override {
    return Mention{"Figure 8", true};
  }
  void render(const Context& ctx, std::string& md) const override {
    const plot::LineChart chart = write_chart(ctx);
    md += "![Figure 8: mean gbest fitness per generation](figure8_average_fitness.svg)\n\n";
    write_early_panel(ctx, chart, md);
    md += fmt::format(
        "*Figure 8.* The mean over the runs of the all-time best (gbest) fitness at each "
        "generation, per condition, "
        "with the 95% confidence band of the mean (mean ± t(0.975, n-1) · sd / sqrt(n)){}.{} "
        "Data: `curves.csv`.\n\n",
        ctx.min_runs < 2 ? "; a condition with a single run has no band" : "", clip_sentence(ctx));
    write_paper_means(ctx, md);
  }
};

}  // namespace

std::unique_ptr<Section> figure8_section() {
  return std::make_unique<Figure8>();
}

}  // namespace mightysim::reports::sections
