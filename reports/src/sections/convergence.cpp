// Section "Convergence": the generation at which each mean curve reaches 90, 95 and 99 % of its
// improvement; convergence.csv.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

// True when every condition's coverage phase lasts until all cells are covered (target 0, or
// the world's cell count).
bool uses_all_cells_rule(const results::ResultsFolder& r) {
  return std::all_of(
      r.conditions.begin(), r.conditions.end(), [](const results::ConditionResults& c) {
        const auto it = c.condition.config.find("fitness.coverage_target");
        if (it == c.condition.config.end()) return false;
        const results::World& w = c.condition.world;
        const long cells = std::lround(w.width / w.cell) * std::lround(w.height / w.cell);
        return it->second == "0" || it->second == std::to_string(cells);
      });
}

class Convergence final : public Section {
 public:
  std::string title(const Context&) const override { return "Convergence"; }
  std::optional<Mention> mention(const Context&) const override {
    return Mention{"convergence", false};
  }
  void render(const Context& ctx, std::string& md) const override {
    md +=
        "The first generation at which a condition's mean curve reaches 90%, 95% and 99% of its "
        "total improvement (final mean minus generation-0 mean).";
    md += uses_all_cells_rule(ctx.results)
              ? " A fraction of the final value would say nothing here: under "
                "the all-cells (400-cell) rule every curve starts near its "
                "final value.\n\n"
              : "\n\n";
    markup::Table t = markup::Table::numeric(
        {"Condition", "Generation 0 mean", "Final mean", "Improvement", "90%", "95%", "99%"});
    markup::Csv csv{{"condition", "mean_generation_0", "mean_final", "improvement", "generation_90",
                     "generation_95", "generation_99"},
                    {}};
    bool none = false;
    for (std::size_t i : ctx.with_data) {
      const auto& mean = ctx.curves[i].mean;
      const auto& name = ctx.condition_name(i);
      const double d = mean.back() - mean.front();
      std::vector<std::string> gens, cgen;
      for (double fraction : {0.90, 0.95, 0.99}) {
        const auto g = reach_generation(mean, fraction);
        gens.push_back(g ? fmt::format("{}", *g) : markup::kUndefined);
        cgen.push_back(g ? fmt::format("{}", *g) : "");
      }
      none = none || !(d > 0);
      t.rows.push_back({markup::escape(name), markup::three_decimals(mean.front()),
                        markup::three_decimals(mean.back()), markup::three_decimals(d), gens[0],
                        gens[1], gens[2]});
      csv.rows.push_back({name, markup::csv_number(mean.front()), markup::csv_number(mean.back()),
                          markup::csv_number(d), cgen[0], cgen[1], cgen[2]});
    }
    md += t.text() + "\n";
    if (none)
      md +=
          "A condition whose mean curve did not improve (improvement 0) has no convergence "
          "generation (—).\n\n";
    ctx.files.write("convergence.csv", csv);
    md += "File: `convergence.csv`.\n\n";
  }
};

}  // namespace

std::unique_ptr<Section> convergence_section() {
  return std::make_unique<Convergence>();
}

}  // namespace mightysim::reports::sections
