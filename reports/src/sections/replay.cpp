// Section "Recorded versus replayed": each trial's recorded final best fitness beside the clean
// replay of its best weights (summary.json's fitness and replayed.fitness); replay.csv.
#include <fmt/core.h>

#include <cmath>

#include "mightysim/stats/descriptive.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

// A run "changes" when its replay differs from the recorded fitness by more than this fraction
// of the recorded fitness.
constexpr double kChangeFraction = 0.01;

class Replay final : public Section {
 public:
  std::string title(const Context&) const override { return "Recorded versus replayed"; }
  std::optional<Mention> mention(const Context&) const override {
    return Mention{"recorded versus replayed", false};
  }
  void render(const Context& ctx, std::string& md) const override {
    if (!ctx.has_replay()) {
      md +=
          "This folder (results format 1) does not record the clean replay of the best "
          "weights; a study run by this version does (`summary.json`'s `replayed`).\n\n";
      ctx.files.remove("replay.csv");  // a previous report's
      return;
    }
    md += fmt::format(
        "At the end of each trial the study evaluates the final best weights once more, from a "
        "clean state (`summary.json`'s `replayed`; Figure 7 draws that replay). The recorded "
        "fitness is the one the weights scored when they became the global best (Table 1's). "
        "Difference = replayed - recorded; a run changes when |difference| > {} % of the "
        "recorded fitness. {}\n\n",
        kChangeFraction * 100,
        ctx.carried_state()
            ? "This study carries state from one evaluation to the next (`fitness.state = "
              "carried` or `network.buffer = persistent`), so a recorded fitness depended on the "
              "evaluations before it, and the replay may differ."
            : "This study's profile starts every evaluation from a clean state, so the two must "
              "agree exactly.");
    markup::Table t = markup::Table::numeric({"Condition", "Runs", "Mean recorded", "Mean replayed",
                                              "Mean difference", "Runs changed by > 1 %",
                                              "Largest absolute difference"});
    markup::Csv csv{{"condition", "run", "recorded_fitness", "replayed_fitness", "difference"}, {}};
    std::size_t all_runs = 0, all_changed = 0;
    for (std::size_t i : ctx.with_data) {
      const auto& c = ctx.results.conditions[i];
      std::vector<double> recorded, replayed, difference;
      std::size_t changed = 0;
      double largest = 0;
      for (const auto& trial : c.trials) {
        if (!trial.replayed) continue;  // a format 2 summary always has it
        const double d = trial.replayed->fitness - trial.fitness;
        recorded.push_back(trial.fitness);
        replayed.push_back(trial.replayed->fitness);
        difference.push_back(d);
        if (std::fabs(d) > kChangeFraction * std::fabs(trial.fitness)) ++changed;
        largest = std::max(largest, std::fabs(d));
        csv.rows.push_back({c.condition.name, fmt::format("{}", trial.run),
                            markup::csv_number(trial.fitness),
                            markup::csv_number(trial.replayed->fitness), markup::csv_number(d)});
      }
      if (recorded.empty()) continue;
      all_runs += recorded.size();
      all_changed += changed;
      t.rows.push_back({markup::escape(c.condition.name), fmt::format("{}", recorded.size()),
                        markup::three_decimals(stats::mean(recorded)),
                        markup::three_decimals(stats::mean(replayed)),
                        markup::three_decimals(stats::mean(difference)),
                        fmt::format("{} of {}", changed, recorded.size()),
                        markup::fitness(largest)});
    }
    md += t.text() + "\n";
    md += fmt::format(
        "Over the study, {} of {} runs change by more than 1 %.{} File: `replay.csv`.\n\n",
        all_changed, all_runs,
        all_changed > 0 ? " Table 1 reports the recorded fitness; for such runs it is not what "
                          "the weights score from a clean start."
                        : "");
    ctx.files.write("replay.csv", csv);
  }
};

}  // namespace

std::unique_ptr<Section> replay_section() {
  return std::make_unique<Replay>();
}

}  // namespace mightysim::reports::sections
