#pragma once
// What the tests of `mightysim slurm` add to tests/support: other programs as children (bash,
// sha256sum, sbatch, scontrol), the test study's config, and provenance.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.hpp"
#include "results_folder.hpp"

namespace mightysim::slurm_test {

using namespace mightysim::test_support;

// Runs `argv` (argv[0] found on PATH, or mightysim when it is "mightysim") with our
// environment less SLURM_* plus `env` ("NAME=value").
Result run_program(std::vector<std::string> argv, const std::vector<std::string>& env = {});

void write_text(const fs::path& path, const std::string& text);

// configs/quick.ini with `generations = G` and the study named `name`: the paper's design with
// its 3 conditions x 3 runs = 9 trials.
std::string quick_config(int generations, const std::string& name);

std::vector<nlohmann::json> provenance(const fs::path& dir);
// How many provenance lines list each trial as completed by their invocation.
std::map<std::string, int> completed_trial_counts(const std::vector<nlohmann::json>& lines);
// "condition/runk" of the trials complete in DIR (their summary.json exists), sorted.
std::vector<std::string> complete_trial_keys(const fs::path& dir);

// The value of `key=` in a line of `scontrol show job -o` (up to the next space); "" if none.
std::string field(const std::string& record, const std::string& key);

}  // namespace mightysim::slurm_test
