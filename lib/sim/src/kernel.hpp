#pragma once
// The lane loop of the lockstep kernel (private to lib/sim; kernel.cpp). It owns the lanes of a
// batch and orchestrates a step: the network (network.hpp), the robot's move and sensors
// (robot.hpp), robust noise (robust.hpp), exact repeats (repeats.hpp), the cell ranges
// (coverage.hpp), quiet moves, then the fitness task of every lane that needs it, and compacts
// finished lanes away. The robust protocol (robust.cpp) and the listing's order
// (listing_order.cpp) run batches through it; the Evaluator (evaluator.cpp) picks which.
#include <cstdint>
#include <span>
#include <vector>

#include "coverage.hpp"
#include "lanes.hpp"
#include "mightysim/config/model.hpp"
#include "mightysim/fitness/fitness.hpp"
#include "mightysim/world/episode.hpp"
#include "mightysim/world/path.hpp"
#include "network.hpp"
#include "repeats.hpp"
#include "robot.hpp"
#include "robust.hpp"

namespace mightysim::detail {

// How one evaluation starts: its pose and, for robust episodes, its noise.
struct EpisodeSetup {
  Pose start;
  const NoiseTable* noise = nullptr;
  const double* carried_inputs = nullptr;  // fitness.state = carried: inputs dx .. IR to start from
  double carried_charged = 0;
  const double* buffer = nullptr;  // network.buffer = persistent: the delay slots
};

// What evaluate_one records of its one evaluation; either may be null.
struct Recording {
  std::vector<PathPoint>* path = nullptr;
  std::vector<CellMark>* cells = nullptr;
};

class Kernel {
 public:
  Kernel(const ModelConfig& model, FitnessPlan plan);

  // Evaluates every row of `positions`; setups[p] gives row p's start (default: world.start).
  // `record` (may be null) records the one row's every move.
  void run(std::span<const double> positions, std::span<EpisodeResult> results,
           const Recording* record, std::span<const EpisodeSetup> setups = {});

  const ModelConfig& config() const { return config_; }
  const NetworkShape& shape() const { return net_.shape; }
  int max_moves() const { return max_moves_; }
  // The state each row of the last run ended in: all inputs, heading, charger flag.
  const double* end_inputs(int row) const {
    return &end_inputs_[static_cast<std::size_t>(row) * net_.inputs];
  }
  double end_heading(int row) const { return end_heading_[row]; }
  double end_charged(int row) const { return end_charged_[row]; }

 private:
  template <bool kRecord>
  void run(std::span<const double> positions, std::span<EpisodeResult> results,
           const Recording* record, std::span<const EpisodeSetup> setups);
  template <bool kRecord, class Task>
  void run_task(Task& task, std::span<const double> positions, std::span<EpisodeResult> results,
                const Recording* record, std::span<const EpisodeSetup> setups);
  void reserve(int count);
  void load(int slot, int which, std::span<const double> weights, const EpisodeSetup& setup);
  void step_blocks(int active);
  template <class Task, class Cells>
  bool after_move(Task& task, int slot, Cells& cell_map);
  unsigned count_quiet(int b, int lanes);
  void move_slot(int from, int to);
  void capture_end(int slot);

  ModelConfig config_;
  NetworkLanes net_;
  Robot robot_;
  Repeats repeats_;
  CoverageMap cells_;
  EpisodeTask task_;  // the fitness function's bookkeeping
  int max_moves_ = 0;
  int blocks_ = 0;

  // Per-slot scalar state; slot s lives in block s / kLanes, lane s % kLanes.
  std::vector<int> particle_;             // which result this slot writes
  std::vector<const NoiseTable*> noise_;  // robust episodes only
  std::vector<int> tick_;                 // moves made in this evaluation
  // Quiet moves (see count_quiet): how many more the task allows, under which charger flag,
  // and how many were made since the task last saw a move (it counts them in one skip_moves
  // call).
  std::vector<int> quiet_left_, quiet_made_;
  std::vector<std::uint8_t> quiet_charged_;
  std::vector<std::uint8_t> quiet_marks_;  // [slot] the task's marks_cells after its last move
  std::vector<unsigned> busy_;  // [block] a bit per lane whose move the task sees this step
  // The state each row ended in (all inputs, heading, charger flag), for carried evaluations.
  std::vector<double> end_inputs_, end_heading_, end_charged_;
  bool noisy_ = false;  // some slot of this run has a noise table
  // Skip the exact repeats of a lane's last move (off while recording a path or with noise).
  bool skip_repeats_ = true;
  // Count quiet moves without the task (off while recording a path: each move's phase is asked).
  bool quiet_moves_ = true;
};

}  // namespace mightysim::detail
