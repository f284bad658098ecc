#include "mightysim/trial_files.hpp"

#include <nlohmann/json.hpp>

#include "mightysim/io.hpp"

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
  write_file_atomically(dir / "generations.csv", generations_csv);
  write_weights(dir / "best.weights", result.best);
  write_file_atomically(dir / "best_path.tsv", format_best_path(result.best_path));
  write_file_atomically(dir / "summary.json", trial_summary_json(config, result));
}

}  // namespace mightysim
