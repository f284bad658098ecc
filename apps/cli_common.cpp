#include "cli_common.hpp"

#include <fmt/core.h>

#include "mightysim/core/error.hpp"
#include "mightysim/experiment/study.hpp"

namespace mightysim::cli {

ModelConfig parse_model_command(const Args& args, po::options_description& own,
                                const std::vector<Alias>& aliases, po::variables_map& vm,
                                OptionSources& sources) {
  po::options_description model("model options");
  add_parameter_options(model, model_parameters());
  po::options_description all;
  all.add(own).add(model);
  po::options_description alias_options;
  for (const auto& a : aliases)
    alias_options.add_options()(a.name, po::value<std::string>(), a.help);
  all.add(alias_options);
  parse_command_line(args, all, vm, sources);
  for (const auto& a : aliases) {
    if (!vm.count(a.name)) continue;
    if (vm.count(a.key))
      throw InputError(fmt::format("--{} and --{} both given; give one", a.name, a.key));
    vm.insert(
        {a.key, po::variable_value(std::vector<std::string>{vm[a.name].as<std::string>()}, false)});
    sources.from_command_line.insert(a.key);
  }
  if (vm.count("config")) {
    // A study file serves single runs too: its [study] section is read and ignored here.
    po::options_description file_options;
    file_options.add(model);
    po::options_description study("study options (ignored by this command)");
    add_study_options(study);
    file_options.add(study);
    parse_config_file(vm["config"].as<std::string>(), file_options, vm, sources);
  }
  return build_model_config(option_values(vm), sources);
}

std::string model_command_help(const std::string& usage, const po::options_description& own,
                               const std::vector<Alias>& aliases) {
  std::ostringstream out;
  out << usage << "\n\n" << own << "\n";
  if (!aliases.empty()) {
    out << "short aliases:\n";
    for (const auto& a : aliases) out << fmt::format("  --{:<24} = --{}\n", a.name, a.key);
    out << "\n";
  }
  out << "model options (also [section] key = value in a --config INI file; the command line "
         "wins):\n"
      << describe_parameters(model_parameters(), ModelConfig{});
  return out.str();
}

void prepare_output_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(fmt::format("{}: exists and is not a directory", dir.string()));
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
}

reports::ReportOutcome write_folder_report(const std::filesystem::path& dir,
                                           const reports::ReportOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir / "locks", ec))  // not made by `study` (or not one)
    return reports::write_report(dir, dir / "report", options);
  reports::ReportOutcome outcome;
  under_folder_lock(dir, [&] {
    remove_stale_temporaries(dir / "report");
    outcome = reports::write_report(dir, dir / "report", options);
  });
  return outcome;
}

}  // namespace mightysim::cli
