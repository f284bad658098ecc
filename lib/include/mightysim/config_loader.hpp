#pragma once
// Boost.Program_options at the edge: model options from an INI file and the command line into a
// validated ModelConfig. `[pso] w = 0.7` in a file and `--pso.w 0.7` on the command line are the
// same option; the command line wins.
#include <boost/program_options.hpp>
#include <set>
#include <string>

#include "mightysim/config/model.hpp"
#include "mightysim/config/parameters.hpp"

namespace mightysim {

namespace po = boost::program_options;

// Adds every entry of `table` as `--section.key` (values kept as text, parsed by the table).
void add_parameter_options(po::options_description& description,
                           const std::vector<Parameter>& table);

// Where options came from, so messages can name the file and line of a bad value.
struct OptionSources {
  std::string config_path;                  // empty when no file was given
  std::set<std::string> from_command_line;  // keys given as --section.key
  // "FILE:LINE" (or "FILE") for a key read from the file, "command line" otherwise.
  std::string where(const std::string& key) const;
};

// Parses a command's arguments strictly: options must be given in full (Boost's default would
// take --gen for --generations), an option unknown to this command is refused by Boost (its
// message names it), and arguments that are not options fill the names of `positional` in
// order; one more (any, without `positional`) is InputError "unexpected argument 'ARG'".
po::parsed_options parse_arguments(const std::vector<std::string>& args,
                                   const po::options_description& description,
                                   const po::positional_options_description* positional = nullptr);

// Parses the command line (parse_arguments, no positional arguments) into `vm` (not notified)
// and records the keys it gave.
void parse_command_line(const std::vector<std::string>& args,
                        const po::options_description& description, po::variables_map& vm,
                        OptionSources& sources);

// Parses the INI file with parse_config_file into `vm` (keys already given on the command line
// keep their values). Unknown keys, syntax errors, an empty or missing file: InputError naming
// the file (and the line where it can be found).
void parse_config_file(const std::string& path, const po::options_description& file_options,
                       po::variables_map& vm, OptionSources& sources);

// Applies the model parameters present in `vm` to the defaults and validates the result.
ModelConfig build_model_config(const po::variables_map& vm, const OptionSources& sources);

// The 1-based line of `section.key` in an INI file, or 0 when not found.
int find_key_line(const std::string& path, const std::string& key);

// Help text for a table: key, default, unit, range and meaning, one option per line.
std::string describe_parameters(const std::vector<Parameter>& table, const ModelConfig& defaults);

}  // namespace mightysim
