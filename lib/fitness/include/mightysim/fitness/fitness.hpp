#pragma once
// Fitness functions. Each one is a task type that the lockstep kernel consults after every move
// of every lane (scalar, once per lane-step), plus a registry entry with its parameters. The
// task types are concrete (no virtual calls): the registry hands the kernel an `EpisodeTask`
// variant, which the kernel visits once per batch, so the lane loop is compiled for each task.
// Adding a function means one new file in lib/fitness/src/, one line in registry.cpp and, for a
// new task type, one alternative of EpisodeTask.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mightysim/fitness/config.hpp"
#include "mightysim/world/episode.hpp"

namespace mightysim {

// What a task sees of one lane after a move.
struct MoveInfo {
  double x = 0, y = 0;            // position after the move
  double mark_x = 0, mark_y = 0;  // where the move marks cells (world.coverage_point)
  double dx = 0, dy = 0;          // the move actually made
  bool charged = false;           // the charger test (world.charger_test) holds
};

// A task's `Cells` is the kernel's per-lane coverage bitmap (or a test double) with
// `int mark(int slot, double x, double y)` (cells newly marked by this point, 0..4) and
// `void clear(int slot)` (every cell counts afresh).

// Per-slot state kept in a vector of State, moved with its lane: the usual task shape.
template <class State>
class TaskWithState {
 public:
  void resize(int slots) { state_.assign(slots, State{}); }
  void start(int slot) { state_[slot] = State{}; }
  void move_slot(int from, int to) { state_[to] = state_[from]; }

 protected:
  std::vector<State> state_;
};

// The two-phase evaluation of the paper's text (coverage, then the return to the charger) and
// its one-phase and weighted variants (lib/fitness/src/two_phase.cpp).
struct TwoPhaseOptions {
  bool coverage_phase = true;
  bool charge_phase = true;
  double alpha = 1;  // weight of the coverage component
  double beta = 1;   // weight of the charge component
};

struct TwoPhaseState {
  Phase phase = Phase::coverage;
  Phase last = Phase::coverage;
  int step = 0;  // moves made in the current phase
  EpisodeResult r;
};

class TwoPhaseTask final : public TaskWithState<TwoPhaseState> {
 public:
  TwoPhaseTask(const FitnessConfig& config, const FitnessContext& context, TwoPhaseOptions options);
  void start(int slot) {
    state_[slot] = TwoPhaseState{};
    if (!options_.coverage_phase) state_[slot].phase = state_[slot].last = Phase::charge;
  }
  // The network's battery input (input 0) for the lane's next step.
  double battery_input(int slot) const {
    return state_[slot].phase == Phase::coverage ? high_ : -high_;
  }
  // Bookkeeping after a move; returns true when the evaluation is over.
  template <class Cells>
  bool after_move(int slot, const MoveInfo& move, Cells& cells) {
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
  // Moves that can follow the last one without the task acting: moves that mark no new cell
  // and keep the charger flag leave this task's state unchanged but for the step count until
  // the phase's last move. The kernel skips that many exact repeats at once (skip_moves).
  int idle_moves(int slot, bool charged) const {
    const TwoPhaseState& s = state_[slot];
    if (s.phase == Phase::charge && charged) return 0;
    const int limit = s.phase == Phase::coverage ? coverage_steps_ : charge_steps_;
    return std::max(0, limit - s.step - 1);
  }
  void skip_moves(int slot, int moves) { state_[slot].step += moves; }
  // Whether the next moves' cells count: only the coverage phase marks cells, so in the charge
  // phase a move over an unmarked cell is idle too.
  bool marks_cells(int slot) const { return state_[slot].phase == Phase::coverage; }
  Phase phase(int slot) const { return state_[slot].last; }  // of the last move, for paths
  EpisodeResult result(int slot) const;
  int max_moves() const { return coverage_steps_ + charge_steps_; }
  // The highest fitness this task can give under `config`: each component at its most
  // (lib/fitness/src/two_phase.cpp says how); 10400 for the paper's text.
  static double fitness_max(const FitnessConfig& config, const FitnessContext& context,
                            TwoPhaseOptions options);

 private:
  TwoPhaseOptions options_;
  int coverage_steps_, charge_steps_, target_;
  bool exactly_;
  double high_;  // the battery input in the coverage phase
};

// battery: one continuous episode with a battery level (lib/fitness/src/battery.cpp).
struct BatteryState {
  double level = 1;
  int steps = 0;
  int counted = 0;       // cells counted, including recounts after recoveries
  bool dropped = false;  // fell below 0.5 since the last recovery
  Phase last = Phase::coverage;
};

class BatteryTask final : public TaskWithState<BatteryState> {
 public:
  explicit BatteryTask(const FitnessConfig& config);
  double battery_input(int slot) const { return 2 * state_[slot].level - 1; }
  template <class Cells>
  bool after_move(int slot, const MoveInfo& move, Cells& cells) {
    BatteryState& s = state_[slot];
    ++s.steps;
    s.level -= drain_step_ + drain_unit_ * std::sqrt(move.dx * move.dx + move.dy * move.dy);
    if (move.charged) s.level = std::min(1.0, s.level + recharge_);
    if (s.level < 0.5) s.dropped = true;
    // The room gets dirty again: a recharge to full after a drop below 0.5 resets every cell.
    if (recover_ && s.dropped && s.level >= 1.0) {
      cells.clear(slot);
      s.dropped = false;
    }
    s.counted += cells.mark(slot, move.mark_x, move.mark_y);
    s.last = s.level < 0.5 ? Phase::charge : Phase::coverage;
    return s.level <= 0 || s.steps >= horizon_;
  }
  // The level changes every move, and with it the network's input: no move is idle.
  int idle_moves(int, bool) const { return 0; }
  void skip_moves(int, int) {}
  bool marks_cells(int) const { return true; }
  Phase phase(int slot) const { return state_[slot].last; }
  EpisodeResult result(int slot) const;
  int max_moves() const { return horizon_; }
  // The highest fitness under `config` (lib/fitness/src/battery.cpp says how).
  static double fitness_max(const FitnessConfig& config, const FitnessContext& context);

