// two_phase (the paper's text): coverage for up to coverage_steps moves, ending with the bonus
// coverage_steps - j once the target is reached at 0-based step j; then, from where it ended,
// up to charge_steps moves seeking the charger, ending with the bonus charge_steps - j.
#include "mightysim/fitness/fitness.hpp"

namespace mightysim {

TwoPhaseTask::TwoPhaseTask(const FitnessConfig& config, const FitnessContext& context,
                           TwoPhaseOptions options)
    : options_(options),
      coverage_steps_(config.coverage_steps),
      charge_steps_(config.charge_steps),
      target_(config.target(context.cells)),
      exactly_(config.coverage_test == CoverageTest::exactly),
      high_(context.battery_high) {}

EpisodeResult TwoPhaseTask::result(int slot) const {
  EpisodeResult r = state_[slot].r;
  r.coverage = options_.alpha * (r.cells + r.coverage_bonus);
  r.charge = options_.beta * r.charge_bonus;
  r.fitness = r.coverage + r.charge;
  return r;
}

FitnessFunction two_phase_function() {
  return {
      "two_phase",
      "the paper's text: cells covered (+ coverage_steps - j once the target is reached), then "
      "the return to the charger (+ charge_steps - j); coverage = cells + coverage bonus, charge = "
      "charge bonus; at most cells + coverage_steps + charge_steps",
      {},
      nullptr,
      [](const FitnessConfig& c, const FitnessContext& context) {
        return FitnessPlan{TwoPhaseTask(c, context, TwoPhaseOptions{}), {}};
      }};
}

}  // namespace mightysim
