// Section "Figure 7": the world and each condition's best path with the cells the simulator
// marked (best_cells.tsv); figure7_all_runs.svg, every run's; viewer.html, every run's best path
// animated.
#include <fmt/core.h>

#include <algorithm>

#include "mightysim/reports/plot.hpp"
#include "mightysim/reports/viewer.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

// figure7_all_runs.svg draws at most this many runs per condition (the first, in run order).
constexpr std::size_t kAllRunsPerCondition = 30;

// What a trial's panel says about the replay it shows: its cells, and under a carried-state
// profile the recorded fitness beside the clean replay's (they may differ).
std::string result_text(const Context& ctx, const results::Trial& t) {
  if (!t.replayed) return fmt::format("fitness {} ({} cells)", markup::fitness(t.fitness), t.cells);
  if (ctx.carried_state())
    return fmt::format("recorded {}, clean replay {} ({} cells)", markup::fitness(t.fitness),
                       markup::fitness(t.replayed->fitness), t.replayed->cells);
  return fmt::format("fitness {} ({} cells, charge {})", markup::fitness(t.fitness),
                     t.replayed->cells, markup::fitness(t.charge));
}

plot::WorldPanel trial_panel(const results::ConditionResults& c, const results::Trial& t) {
  plot::WorldPanel p;
  p.world = c.condition.world;
  p.condition = c.condition.name;
  p.run = t.run;
  return p;
}

// Every run's best path, the first kAllRunsPerCondition of each condition; each trial's files
// are read here, one at a time (the reader has checked them all).
void write_all_runs(const Context& ctx, std::string& md) {
  plot::WorldFigure fig;
  fig.title = "Every run's best path (clean replay) and marked cells";
  fig.panel_width = 170;
  fig.columns = 5;
  bool cut = false;
  for (const auto& c : ctx.results.conditions) {
    const std::size_t n = std::min(c.trials.size(), kAllRunsPerCondition);
    cut = cut || c.trials.size() > n;
    for (std::size_t i = 0; i < n; ++i) {
      const results::Trial& t = c.trials[i];
      plot::WorldPanel p = trial_panel(c, t);
      p.title = fmt::format("{}, run {}", c.condition.name, t.run);
      p.subtitle = result_text(ctx, t);
      const auto dir = results::trial_dir(ctx.results.dir, c.condition.name, t.run);
      p.path = results::read_best_path(dir / "best_path.tsv");
      if (ctx.has_replay()) p.cells = results::read_best_cells(dir / "best_cells.tsv");
      fig.panels.push_back(std::move(p));
    }
  }
  ctx.files.write("figure7_all_runs.svg", plot::world_figure_svg(fig));
  md += fmt::format(
      "Every run's best path: [`figure7_all_runs.svg`](figure7_all_runs.svg), one small panel per "
      "complete run and condition, with the same cells and path{}.\n\n",
      cut ? fmt::format("; of a condition with more than {0} complete runs only the first {0} "
                        "(in run order) are drawn",
                        kAllRunsPerCondition)
          : std::string());
}

class Figure7 final : public Section {
 public:
  std::string title(const Context&) const override {
    return "Figure 7: the world and the best paths";
  }
  std::optional<Mention> mention(const Context&) const override {
    return Mention{"Figure 7", true};
  }
  void render(const Context& ctx, std::string& md) const override {
    plot::WorldFigure fig;
    fig.title = "World and best path per condition";
    std::vector<std::string> recorded_and_replayed;
    for (const auto& c : ctx.results.conditions) {
      plot::WorldPanel p;
      if (c.best_trial) {
        const auto& t = c.trials[*c.best_trial];
        p = trial_panel(c, t);
        p.path = c.best_path;
        p.cells = c.best_cells;
        p.subtitle = fmt::format("run {}: {}", t.run, result_text(ctx, t));
        if (t.replayed)
          recorded_and_replayed.push_back(fmt::format(
              "{} run {}: recorded {}, clean replay {}", markup::escape(c.condition.name), t.run,
              markup::fitness(t.fitness), markup::fitness(t.replayed->fitness)));
      } else {
        p.world = c.condition.world;
        p.condition = c.condition.name;
        p.subtitle = "no complete trial";
      }
      p.title = c.condition.name;
      fig.panels.push_back(std::move(p));
    }
    ctx.files.write("figure7_best_paths.svg", plot::world_figure_svg(fig));
    md += "![Figure 7: world and best paths](figure7_best_paths.svg)\n\n";
    md +=
        "*Figure 7.* One panel per condition: the world (origin at the lower left, x and y in "
        "world units), its obstacles (grey), the charger (yellow), the coverage grid, the start "
        "pose (circle, with its heading), and the best trial's (highest recorded final fitness) "
        "best weights replayed from a clean state at the end of the trial: its path "
        "(`best_path.tsv`) solid blue during the coverage phase, dashed orange during the "
        "return-to-charger phase, ending at the black square";
    md += ctx.has_replay()
              ? ", and shaded the cells the simulator marked during that replay "
                "(`best_cells.tsv`, not rebuilt from the path), as many as the panel's cell "
                "count (`summary.json`'s `replayed.cells`)."
              : ". This folder (results format 1) does not record the cells the simulator "
                "marked, so none are shaded.";
    if (ctx.carried_state() && !recorded_and_replayed.empty())
      md += fmt::format(
          " Under this study's carried-state profile the recorded fitness depended on the "
          "evaluations before it, so the panel shows a replay that may score otherwise: {}.",
          markup::join(recorded_and_replayed, "; ", "; "));
    md += "\n\n";
    write_all_runs(ctx, md);
    std::vector<Table1Row> table1;
    for (std::size_t i = 0; i < ctx.results.conditions.size(); ++i)
      table1.push_back(ctx.table1_row(i));
    ctx.files.write("viewer.html", viewer_html(ctx.results, table1));
    md += fmt::format(
        "`viewer.html` animates the best path of each run (of the first {} runs of a condition "
        "and its best run) over the world, with play, pause and a step slider, colouring the "
        "cells as the robot covers them; Figure 8 and Table 1 beside it. One file that opens "
        "offline in a browser.\n\n",
        ViewerOptions{}.max_runs_per_condition);
  }
};

}  // namespace

std::unique_ptr<Section> figure7_section() {
  return std::make_unique<Figure7>();
}

}  // namespace mightysim::reports::sections
