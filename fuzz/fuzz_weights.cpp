// libFuzzer target: the weights-file reader (mightysim::parse_weights, used by `evaluate` and
// by the study's best.weights). An accepted file must round-trip exactly through
// format_weights. Expected answer to bad input: mightysim::InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mightysim/core/error.hpp"
#include "mightysim/nn/network.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mightysim;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Weights w = parse_weights(text, "fuzz.weights");
    if (static_cast<long long>(w.values.size()) != w.shape.weight_count()) __builtin_trap();
    const Weights back = parse_weights(format_weights(w), "round trip");
    if (!(back.shape == w.shape) || back.values != w.values) __builtin_trap();
  } catch (const InputError&) {
  }
  return 0;
}
