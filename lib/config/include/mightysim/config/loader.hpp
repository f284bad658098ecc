#pragma once
// Model options as plain text into a validated ModelConfig. The command line and the INI file
// are parsed in apps/ (Boost.Program_options stays there); what reaches the library is each
// key's values as text and where they came from. `[pso] w = 0.7` in a file and `--pso.w 0.7` on
// the command line are the same key; the command line wins.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mightysim/config/model.hpp"
#include "mightysim/config/parameters.hpp"

namespace mightysim {

// Key ("pso.w") -> the values given for it, in the order given (a repeatable key may have
// several).
using OptionValues = std::map<std::string, std::vector<std::string>>;

// Where options came from, so messages can name the file and line of a bad value.
struct OptionSources {
  std::string config_path;                  // empty when no file was given
  std::set<std::string> from_command_line;  // keys given as --section.key
  // "FILE:LINE" (or "FILE") for a key read from the file, "command line" otherwise.
  std::string where(const std::string& key) const;
};

// Applies the model parameters present in `values` to the defaults and validates the result;
// other keys are ignored. InputError citing the key's source.
ModelConfig build_model_config(const OptionValues& values, const OptionSources& sources);

// The 1-based line of `section.key` in an INI file, or 0 when not found.
int find_key_line(const std::string& path, const std::string& key);

// Help text for a table: key, default, unit, range and meaning, one option per line.
std::string describe_parameters(const std::vector<Parameter>& table, const ModelConfig& defaults);

}  // namespace mightysim
