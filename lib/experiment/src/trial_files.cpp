#include "mightysim/experiment/trial_files.hpp"

#include <nlohmann/json.hpp>

#include "mightysim/core/io.hpp"

namespace mightysim {

std::string trial_summary_json(const ModelConfig& config, const TrainingResult& result) {
  const EpisodeResult& r = result.best_result;
  nlohmann::ordered_json j;
  j["seed"] = result.seed;
  j["generations"] = config.pso.generations;
  j["fitness"] = r.fitness;
  j["coverage"] = r.coverage;
  j["charge"] = r.charge;
  j["cells"] = r.cells;
  j["coverage_bonus"] = r.coverage_bonus;
  j["charge_bonus"] = r.charge_bonus;
  j["steps_coverage"] = r.steps_coverage;
  j["steps_charge"] = r.steps_charge;
  return j.dump(2) + "\n";
}

void write_trial_files(const std::filesystem::path& dir, const ModelConfig& config,
                       const TrainingResult& result, const std::string& generations_csv) {
  const std::string contents[] = {generations_csv, format_weights(result.best),
                                  format_best_path(result.best_path),
                                  trial_summary_json(config, result)};
  static_assert(std::size(contents) == std::size(kTrialFiles));
  for (std::size_t i = 0; i < std::size(kTrialFiles); ++i)
    write_file_atomically(dir / kTrialFiles[i].name, contents[i], kTrialFiles[i].fault_point);
}

}  // namespace mightysim
