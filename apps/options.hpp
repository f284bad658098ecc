#pragma once
// Boost.Program_options at the edge, and only here: the command line and the INI file of every
// command. What the library gets is plain text per key (OptionValues, mightysim/config/
// loader.hpp).
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "mightysim/config/loader.hpp"
#include "mightysim/config/parameters.hpp"

namespace mightysim {

namespace po = boost::program_options;

// Adds every entry of `table` as `--section.key` (values kept as text, parsed by the table).
void add_parameter_options(po::options_description& description,
                           const std::vector<Parameter>& table);
// Adds every [study] key (study_parameters()) as `--study.key` (values kept as text).
void add_study_options(po::options_description& description);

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

// The text-valued options of `vm` (every --section.key), as the library takes them.
OptionValues option_values(const po::variables_map& vm);

}  // namespace mightysim
