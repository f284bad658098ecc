#pragma once
#include <boost/program_options.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "mightysim/reports/report.hpp"
#include "options.hpp"

namespace mightysim::cli {

namespace po = boost::program_options;

// A short alias such as --delay for network.delay.
struct Alias {
  const char* name;
  const char* key;
  const char* help;
};

// Parses `args` against the command's own options plus every model option and the aliases,
// reads --config FILE when given, and returns the validated model. `vm` keeps the rest.
ModelConfig parse_model_command(const Args& args, po::options_description& own,
                                const std::vector<Alias>& aliases, po::variables_map& vm,
                                OptionSources& sources);

// Help text: the command's own options, then every model option with default, range and unit.
std::string model_command_help(const std::string& usage, const po::options_description& own,
                               const std::vector<Alias>& aliases);

// Creates DIR (and parents); InputError when it exists as something other than a directory or
// cannot be created, before any work starts.
void prepare_output_directory(const std::filesystem::path& dir);

// Writes the report of the results folder DIR into DIR/report, under DIR's folder lock (a
// study finishing in another process writes the same report), after removing the temporary
// files of a report killed partway.
reports::ReportOutcome write_folder_report(const std::filesystem::path& dir,
                                           const reports::ReportOptions& options);

}  // namespace mightysim::cli
