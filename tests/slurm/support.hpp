#pragma once
// Helpers of the tests of `mightysim slurm`: child processes, scratch folders, results-folder
// comparison and provenance.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mightysim::slurm_test {

namespace fs = std::filesystem;

inline const std::string kBinary = MIGHTYSIM_BINARY;
inline const fs::path kSource = MIGHTYSIM_SOURCE_DIR;

struct Result {
  int status = -1;     // exit status, or 128 + signal
  std::string output;  // stdout and stderr together
};

// Runs `argv` (argv[0] found on PATH) with our environment, less the SLURM_* variables of a job
// (SLURM_CONF stays), plus the `env` entries ("NAME=value").
Result run(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});
Result run_mightysim(const std::vector<std::string>& args,
                     const std::vector<std::string>& env = {});

std::string slurp(const fs::path& path);
void write_text(const fs::path& path, const std::string& text);

// A new empty folder under this process's scratch root (removed when the suite ends).
fs::path scratch(const std::string& name);

// configs/quick.ini with `generations = G` and the study named `name`: the paper's design with
// its 3 conditions x 3 runs = 9 trials.
std::string quick_config(int generations, const std::string& name);

// Every file of a results folder except provenance.jsonl, report/ and slurm/ (they differ by
// design between layouts), by relative path.
std::map<std::string, std::string> result_files(const fs::path& dir);
// Adds a failure for each file that differs or exists on one side only.
void expect_same_results(const fs::path& expected, const fs::path& found);

std::vector<nlohmann::json> provenance(const fs::path& dir);
// The trials each provenance line records as completed, counted over all lines.
std::map<std::string, int> completed_trial_counts(const std::vector<nlohmann::json>& lines);
// Trial keys "condition/runk" of the trials complete in DIR (their summary.json exists).
std::vector<std::string> complete_trials(const fs::path& dir);

// The value of `key=` in a line of `scontrol show job -o` (up to the next space); "" if none.
std::string field(const std::string& record, const std::string& key);

}  // namespace mightysim::slurm_test
