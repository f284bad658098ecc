#include "mightysim/training.hpp"

#include <fmt/core.h>

#include "mightysim/pso.hpp"

namespace mightysim {

TrainingResult train(const ModelConfig& config, std::uint64_t seed,
                     const std::function<void(const GenerationLog&)>& on_generation,
                     const std::atomic<bool>* cancel) {
  config.validate();
  Evaluator evaluator(config);
  const NetworkShape shape = evaluator.shape();
  Pso pso(config.pso, shape.weight_count(), seed);
  std::vector<EpisodeResult> episodes(config.pso.particles);
  const BatchObjective objective = [&](std::span<const double> positions, std::span<double> fitness) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    evaluator.evaluate(positions, episodes);
    for (std::size_t p = 0; p < episodes.size(); ++p) fitness[p] = episodes[p].fitness;
  };
  TrainingResult result;
  result.seed = seed;
  pso.run(objective, [&](const GenerationRecord& record) {
    if (record.gbest_improved_by >= 0) result.best_result = episodes[record.gbest_improved_by];
    if (on_generation)
      on_generation({record.generation, record.gbest_fitness, result.best_result.coverage, result.best_result.charge,
                     record.population_mean, record.population_best});
  });
  const auto gbest = pso.gbest_position();
  result.best = {shape, std::vector<double>(gbest.begin(), gbest.end())};
  const EpisodeResult replay = evaluator.evaluate_one(gbest, &result.best_path);
  if (!(replay == result.best_result))
    throw std::logic_error(fmt::format("re-evaluating the gbest gave fitness {} instead of the recorded {}",
                                       replay.fitness, result.best_result.fitness));
  return result;
}

std::string generations_csv_header() {
  return "generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,population_best\n";
}

std::string generations_csv_line(const GenerationLog& log) {
  return fmt::format("{},{},{},{},{},{}\n", log.generation, log.gbest_fitness, log.gbest_coverage, log.gbest_charge,
                     log.population_mean, log.population_best);
}

std::string format_best_path(const std::vector<PathPoint>& path) {
  std::string out = "x\ty\tphase\n";
  for (const auto& p : path)
    out += fmt::format("{:.17g}\t{:.17g}\t{}\n", p.x, p.y, p.phase == Phase::coverage ? "coverage" : "charge");
  return out;
}

std::string format_paper_path(const std::vector<PathPoint>& path) {
  std::string out;
  for (const auto& p : path) out += fmt::format("{:f}\t{:f}\n", p.x, p.y);
  return out;
}

std::string paper_fitness_line(const GenerationLog& log) { return fmt::format("{}\n", log.gbest_fitness); }

}  // namespace mightysim
