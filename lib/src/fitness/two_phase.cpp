// two_phase (the paper's text): coverage for up to coverage_steps moves, ending with the bonus
// coverage_steps - j once the target is reached at 0-based step j; then, from where it ended,
// up to charge_steps moves seeking the charger, ending with the bonus charge_steps - j.
#include "two_phase_task.hpp"

namespace mightysim {
namespace fitness_detail {

TwoPhaseTask::TwoPhaseTask(const ModelConfig& config, TwoPhaseOptions options)
    : options_(options),
      coverage_steps_(config.fitness.coverage_steps),
      charge_steps_(config.fitness.charge_steps),
      target_(config.coverage_target()),
      exactly_(config.fitness.coverage_test == CoverageTest::exactly),
      high_(config.network.battery_input == BatteryInput::text ? 1.0 : -1.0) {}

void TwoPhaseTask::start(int slot) {
  state_[slot] = TwoPhaseState{};
  if (!options_.coverage_phase) state_[slot].phase = state_[slot].last = Phase::charge;
}

double TwoPhaseTask::battery_input(int slot) const {
  return state_[slot].phase == Phase::coverage ? high_ : -high_;
}

bool TwoPhaseTask::after_move(int slot, const MoveInfo& move, CoverageCells& cells) {
  TwoPhaseState& s = state_[slot];
  EpisodeResult& r = s.r;
  s.last = s.phase;
  if (s.phase == Phase::coverage) {
    r.cells += cells.mark(slot, move.mark_x, move.mark_y);
    const int j = s.step++;
    const bool reached = exactly_ ? r.cells == target_ : r.cells >= target_;
    if (!reached && s.step < coverage_steps_) return false;
    if (reached) r.coverage_bonus = coverage_steps_ - j;
    r.steps_coverage = j + 1;
    if (!options_.charge_phase || charge_steps_ == 0) return true;
    s.phase = Phase::charge;
    s.step = 0;
    return false;
  }
  const int j = s.step++;
  if (!move.charged && s.step < charge_steps_) return false;
  if (move.charged) r.charge_bonus = charge_steps_ - j;
  r.steps_charge = j + 1;
  return true;
}

EpisodeResult TwoPhaseTask::result(int slot) const {
  EpisodeResult r = state_[slot].r;
  r.coverage = options_.alpha * (r.cells + r.coverage_bonus);
  r.charge = options_.beta * r.charge_bonus;
  r.fitness = r.coverage + r.charge;
  return r;
}

}  // namespace fitness_detail

FitnessFunction two_phase_function() {
  return {
      "two_phase",
      "the paper's text: cells covered (+ coverage_steps - j once the target is reached), then "
      "the return to the charger (+ charge_steps - j); coverage = cells + coverage bonus, charge = "
      "charge bonus; at most cells + coverage_steps + charge_steps",
      {},
      nullptr,
      [](const ModelConfig& c) {
        return std::make_unique<fitness_detail::TwoPhaseTask>(c, fitness_detail::TwoPhaseOptions{});
      }};
}

}  // namespace mightysim
