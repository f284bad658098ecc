#pragma once
// Fitness functions. Each one is an EpisodeTask that the lockstep kernel consults after every
// move of every lane (scalar, once per lane-step), plus a registry entry with its parameters.
// Adding a function means one new file in lib/src/fitness/ and one line in registry.cpp.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mightysim/evaluator.hpp"
#include "mightysim/model.hpp"

namespace mightysim {

// What a task sees of one lane after a move.
struct MoveInfo {
  double x = 0, y = 0;            // position after the move
  double mark_x = 0, mark_y = 0;  // where the move marks cells (world.coverage_point)
  double dx = 0, dy = 0;          // the move actually made
  bool charged = false;           // the charger test (world.charger_test) holds
};

// The kernel's per-lane coverage bitmap, which tasks mark and clear.
class CoverageCells {
 public:
  virtual ~CoverageCells() = default;
  virtual int mark(int slot, double x, double y) = 0;  // cells newly marked by this point (0..4)
  virtual void clear(int slot) = 0;                    // every cell counts afresh
};

class EpisodeTask {
 public:
  virtual ~EpisodeTask() = default;
  virtual void resize(int slots) = 0;
  virtual void start(int slot) = 0;  // a new evaluation begins in this slot
  virtual void move_slot(int from, int to) = 0;
  // The network's battery input (input 0) for the lane's next step.
  virtual double battery_input(int slot) const = 0;
  // Bookkeeping after a move; returns true when the evaluation is over.
  virtual bool after_move(int slot, const MoveInfo& move, CoverageCells& cells) = 0;
  virtual Phase phase(int slot) const = 0;  // the phase of the lane's last move, for paths
  virtual EpisodeResult result(int slot) const = 0;
};

// Per-slot state kept in a vector of State, moved with its lane: the usual task shape.
template <class State>
class TaskWithState : public EpisodeTask {
 public:
  void resize(int slots) override { state_.assign(slots, State{}); }
  void start(int slot) override { state_[slot] = State{}; }
  void move_slot(int from, int to) override { state_[to] = state_[from]; }

 protected:
  std::vector<State> state_;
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
  std::function<void(const ModelConfig&)> validate;
  // The per-lane task; null for a wrapper evaluated by the Evaluator itself (robust).
  std::function<std::unique_ptr<EpisodeTask>(const ModelConfig&)> make_task;
};

const std::vector<FitnessFunction>& fitness_functions();
const FitnessFunction* find_fitness_function(const std::string& name);

// A [fitness] parameter's value as text: the configured one or its registered default.
std::string fitness_text(const ModelConfig& config, const std::string& name);
double fitness_real(const ModelConfig& config, const std::string& name);
bool fitness_bool(const ModelConfig& config, const std::string& name);

// `mightysim fitness --list`: every function with its parameters and defaults.
std::string describe_fitness_functions();

// The registry's entries, one function per file in lib/src/fitness/.
FitnessFunction two_phase_function();
FitnessFunction coverage_only_function();
FitnessFunction charge_only_function();
FitnessFunction weighted_function();
FitnessFunction battery_function();
FitnessFunction robust_function();

// robust with random_start: the share of its start box [start_low, start_high]^2 that no
// obstacle covers (1 for an uncovered point box, 0 for a covered one). validate() refuses a box
// with less than kRobustMinFreeStartShare free.
double robust_start_box_free_share(const ModelConfig& config);
inline constexpr double kRobustMinFreeStartShare = 0.01;

}  // namespace mightysim