 private:
  double drain_step_, drain_unit_, recharge_;
  int horizon_;
  double survival_weight_;
  bool recover_;
};

// The per-lane bookkeeping of a fitness function.
using EpisodeTask = std::variant<TwoPhaseTask, BatteryTask>;

// The robust wrapper's protocol (fitness.function = robust): K noisy episodes per evaluation.
struct RobustProtocol {
  int episodes = 1;
  bool random_start = true;
  double start_low = 0, start_high = 0;
  double sensor_sd = 0, flip_p = 0, motor_sd = 0;
};

// What the kernel runs for a config: the task of every lane and, for a wrapper, its protocol.
struct FitnessPlan {
  EpisodeTask task;
  std::optional<RobustProtocol> robust;
};

enum class FitnessParameterKind { real, count, boolean, name };

struct FitnessParameter {
  std::string name;          // the key under [fitness]
  std::string default_text;  // canonical default
  FitnessParameterKind kind = FitnessParameterKind::real;
  std::string range;  // human-readable valid range
  std::string help;
};

struct FitnessFunction {
  std::string name;
  std::string summary;
  // Its own keys under [fitness] (the shared coverage_steps, charge_steps, coverage_target and
  // coverage_test are documented once, with two_phase).
  std::vector<FitnessParameter> parameters;
  // Checks the function's parameters; throws InputError naming the key.
  std::function<void(const FitnessConfig&, const FitnessContext&)> validate;
  // What the kernel runs (the config has been validated).
  std::function<FitnessPlan(const FitnessConfig&, const FitnessContext&)> make_plan;
  // The highest fitness the function can give under the (validated) config, derived from its
  // parameters; nullopt when it has no finite bound. summary.json's `fitness_max`.
  std::function<std::optional<double>(const FitnessConfig&, const FitnessContext&)> fitness_max;
  // A wrapper (robust) runs another function, fitness.base, under its own protocol; no
  // wrapper can be a base. The registry says so, so that no code compares function names.
  bool wraps_a_base = false;
};

const std::vector<FitnessFunction>& fitness_functions();
const FitnessFunction* find_fitness_function(const std::string& name);
// The plan of config.function; throws std::invalid_argument for an unknown name.
FitnessPlan fitness_plan(const FitnessConfig& config, const FitnessContext& context);
// config.function's fitness_max; throws std::invalid_argument for an unknown name.
std::optional<double> fitness_max(const FitnessConfig& config, const FitnessContext& context);

// A [fitness] parameter's value as text: the configured one or its registered default.
std::string fitness_text(const FitnessConfig& config, const std::string& name);
double fitness_real(const FitnessConfig& config, const std::string& name);
bool fitness_bool(const FitnessConfig& config, const std::string& name);

// `mightysim fitness --list`: every function with its parameters and defaults.
std::string describe_fitness_functions();

// The registry's entries, one function per file in lib/fitness/src/.
FitnessFunction two_phase_function();
FitnessFunction coverage_only_function();
FitnessFunction charge_only_function();
FitnessFunction weighted_function();
FitnessFunction battery_function();
FitnessFunction robust_function();

// robust with random_start: the share of its start box [start_low, start_high]^2 that no
// obstacle covers (1 for an uncovered point box, 0 for a covered one). validate() refuses a box
// with less than kRobustMinFreeStartShare free.
double robust_start_box_free_share(const FitnessConfig& config, const FitnessContext& context);
inline constexpr double kRobustMinFreeStartShare = 0.01;

}  // namespace mightysim
