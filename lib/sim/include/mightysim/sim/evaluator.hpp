#pragma once
// The simulation kernel: evaluates many controllers at once, in lockstep, on one world.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mightysim/config/model.hpp"
#include "mightysim/nn/network.hpp"
#include "mightysim/world/episode.hpp"

namespace mightysim {

// The sensor values the network sees at a pose (+1 touching / inside, -1 otherwise), computed
// by the kernel's own code; for tests and for explaining behaviour.
struct SensorReading {
  double left_whisker = -1, right_whisker = -1, ir = -1;
};
SensorReading sense_at(const ModelConfig& config, const Pose& pose);

namespace detail {
struct EvaluatorState;
}

class Evaluator {
 public:
  explicit Evaluator(const ModelConfig& config);
  ~Evaluator();
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;

  const NetworkShape& shape() const { return shape_; }

  // Evaluates `count = results.size()` networks whose weights are the rows of `positions`
  // (count x shape().weight_count(), row-major). Each evaluation starts from a clean state, so
  // a network's result does not depend on the others in the batch or on earlier calls.
  // `episode_keys` (one per row, or empty for all 0) choose the episodes of the `robust`
  // function: rows with the same key see the same episodes; other functions ignore them.
  void evaluate(std::span<const double> positions, std::span<EpisodeResult> results,
                std::span<const std::uint64_t> episode_keys = {});

  // With fitness.state = carried or network.buffer = persistent (the listing's behaviour),
  // evaluations depend on earlier ones: rows form `chains` swarms of equal size, each carrying
  // its robot state from particle to particle and call to call. Default 1.
  void set_chains(int chains);

  // Evaluates one network through the same kernel, from a clean state; appends each move to
  // `path` and each cell the simulator's coverage bitmap newly marks to `cells` (in the order
  // marked, with the index of the move that marked it: the point path[step]) when given (for
  // `robust`, its first episode's).
  EpisodeResult evaluate_one(std::span<const double> weights,
                             std::vector<PathPoint>* path = nullptr, std::uint64_t episode_key = 0,
                             std::vector<CellMark>* cells = nullptr);

 private:
  NetworkShape shape_;
  std::unique_ptr<detail::EvaluatorState> state_;
};

}  // namespace mightysim
