#include "mightysim/core/text.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "mightysim/core/error.hpp"

namespace mightysim {

namespace {

constexpr std::string_view kBlanks = " \t\r\n";

enum class RealText { number, malformed, not_finite };

// to_real's grammar, telling a malformed text from one out of range (for parse_real's message).
RealText scan_real(std::string_view text, double& value) {
  text = trim(text);
  // from_chars takes no leading '+'; accept one (but not "+-1").
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '-' || text.front() == '+')) return RealText::malformed;
  }
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != text.data() + text.size())
    return RealText::malformed;
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) return RealText::not_finite;
  return RealText::number;
}

[[noreturn]] void bad_value(const std::string& key, const std::string& text,
                            const std::string& reason) {
  throw InputError(fmt::format("{} = '{}': {}", key, text, reason));
}

}  // namespace

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(kBlanks);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(kBlanks);
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto at = text.find(separator, start);
    out.push_back(
        text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return out;
}

void require(bool ok, std::string_view key, double value, std::string_view rule) {
  if (!ok) throw InputError(fmt::format("{} = {}: {}", key, value, rule));
}

std::string format_real(double value) {
  return fmt::format("{:.17g}", value);
}

std::optional<double> to_real(std::string_view text) {
  double value = 0;
  if (scan_real(text, value) != RealText::number) return std::nullopt;
  return value;
}

double parse_real(const std::string& key, const std::string& raw) {
  double value = 0;
  switch (scan_real(raw, value)) {
    case RealText::number:
      return value;
    case RealText::malformed:
      bad_value(key, raw, "not a number");
    case RealText::not_finite:
      bad_value(key, raw, "not a finite number");
  }
  bad_value(key, raw, "not a number");
}

int parse_count(const std::string& key, const std::string& raw) {
  const std::string_view text = trim(raw);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != text.data() + text.size())
    bad_value(key, raw, "not an integer");
  if (ec == std::errc::result_out_of_range || value < -2147483647LL || value > 2147483647LL)
    bad_value(key, raw, "integer out of range");
  return static_cast<int>(value);
}

std::uint64_t parse_u64(const std::string& key, const std::string& raw) {
  const std::string_view text = trim(raw);
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != text.data() + text.size())
    bad_value(key, raw, "not a non-negative integer");
  if (ec == std::errc::result_out_of_range) bad_value(key, raw, "does not fit in 64 bits");
  return value;
}

bool parse_bool(const std::string& key, const std::string& raw) {
  std::string text(trim(raw));
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  bad_value(key, raw, "not a boolean (true/false)");
}

std::vector<double> parse_reals(const std::string& key, const std::string& raw, std::size_t count) {
  std::istringstream in(raw);
  std::vector<double> values;
  std::string token;
  while (in >> token) values.push_back(parse_real(key, token));
  if (values.size() != count)
    bad_value(key, raw, fmt::format("expected {} numbers, found {}", count, values.size()));
  return values;
}

}  // namespace mightysim
