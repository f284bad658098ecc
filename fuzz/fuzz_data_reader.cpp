// libFuzzer target: the data-file reader of `mightysim stats` (mightysim::stats::parse_values).
// The first byte picks the options (plain or CSV with --column, the minimum count); the rest is
// the file. Expected answer to bad input: mightysim::stats::InputError whose message starts with
// "SOURCE:LINE: ". Accepted values must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mightysim/stats/data_reader.hpp"
#include "mightysim/stats/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mightysim::stats;
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  ReadOptions options;
  if (mode & 1) options.column = (mode & 2) ? "best" : "x";
  options.min_values = (mode >> 2) & 3;
  try {
    const auto values = parse_values(text, "fuzz.dat", options);
    if (values.size() < options.min_values || values.empty()) __builtin_trap();
    for (double v : values)
      if (!std::isfinite(v)) __builtin_trap();
  } catch (const InputError& e) {
    if (std::string_view(e.what()).rfind("fuzz.dat:", 0) != 0) __builtin_trap();
  }
  return 0;
}
