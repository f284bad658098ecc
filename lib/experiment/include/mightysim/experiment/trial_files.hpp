#pragma once
#include <filesystem>
#include <string>

#include "mightysim/config/model.hpp"
#include "mightysim/experiment/training.hpp"

namespace mightysim {

// The files of a complete trial, in the order they are written (summary.json last: its presence
// marks the trial complete), with each one's fault injection point (mightysim/core/fault.hpp).
struct TrialFile {
  const char* name;
  const char* fault_point;
};
inline constexpr TrialFile kTrialFiles[] = {{"generations.csv", "trial.generations"},
                                            {"best.weights", "trial.weights"},
                                            {"best_path.tsv", "trial.path"},
                                            {"summary.json", "trial.summary"}};

// summary.json of a trial: seed, final fitness and its components, steps (no wall times).
std::string trial_summary_json(const ModelConfig& config, const TrainingResult& result);

// Writes generations.csv, best.weights, best_path.tsv and summary.json into `dir`, each
// atomically; summary.json goes last, so its presence marks a complete trial.
void write_trial_files(const std::filesystem::path& dir, const ModelConfig& config,
                       const TrainingResult& result, const std::string& generations_csv);

}  // namespace mightysim
