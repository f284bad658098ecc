#pragma once
// Scripted controllers for engine tests.
#include <vector>

#include "mightysim/config/model.hpp"
#include "mightysim/nn/network.hpp"
#include "mightysim/sim/evaluator.hpp"

namespace mightysim::testing {

// sigmoid(+-40) rounds to exactly 1 and 4e-18, so wheel = 2 out - 1 is exactly +-1; sigmoid(0)
// is exactly 0.5, so a zero weight gives wheel 0. A bias network with one hidden unit driven to
// 1 by the bias then gives constant wheel commands in {-1, 0, 1}.
inline NetworkConfig scripted_network() {
  return {1, 0, true};
}

inline Weights constant_wheels(int left, int right) {
  Weights w;
  w.shape = NetworkShape::from(scripted_network());
  w.values.assign(w.shape.weight_count(), 0.0);
  w.values[w.shape.inputs() - 1] = 40.0;  // bias row -> hidden unit 0
  const std::size_t hidden_out = static_cast<std::size_t>(w.shape.inputs()) * w.shape.hidden;
  w.values[hidden_out + 0] = 40.0 * left;
  w.values[hidden_out + 1] = 40.0 * right;
  return w;
}

inline ModelConfig scripted_config(double x, double y, double heading) {
  ModelConfig c;
  c.network = scripted_network();
  c.world.start = {x, y, heading};
  return c;
}

inline std::vector<PathPoint> run_path(const ModelConfig& config, const Weights& weights,
                                       EpisodeResult* result = nullptr) {
  Evaluator evaluator(config);
  std::vector<PathPoint> path;
  const EpisodeResult r = evaluator.evaluate_one(weights.values, &path);
  if (result) *result = r;
  return path;
}

}  // namespace mightysim::testing
