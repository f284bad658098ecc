#pragma once
// The report of a results folder: report.md, one CSV per table, the curves CSV and the SVG
// figures (docs/report.md). It depends only on the folder, so re-running it gives identical
// files; only the lines between the provenance markers depend on when and where the study ran.
#include <filesystem>
#include <string>
#include <vector>

namespace mightysim::reports {

struct ReportOptions {
  double alpha = 0.05;         // significance level of every test, 0 < alpha < 1
  bool print_warnings = true;  // name each skipped trial file on stderr
};

// What write_report did, for the caller's message and for tests.
struct ReportOutcome {
  std::vector<std::string> files;     // written, relative to out_dir, in writing order
  std::vector<std::string> warnings;  // the reader's warnings (skipped files), as printed
  std::size_t trials_expected = 0;
  std::size_t trials_complete = 0;
};

// Reads results_dir and writes the report into out_dir (created if needed). Throws
// mightysim::InputError when the manifest is missing or unreadable or alpha is out of range;
// missing or truncated trial files are skipped, named on stderr and at the top of the report.
ReportOutcome write_report(const std::filesystem::path& results_dir,
                           const std::filesystem::path& out_dir, const ReportOptions& options = {});

// The lines that mark the provenance block in report.md (date, host, run time): the only
// lines that may differ between reports of a sharded and an unsharded run of one study.
inline constexpr const char* kProvenanceBegin = "<!-- provenance:begin -->";
inline constexpr const char* kProvenanceEnd = "<!-- provenance:end -->";

}  // namespace mightysim::reports
