#pragma once
// Controller shape and the weights file. The forward pass itself lives in the lockstep kernel
// (lib/sim/src/network.hpp); `forward_reference` is a plain one-network version used by tests.
#include <filesystem>
#include <span>
#include <vector>

#include "mightysim/nn/config.hpp"

namespace mightysim {

struct NetworkShape {
  static constexpr int kSensors = 6;  // battery, dx, dy, left whisker, right whisker, IR
  static constexpr int kOutputs = 2;  // left wheel, right wheel
  int hidden = 14;
  int delay = 0;
  bool bias = false;

  static NetworkShape from(const NetworkConfig& config) {
    return {config.hidden, config.delay, config.bias};
  }
  // Network inputs: the sensors, then delay * outputs recurrent slots, then the bias input.
  int inputs() const { return kSensors + delay * kOutputs + (bias ? 1 : 0); }
  int weight_count() const { return inputs() * hidden + hidden * kOutputs; }
  friend bool operator==(const NetworkShape&, const NetworkShape&) = default;
};

// A network's weights, flattened in file order: input-to-hidden w[i][h] row by row (i major),
// then hidden-to-output w[h][o]. A PSO particle's position uses the same order.
struct Weights {
  NetworkShape shape;
  std::vector<double> values;
};

// Weights file: line 1 `inputs hidden outputs delay [1]` (inputs = 6 sensors; the fifth field 1
// marks a bias row), then one line per network input with `hidden` numbers, then `hidden`
// lines with `outputs` numbers; numbers written with %.17g so they round-trip exactly.
void write_weights(const std::filesystem::path& path, const Weights& weights);
// Throws InputError naming the file and line for anything malformed, NaN or infinite.
Weights read_weights(const std::filesystem::path& path);
Weights parse_weights(std::string_view text, const std::string& source_name);
std::string format_weights(const Weights& weights);

// One forward pass of one network, written plainly (libm exp, summation in index order): the
// reference the lockstep kernel is tested against. `inputs` has shape.inputs() values.
std::vector<double> forward_reference(const Weights& weights, std::span<const double> inputs);

}  // namespace mightysim
