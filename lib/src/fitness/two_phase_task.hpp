#pragma once
// The two-phase evaluation of the paper's text (coverage, then the return to the charger) and
// its one-phase and weighted variants.
#include "mightysim/fitness.hpp"

namespace mightysim::fitness_detail {

struct TwoPhaseOptions {
  bool coverage_phase = true;
  bool charge_phase = true;
  double alpha = 1;  // weight of the coverage component
  double beta = 1;   // weight of the charge component
};

struct TwoPhaseState {
  Phase phase = Phase::coverage;
  Phase last = Phase::coverage;
  int step = 0;  // 0-based step within the current phase
  EpisodeResult r;
};

class TwoPhaseTask final : public TaskWithState<TwoPhaseState> {
 public:
  TwoPhaseTask(const ModelConfig& config, TwoPhaseOptions options);
  void start(int slot) override;
  double battery_input(int slot) const override;
  bool after_move(int slot, const MoveInfo& move, CoverageCells& cells) override;
  Phase phase(int slot) const override { return state_[slot].last; }
  EpisodeResult result(int slot) const override;

 private:
  TwoPhaseOptions options_;
  int coverage_steps_, charge_steps_, target_;
  bool exactly_;
  double high_;  // the battery input in the coverage phase
};

}  // namespace mightysim::fitness_detail
