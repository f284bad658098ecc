#include "mightysim/config/loader.hpp"

#include <fmt/core.h>

#include <fstream>
#include <sstream>
#include <string_view>

#include "mightysim/core/error.hpp"

namespace mightysim {

std::string OptionSources::where(const std::string& key) const {
  if (from_command_line.count(key) || config_path.empty()) return "command line";
  const int line = find_key_line(config_path, key);
  return line > 0 ? fmt::format("{}:{}", config_path, line) : config_path;
}

int find_key_line(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  const auto dot = key.find('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  std::string line, current;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '[') {
      const auto close = line.find(']', first);
      current = line.substr(first + 1,
                            close == std::string::npos ? std::string::npos : close - first - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string k = line.substr(first, eq - first);
    k.erase(k.find_last_not_of(" \t") + 1);
    if (current == section && k == name) return number;
  }
  return 0;
}

ModelConfig build_model_config(const OptionValues& given, const OptionSources& sources) {
  ModelConfig config;
  for (const auto& p : model_parameters()) {
    const auto found = given.find(p.key);
    if (found == given.end()) continue;
    const std::vector<std::string>& values = found->second;
    try {
      if (!p.repeatable && values.size() > 1)
        throw InputError(fmt::format("{}: given {} times (a duplicate key); give it once", p.key,
                                     values.size()));
      p.set(config, values);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", sources.where(p.key), e.what()));
    }
  }
  try {
    config.validate();
  } catch (const InputError& e) {
    // validate() messages start with the key; cite its source.
    const std::string message = e.what();
    const std::string key = message.substr(0, message.find_first_of(" :"));
    const std::string base_key = key.substr(0, key.find('#'));
    throw InputError(fmt::format("{}: {}",
                                 find_parameter(base_key)      ? sources.where(base_key)
                                 : sources.config_path.empty() ? "command line"
                                                               : sources.config_path,
                                 message));
  }
  return config;
}

namespace {

// Canonical values use %.17g (0.80000000000000004); help shows the shortest round-trip form.
std::string readable(const std::string& canonical) {
  std::istringstream in(canonical);
  std::string token, out;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    out += (out.empty() ? "" : " ") + (end && *end == '\0' ? fmt::format("{}", v) : token);
  }
  return out;
}

}  // namespace

std::string describe_parameters(const std::vector<Parameter>& table, const ModelConfig& defaults) {
  std::string out;
  for (const auto& p : table) {
    std::string value;
    for (const auto& v : p.get(defaults)) value += (value.empty() ? "" : "; ") + readable(v);
    out +=
        fmt::format("  --{:<24} default {}{}\n", p.key, value, p.repeatable ? " (repeatable)" : "");
    out += fmt::format("  {:<26} {}; range {}{}\n", "", p.help, p.range,
                       p.unit.empty() ? "" : "; unit: " + p.unit);
  }
  return out;
}

}  // namespace mightysim
