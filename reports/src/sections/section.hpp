#pragma once
// A section of report.md (docs/report.md, "Sections of report.md") and what the sections share:
// the results folder, the statistics computed once for all of them, and the report folder they
// write their CSV and SVG files to. The sections and their order are in list.hpp.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "list.hpp"
#include "mightysim/reports/markup.hpp"
#include "mightysim/reports/report.hpp"
#include "mightysim/reports/viewer.hpp"
#include "mightysim/results/reader.hpp"
#include "mightysim/stats/paper.hpp"

namespace mightysim::reports::sections {

// The report folder. Every file is written to a temporary file and renamed, and named in
// ReportOutcome::files in writing order.
class OutputFolder {
 public:
  OutputFolder(std::filesystem::path dir, ReportOutcome& outcome);
  void write(const std::string& name, const std::string& content);
  void write(const std::string& name, const markup::Csv& csv);
  // A file of a previous report that this one does not write.
  void remove(const std::string& name);

 private:
  std::filesystem::path dir_;
  ReportOutcome& outcome_;
};

// A condition's mean gbest curve with the 95 % confidence band of the mean; sd, low and high are
// NaN where fewer than 2 runs reach the generation.
struct Curve {
  std::vector<double> mean, sd, low, high;
  std::vector<std::size_t> n;
};

// The final fitness over a condition's complete runs (Table 1, the viewer).
struct FinalFitness {
  const results::Trial* best = nullptr;  // highest final fitness; null without complete runs
  std::size_t runs = 0;
  double mean = 0, median = 0, mean_coverage = 0, mean_charge = 0;
  std::optional<double> sd;  // undefined with a single run
};

struct Context {
  Context(const results::ResultsFolder& results, double alpha, OutputFolder& files);

  const results::ResultsFolder& results;
  const double alpha;
  const std::string alpha_text;  // as the report prints it
  OutputFolder& files;

  // Per condition, in manifest order.
  std::vector<Curve> curves;
  std::vector<FinalFitness> finals;
  std::vector<std::size_t> with_data;  // the conditions with at least 1 complete run
  std::vector<std::size_t> with_runs;  // ... with at least 2, enough for run-level tests
  std::size_t min_runs = 0;            // the fewest complete runs of a condition

  const std::string& condition_name(std::size_t i) const;
  // The value of a config key across the conditions: one value when they agree, else
  // "a (ff), b (td1)", or with more than kConditionsNamedPerValue conditions each distinct
  // value with its count, "a (12 conditions), b (24 conditions)"; numbers in their shortest
  // form; "?" where a condition lacks the key.
  std::string value_across(const std::string& key) const;
  static constexpr std::size_t kConditionsNamedPerValue = 6;
  // The study's factors (its sweeps; "base" first), as the manifest names them; empty without
  // sweeps. Every condition has a level of each.
  std::vector<std::string> factor_names() const;
  // Condition i's level of factor f (an index into factor_names()).
  const std::string& factor_level(std::size_t i, std::size_t f) const;
  // True when every condition carries the name of one of the paper's architectures.
  bool conditions_are_the_papers() const;
  // Whether an evaluation's result can depend on the evaluations before it: some condition has
  // `fitness.state = carried` or `network.buffer = persistent` (the listing's profile). Then the
  // recorded result and the clean replay (summary.json's `replayed`) may differ.
  bool carried_state() const;
  // Whether the folder records the clean replay (results format 2: replayed, best_cells.tsv).
  bool has_replay() const;
  // The highest fitness condition i's function can give (summary.json's fitness_max, the
  // largest over its complete trials); none without one.
  std::optional<double> fitness_max(std::size_t i) const;
  // Which of the two rules that decide the paper's numbers the study used (Markdown).
  std::string profile_sentence() const;
  // Table 1's row of condition i, as report.md and viewer.html print it.
  Table1Row table1_row(std::size_t i) const;
};

// The paper's architecture under a condition's name (ff, td1, td2), if it is one of them.
const stats::PaperArchitecture* paper_architecture(const std::string& condition);

// "A vs B".
std::string pair_name(const std::string& a, const std::string& b);

// The generation at which `mean` first reaches `fraction` of its total improvement; none when
// the curve does not improve.
std::optional<std::size_t> reach_generation(const std::vector<double>& mean, double fraction);

// How the report's opening sentence names a section ("Table 1").
struct Mention {
  std::string name;
  bool paper = false;  // the section is one of the paper's tables or figures
};

class Section {
 public:
  virtual ~Section() = default;
  // Whether the study has what the section is about (a sweep's factors); a section that does
  // not apply is left out, and the numbers of the sections after it close up.
  virtual bool applies(const Context&) const { return true; }
  // The heading, after "## N. ".
  virtual std::string title(const Context& context) const = 0;
  // How the opening sentence names the section; none (the default) leaves it out.
  virtual std::optional<Mention> mention(const Context&) const { return std::nullopt; }
  // Appends the section's text after its heading to `markdown`, and writes its files.
  virtual void render(const Context& context, std::string& markdown) const = 0;
};

#define MIGHTYSIM_DECLARE_SECTION(name) std::unique_ptr<Section> name##_section();
MIGHTYSIM_REPORT_SECTIONS(MIGHTYSIM_DECLARE_SECTION)
#undef MIGHTYSIM_DECLARE_SECTION

}  // namespace mightysim::reports::sections
