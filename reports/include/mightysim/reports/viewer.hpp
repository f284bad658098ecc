#pragma once
// report/viewer.html: one self-contained page (data, script and style inline, no network) that
// animates each run's best path over the world and shows Figure 8 and Table 1 (docs/report.md,
// "The viewer"). The script and style are reports/viewer/viewer.{js,css}, embedded at build time.
#include <cstddef>
#include <string>
#include <vector>

#include "mightysim/results/reader.hpp"

namespace mightysim::reports {

// One row of the report's Table 1, as report.md prints it (the viewer shows the same text).
struct Table1Row {
  std::string condition;
  std::string best_fitness;  // "—" when the condition has no complete trial
  std::string best_run;
  std::string runs;
  std::string mean;
  std::string sd;
};

struct ViewerOptions {
  // The page embeds the best paths of at most this many runs per condition (the first in run
  // order, plus the best run); a study with more says so on the page.
  std::size_t max_runs_per_condition = 30;
};

// The page for the results folder `results` (read by results::read_results). Reads every
// embedded trial's best_path.tsv; throws InputError naming the file when one is damaged (the
// reader has checked them all before).
std::string viewer_html(const results::ResultsFolder& results, const std::vector<Table1Row>& table1,
                        const ViewerOptions& options = {});

}  // namespace mightysim::reports
