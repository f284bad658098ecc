#pragma once
// Robust episodes (fitness.function = robust, private to lib/sim): the noise tables, the start
// boxes and the episodes' draws, the noise as the lane loop applies it (inline, for the hot
// loop) and the K episodes of an evaluation with their means (robust.cpp).
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "inputs.hpp"
#include "lanes.hpp"
#include "mightysim/fitness/fitness.hpp"
#include "mightysim/world/episode.hpp"
#include "mightysim/world/world.hpp"

namespace mightysim::detail {

class Kernel;
struct EpisodeSetup;
struct Recording;

// The noise of one robust episode as a function of the step: every lane that runs the episode
// reads the same numbers at the same step, which makes them common random numbers.
struct NoiseTable {
  std::vector<double> dx, dy, motor_left, motor_right;
  std::vector<std::uint8_t> flip_left, flip_right;
  int length() const { return static_cast<int>(dx.size()); }
};

// The noise of a lane's move number `tick`, or null (no table, or a finished lane's stale
// copy); t is the table's row.
inline const NoiseTable* noise_at(const NoiseTable* table, int tick, int& t) {
  if (!table || table->length() == 0) return nullptr;
  t = std::min(tick, table->length() - 1);
  return table;
}

// The motor noise on a block's wheel commands; noise and tick are its kLanes slots'.
inline void apply_motor_noise(const NoiseTable* const* noise, const int* tick, Vec& left,
                              Vec& right) {
  for (int k = 0; k < kLanes; ++k) {
    int t = 0;
    const NoiseTable* table = noise_at(noise[k], tick[k], t);
    if (!table) continue;
    left[k] = std::clamp(left[k] + table->motor_left[t], -1.0, 1.0);
    right[k] = std::clamp(right[k] + table->motor_right[t], -1.0, 1.0);
  }
}

// dx, dy noise and whisker flips act on what the network sees, not on the robot.
inline void apply_sensor_noise(const NoiseTable* const* noise, const int* tick, Lane* lane_in) {
  for (int k = 0; k < kLanes; ++k) {
    int t = 0;
    const NoiseTable* table = noise_at(noise[k], tick[k], t);
    if (!table) continue;
    lane_in[kDx][k] += table->dx[t];
    lane_in[kDy][k] += table->dy[t];
    if (table->flip_left[t]) lane_in[kLeftWhisker][k] = -lane_in[kLeftWhisker][k];
    if (table->flip_right[t]) lane_in[kRightWhisker][k] = -lane_in[kRightWhisker][k];
  }
}

// The true move of a lane whose dx, dy inputs carry the noise of its move `tick`: the task
// sees the move made, not the noisy input.
inline void remove_displacement_noise(const NoiseTable* noise, int tick, double& dx, double& dy) {
  int t = 0;
  if (const NoiseTable* table = noise_at(noise, tick, t)) {
    dx -= table->dx[t];
    dy -= table->dy[t];
  }
}

// K episodes per row; rows sharing a key share episodes (common random numbers). Fitness and
// components are means over the episodes; cells, bonuses and steps are totals.
class RobustEpisodes {
 public:
  RobustEpisodes(const RobustProtocol& protocol, const WorldConfig& world, int max_moves)
      : protocol_(protocol), world_(world), max_moves_(max_moves) {}

  // Evaluates the rows of `positions` through `kernel`; `record` (may be null) records the
  // first episode of the one row.
  void run(Kernel& kernel, std::span<const double> positions, std::span<EpisodeResult> results,
           const Recording* record, std::span<const std::uint64_t> keys) const;

  // Episode k of the episodes keyed `key`: its start pose and the noise of every step.
  void draw_episode(std::uint64_t key, int k, EpisodeSetup& setup, NoiseTable& table) const;

 private:
  RobustProtocol protocol_;
  WorldConfig world_;
  int max_moves_ = 0;
};

}  // namespace mightysim::detail
