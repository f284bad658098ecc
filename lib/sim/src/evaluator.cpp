// The Evaluator: orchestration only. It builds the kernel from the fitness registry's plan and
// runs each batch the way the config asks: the listing's order (listing_order.hpp), the robust
// protocol's episodes (robust.hpp), or one clean evaluation per row; the lane loop itself is
// kernel.cpp.
#include "mightysim/sim/evaluator.hpp"

#include <optional>
#include <stdexcept>

#include "kernel.hpp"
#include "listing_order.hpp"
#include "robot.hpp"
#include "robust.hpp"

namespace mightysim {

namespace detail {

struct EvaluatorState {
  Kernel kernel;
  std::optional<RobustEpisodes> robust;  // fitness.function = robust
  ListingOrder listing;

  EvaluatorState(const ModelConfig& model, FitnessPlan plan) : kernel(model, plan), listing(model) {
    if (plan.robust) robust.emplace(*plan.robust, model.world, kernel.max_moves());
  }
};

}  // namespace detail

Evaluator::Evaluator(const ModelConfig& config)
    : shape_(NetworkShape::from(config.network)),
      state_(std::make_unique<detail::EvaluatorState>(
          config, fitness_plan(config.fitness, config.fitness_context()))) {}
Evaluator::~Evaluator() = default;
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;

void Evaluator::evaluate(std::span<const double> positions, std::span<EpisodeResult> results,
                         std::span<const std::uint64_t> episode_keys) {
  detail::EvaluatorState& s = *state_;
  if (s.robust)
    s.robust->run(s.kernel, positions, results, nullptr, episode_keys);
  else if (s.listing.applies())
    s.listing.run(s.kernel, positions, results);
  else
    s.kernel.run(positions, results, nullptr);
}

void Evaluator::set_chains(int chains) {
  if (chains < 1) throw std::invalid_argument("Evaluator::set_chains: need at least 1");
  state_->listing.set_chains(chains);
}

EpisodeResult Evaluator::evaluate_one(std::span<const double> weights, std::vector<PathPoint>* path,
                                      std::uint64_t episode_key, std::vector<CellMark>* cells) {
  EpisodeResult result;
  const std::span<EpisodeResult> one(&result, 1);
  const detail::Recording record{path, cells};
  const detail::Recording* recording = path || cells ? &record : nullptr;
  detail::EvaluatorState& s = *state_;
  if (s.robust) {
    const std::uint64_t keys[1] = {episode_key};
    s.robust->run(s.kernel, weights, one, recording, keys);
  } else {
    s.kernel.run(weights, one, recording);
  }
  return result;
}

SensorReading sense_at(const ModelConfig& config, const Pose& pose) {
  detail::Robot robot(config);
  robot.reserve(1);
  robot.place(0, pose);
  std::vector<detail::Lane> inputs(NetworkShape::from(config.network).inputs(),
                                   detail::Lane::Zero());
  robot.initial_sensors(0, inputs.data());
  return {inputs[detail::kLeftWhisker][0], inputs[detail::kRightWhisker][0],
          inputs[detail::kIr][0]};
}

}  // namespace mightysim
