#include <fmt/core.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/reports/report.hpp"

namespace mightysim::cli {

int run_report(const Args& args) {
  namespace po = boost::program_options;
  po::options_description own("report options");
  own.add_options()("help,h", "show this help")("dir", po::value<std::string>(),
                                                "results folder (as the first argument)")(
      "out", po::value<std::string>(),
      "report folder (default DIR/report; created, its files replaced)")(
      "alpha", po::value<double>()->default_value(0.05, "0.05"),
      "significance level of every test, 0 < alpha < 1");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  po::store(parse_arguments(args, own, &positional), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << "usage: mightysim report DIR [--out DIR/report] [--alpha 0.05]\n"
                 "Writes report.md, one CSV per table, curves.csv and the SVG figures of a results "
                 "folder.\n\n"
              << own;
    return 0;
  }
  if (!vm.count("dir")) throw InputError("a results folder DIR is required: mightysim report DIR");
  const std::filesystem::path dir = vm["dir"].as<std::string>();
  const std::filesystem::path out =
      vm.count("out") ? std::filesystem::path(vm["out"].as<std::string>()) : dir / "report";
  reports::ReportOptions options;
  options.alpha = vm["alpha"].as<double>();
  // The folder's own report/ is shared with a study finishing in another process.
  std::error_code ec_out, ec_own;
  const auto out_path = std::filesystem::weakly_canonical(out, ec_out);
  const auto own_path = std::filesystem::weakly_canonical(dir / "report", ec_own);
  const bool own_report = !ec_out && !ec_own && out_path == own_path;
  const reports::ReportOutcome outcome =
      own_report ? write_folder_report(dir, options) : reports::write_report(dir, out, options);
  fmt::print("wrote {} files to {} ({} of {} trials complete{})\n", outcome.files.size(),
             out.string(), outcome.trials_complete, outcome.trials_expected,
             outcome.trials_complete < outcome.trials_expected
                 ? "; the skipped ones are named above"
                 : "");
  return 0;
}

}  // namespace mightysim::cli
