#include <fmt/core.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/core/io.hpp"
#include "mightysim/fitness/fitness.hpp"
#include "mightysim/reports/iohprofiler.hpp"

namespace mightysim::cli {

namespace fs = std::filesystem;

int run_export(const Args& args) {
  po::options_description own("export options");
  own.add_options()("help,h", "show this help")("format", po::value<std::string>(),
                                                "export format: iohprofiler")(
      "dir", po::value<std::string>(), "results folder (as the first argument)")(
      "out", po::value<std::string>(), "export folder (new, or empty)");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  po::store(parse_arguments(args, own, &positional), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << "usage: mightysim export --format iohprofiler DIR --out X\n"
                 "Writes the gbest curves of a results folder in IOHexperimenter's analyzer "
                 "format (one folder per condition), for IOHanalyzer; docs/formats.md has the "
                 "mapping.\n\n"
              << own;
    return 0;
  }
  if (!vm.count("format"))
    throw InputError("--format is required: mightysim export --format iohprofiler DIR --out X");
  if (const auto format = vm["format"].as<std::string>(); format != "iohprofiler")
    throw InputError(fmt::format("--format '{}': the only export format is 'iohprofiler'", format));
  if (!vm.count("dir"))
    throw InputError(
        "a results folder DIR is required: mightysim export --format iohprofiler "
        "DIR --out X");
  if (!vm.count("out")) throw InputError("--out X is required (a new or empty folder)");
  const fs::path dir = vm["dir"].as<std::string>();
  const fs::path out = vm["out"].as<std::string>();
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw InputError(
        fmt::format("--out {}: exists and is not an empty folder; the export "
                    "writes only into a new or empty one",
                    out.string()));

  reports::IohExportOptions options;
  const auto& registry = fitness_functions();
  for (std::size_t i = 0; i < registry.size(); ++i)
    options.function_ids[registry[i].name] = static_cast<int>(i) + 1;
  const reports::IohExport result = reports::build_iohprofiler_export(dir, options);
  for (const auto& warning : result.warnings) fmt::print(stderr, "warning: {}\n", warning);

  prepare_output_directory(out);
  for (const auto& file : result.files) {
    const fs::path path = out / file.relative_path;
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("{}: cannot be created: {}", path.parent_path().string(), ec.message()));
    write_file_atomically(path, file.content);
  }
  fmt::print("wrote {} conditions, {} runs ({} files) to {}\n", result.conditions, result.runs,
             result.files.size(), out.string());
  return 0;
}

}  // namespace mightysim::cli
