#include "mightysim/reports/iohprofiler.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "mightysim/core/error.hpp"
#include "mightysim/results/reader.hpp"

namespace mightysim::reports {

namespace {

namespace fs = std::filesystem;
using OrderedJson = nlohmann::ordered_json;

// IOHexperimenter's JSON index format from this version on names the .dat columns in
// `attributes`; IOHanalyzer reads it.
constexpr const char* kIohFormatVersion = "0.3.3";

const std::string& config_value(const results::Condition& condition, const std::string& key) {
  const auto it = condition.config.find(key);
  if (it == condition.config.end())
    throw InputError(
        fmt::format("manifest.json: condition '{}' has no key '{}'", condition.name, key));
  return it->second;
}

long long positive_integer(const results::Condition& condition, const std::string& key) {
  const std::string& text = config_value(condition, key);
  try {
    std::size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("manifest.json: condition '{}': {} = '{}' is not a positive integer",
                               condition.name, key, text));
}

std::string algorithm_info(const results::Condition& condition) {
  if (condition.overrides.empty()) return "mightysim study condition (no overrides)";
  std::string info = "mightysim study condition:";
  for (const auto& [key, value] : condition.overrides) info += fmt::format(" {}={}", key, value);
  return info;
}

// A run's .dat block: the header, then `evals value` at generation 0, at each generation whose
// gbest exceeds the last line's, and at the last generation. Returns the evaluation count at
// which the final best was first reached.
long long append_run(std::string& dat, const std::vector<double>& gbest, long long particles) {
  dat += "evaluations raw_y\n";
  const auto evals_after = [&](std::size_t generation) {
    return static_cast<long long>(generation + 1) * particles;
  };
  double last = gbest.front();
  long long best_evals = evals_after(0);
  dat += fmt::format("{} {}\n", evals_after(0), last);
  for (std::size_t g = 1; g < gbest.size(); ++g) {
    if (gbest[g] > last) {
      last = gbest[g];
      best_evals = evals_after(g);
      dat += fmt::format("{} {}\n", evals_after(g), last);
    } else if (g + 1 == gbest.size()) {
      dat += fmt::format("{} {}\n", evals_after(g), last);
    }
  }
  return best_evals;
}

}  // namespace

IohExport build_iohprofiler_export(const fs::path& dir, const IohExportOptions& options) {
  const results::ResultsFolder folder = results::read_results(dir);
  IohExport out;
  out.warnings = folder.warnings;
  for (const results::ConditionResults& cr : folder.conditions) {
    const results::Condition& condition = cr.condition;
    if (cr.trials.empty()) {
      out.warnings.push_back(fmt::format(
          "condition '{}' has no complete trial; it is left out of the export", condition.name));
      continue;
    }
    const std::string& function = config_value(condition, "fitness.function");
    const auto id = options.function_ids.find(function);
    if (id == options.function_ids.end())
      throw InputError(
          fmt::format("manifest.json: condition '{}': fitness.function = '{}' is not "
                      "a function of this build ('mightysim fitness --list')",
                      condition.name, function));
    const long long particles = positive_integer(condition, "pso.particles");

    const std::string stem = fmt::format("f{}_{}", id->second, function);
    const fs::path dat_path =
        fs::path(fmt::format("data_{}", stem)) /
        fmt::format("IOHprofiler_f{}_DIM{}.dat", id->second, kIohNominalDimension);
    std::string dat;
    OrderedJson runs = OrderedJson::array();
    for (const results::Trial& trial : cr.trials) {
      const fs::path csv = results::trial_dir(dir, condition.name, trial.run) / "generations.csv";
      const std::vector<double> gbest = results::read_gbest_curve(csv, condition.generations);
      if (gbest.back() != trial.fitness)
        throw InputError(
            fmt::format("{}: final gbest_fitness {} differs from summary.json's "
                        "fitness {}",
                        csv.string(), gbest.back(), trial.fitness));
      const long long best_evals = append_run(dat, gbest, particles);
      OrderedJson run;
      run["instance"] = 1;
      run["evals"] = static_cast<long long>(gbest.size()) * particles;
      run["best"] = {{"evals", best_evals}, {"y", trial.fitness}};
      run["run"] = trial.run;
      run["seed"] = trial.seed;
      runs.push_back(std::move(run));
      ++out.runs;
    }

    OrderedJson index;
    index["version"] = kIohFormatVersion;
    index["suite"] = options.suite;
    index["function_id"] = id->second;
    index["function_name"] = function;
    index["maximization"] = true;
    index["algorithm"] = {{"name", condition.name}, {"info", algorithm_info(condition)}};
    index["attributes"] = {"evaluations", "raw_y"};
    index["experiment_attributes"] =
        OrderedJson::array({{{"study", folder.manifest.study_name}},
                            {{"config_hash", folder.manifest.config_hash}},
                            {{"program_version", folder.manifest.program_version}}});
    index["run_attributes"] = {"run", "seed"};
    index["scenarios"] = OrderedJson::array({{{"dimension", kIohNominalDimension},
                                              {"path", dat_path.generic_string()},
                                              {"runs", std::move(runs)}}});

    const fs::path folder_name = condition.name;
    out.files.push_back(
        {folder_name / fmt::format("IOHprofiler_{}.json", stem), index.dump(2) + "\n"});
    out.files.push_back({folder_name / dat_path, std::move(dat)});
    ++out.conditions;
  }
  return out;
}

}  // namespace mightysim::reports
