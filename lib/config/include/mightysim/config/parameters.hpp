#pragma once
// The table of model parameters. One entry per key serves the INI files ([section] key), the
// command line (--section.key), condition overrides (section.key=value), the manifest's
// canonical form and `--help`, so the names cannot drift apart.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mightysim/config/model.hpp"
#include "mightysim/core/text.hpp"  // the value parsers the table uses

namespace mightysim {

struct Parameter {
  std::string key;    // "section.key"
  std::string unit;   // "world units", "radians", "" ...
  std::string range;  // human-readable valid range
  std::string help;   // meaning and source (paper text or listing)
  bool repeatable = false;
  // The value in canonical text (numbers as %.17g); repeatable values one per element.
  std::function<std::vector<std::string>(const ModelConfig&)> get;
  // Parses the value(s); throws InputError "key = value: reason" on malformed text.
  std::function<void(ModelConfig&, const std::vector<std::string>&)> set;
};

const std::vector<Parameter>& model_parameters();
const Parameter* find_parameter(const std::string& key);

// Canonical key -> value text for every parameter, sorted by key (repeatable ones joined by "; ").
std::map<std::string, std::string> canonical_values(const ModelConfig& config);

}  // namespace mightysim
