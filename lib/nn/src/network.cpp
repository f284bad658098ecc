#include "mightysim/nn/network.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mightysim/core/error.hpp"
#include "mightysim/core/io.hpp"
#include "mightysim/core/text.hpp"

namespace mightysim {

std::string format_weights(const Weights& weights) {
  const NetworkShape& s = weights.shape;
  if (static_cast<int>(weights.values.size()) != s.weight_count())
    throw std::logic_error("format_weights: value count does not match the shape");
  std::string out = fmt::format("{} {} {} {}{}\n", NetworkShape::kSensors, s.hidden,
                                NetworkShape::kOutputs, s.delay, s.bias ? " 1" : "");
  auto row = [&](std::size_t first, int count) {
    for (int k = 0; k < count; ++k) {
      if (k > 0) out += ' ';
      out += fmt::format("{:.17g}", weights.values[first + k]);
    }
    out += '\n';
  };
  for (int i = 0; i < s.inputs(); ++i) row(static_cast<std::size_t>(i) * s.hidden, s.hidden);
  const std::size_t hidden_start = static_cast<std::size_t>(s.inputs()) * s.hidden;
  for (int h = 0; h < s.hidden; ++h)
    row(hidden_start + static_cast<std::size_t>(h) * NetworkShape::kOutputs,
        NetworkShape::kOutputs);
  return out;
}

void write_weights(const std::filesystem::path& path, const Weights& weights) {
  write_file_atomically(path, format_weights(weights));
}

namespace {

// Splits a line into whitespace-separated numbers; each must parse completely and be finite.
std::vector<double> parse_numbers(std::string_view line, const std::string& where) {
  std::vector<double> numbers;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    if (pos >= line.size()) break;
    std::size_t end = pos;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
    const std::string_view token = line.substr(pos, end - pos);
    double value = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size())
      throw InputError(fmt::format("{}: '{}' is not a number", where, token));
    if (!std::isfinite(value))
      throw InputError(fmt::format("{}: '{}' is not a finite number", where, token));
    numbers.push_back(value);
    pos = end;
  }
  return numbers;
}

}  // namespace

Weights parse_weights(std::string_view text, const std::string& source_name) {
  std::vector<std::pair<int, std::string_view>> lines;  // (line number, content), blanks skipped
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") != std::string_view::npos) lines.emplace_back(number, line);
    if (end == text.size()) break;
    pos = end + 1;
  }
  if (lines.empty()) throw InputError(fmt::format("{}: empty weights file", source_name));

  const auto where = [&](int line) { return fmt::format("{}:{}", source_name, line); };
  const std::vector<double> header = parse_numbers(lines[0].second, where(lines[0].first));
  if (header.size() != 4 && header.size() != 5)
    throw InputError(fmt::format("{}: header must be 'inputs hidden outputs delay [bias]'",
                                 where(lines[0].first)));
  for (double v : header)
    if (v != std::floor(v) || v < 0 || v > 1e6)
      throw InputError(
          fmt::format("{}: header value {} is not a valid count", where(lines[0].first), v));
  if (header[0] != NetworkShape::kSensors || header[2] != NetworkShape::kOutputs)
    throw InputError(
        fmt::format("{}: header gives {} inputs and {} outputs; mightysim networks have {} and {}",
                    where(lines[0].first), header[0], header[2], NetworkShape::kSensors,
                    NetworkShape::kOutputs));
  if (header[1] < 1)
    throw InputError(fmt::format("{}: hidden must be at least 1", where(lines[0].first)));
  // The model's own limits (network.hidden, network.delay); larger shapes would overflow the
  // int weight count before the rows are even counted.
  if (header[1] > 4096 || header[3] > 64)
    throw InputError(
        fmt::format("{}: hidden {} or delay {} beyond the limits (hidden <= 4096, "
                    "delay <= 64)",
                    where(lines[0].first), header[1], header[3]));
  if (header.size() == 5 && header[4] != 0 && header[4] != 1)
    throw InputError(fmt::format("{}: the bias field must be 0 or 1", where(lines[0].first)));
  Weights weights;
  weights.shape = {static_cast<int>(header[1]), static_cast<int>(header[3]),
                   header.size() == 5 && header[4] == 1};
  const NetworkShape& s = weights.shape;
  const std::size_t expected_rows = static_cast<std::size_t>(s.inputs()) + s.hidden;
  if (lines.size() - 1 != expected_rows)
    throw InputError(fmt::format(
        "{}: expected {} weight rows after the header ({} inputs + {} hidden), found {}",
        source_name, expected_rows, s.inputs(), s.hidden, lines.size() - 1));
  weights.values.reserve(s.weight_count());
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<double> row = parse_numbers(lines[r].second, where(lines[r].first));
    const std::size_t width =
        r <= static_cast<std::size_t>(s.inputs()) ? s.hidden : NetworkShape::kOutputs;
    if (row.size() != width)
      throw InputError(fmt::format("{}: expected {} numbers, found {}", where(lines[r].first),
                                   width, row.size()));
    weights.values.insert(weights.values.end(), row.begin(), row.end());
  }
  return weights;
}

Weights read_weights(const std::filesystem::path& path) {
  return parse_weights(read_file(path), path.string());
}

std::vector<double> forward_reference(const Weights& weights, std::span<const double> inputs) {
  const NetworkShape& s = weights.shape;
  if (static_cast<int>(inputs.size()) != s.inputs())
    throw std::logic_error("forward_reference: wrong input count");
  const auto sigmoid = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  std::vector<double> hidden(s.hidden);
  for (int h = 0; h < s.hidden; ++h) {
    double sum = 0;
    for (int i = 0; i < s.inputs(); ++i) sum += weights.values[i * s.hidden + h] * inputs[i];
    hidden[h] = sigmoid(sum);
  }
  const std::size_t base = static_cast<std::size_t>(s.inputs()) * s.hidden;
  std::vector<double> out(NetworkShape::kOutputs);
  for (int o = 0; o < NetworkShape::kOutputs; ++o) {
    double sum = 0;
    for (int h = 0; h < s.hidden; ++h)
      sum += weights.values[base + h * NetworkShape::kOutputs + o] * hidden[h];
    out[o] = sigmoid(sum);
  }
  return out;
}

}  // namespace mightysim

namespace mightysim {

void NetworkConfig::validate() const {
  require(hidden >= 1 && hidden <= 4096, "network.hidden", hidden, "must be in [1, 4096]");
  require(delay >= 0 && delay <= 64, "network.delay", delay, "must be in [0, 64]");
}

}  // namespace mightysim
