#include <fmt/core.h>

#include <boost/program_options/errors.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string_view>

#include "commands.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/core/fault.hpp"
#include "mightysim/stats/error.hpp"

namespace {

struct Command {
  std::string_view name;
  int (*run)(const mightysim::cli::Args&);
  std::string_view summary;
};

constexpr Command kCommands[] = {
    {"train", mightysim::cli::run_train, "run one PSO training of a controller"},
    {"evaluate", mightysim::cli::run_evaluate, "evaluate a saved controller (weights file)"},
    {"study", mightysim::cli::run_study,
     "run an architecture-comparison study of many seeded trials"},
    {"merge", mightysim::cli::run_merge, "join results folders of separate shards"},
    {"report", mightysim::cli::run_report, "write the Markdown/CSV/SVG report of a results folder"},
    {"slurm", mightysim::cli::run_slurm,
     "write (and submit) the Slurm job array of a study and its report job"},
    {"export", mightysim::cli::run_export,
     "export a results folder for other tools (IOHanalyzer: --format iohprofiler)"},
    {"fitness", mightysim::cli::run_fitness, "list the fitness functions and their parameters"},
    {"stats", mightysim::cli::run_stats, "statistics on data files (describe, compare, ...)"},
};

void print_usage(std::FILE* out) {
  fmt::print(out,
             "mightysim {}: PSO-trained neural controllers for the MightyMouse two-task robot\n\n"
             "usage: mightysim COMMAND [OPTIONS]\n\ncommands:\n",
             MIGHTYSIM_VERSION);
  for (const auto& c : kCommands) fmt::print(out, "  {:<10} {}\n", c.name, c.summary);
  fmt::print(out, "\n'mightysim COMMAND --help' lists a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // A write past the file-size limit (ulimit -f) would kill the process with SIGXFSZ; ignored,
  // the write fails with EFBIG and the error names the file (finished trials are kept).
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    print_usage(stdout);
    return 0;
  }
  if (first == "--version") {
    fmt::print("mightysim {}\n", MIGHTYSIM_VERSION);
    return 0;
  }
  for (const auto& command : kCommands) {
    if (command.name != first) continue;
    // Boost.Program_options replaces %NAME% placeholders in its messages until none is left, so
    // an argument holding one (as an unknown option or a bad value) made what() loop forever.
    for (int i = 2; i < argc; ++i) {
      const std::string_view arg = argv[i];
      for (std::size_t p = arg.find('%'); p != std::string_view::npos; p = arg.find('%', p + 1)) {
        std::size_t q = p + 1;
        while (q < arg.size() && ((arg[q] >= 'a' && arg[q] <= 'z') || arg[q] == '_')) ++q;
        if (q > p + 1 && q < arg.size() && arg[q] == '%') {
          fmt::print(stderr, "mightysim {}: error: argument '{}': '{}' is not allowed\n", first,
                     arg, arg.substr(p, q - p + 1));
          return 2;
        }
      }
    }
    const mightysim::cli::Args args(argv + 2, argv + argc);
    try {
      mightysim::fault::check_environment();
      return command.run(args);
    } catch (const mightysim::InputError& e) {
      fmt::print(stderr, "mightysim {}: error: {}\n", first, e.what());
      return 2;
    } catch (const mightysim::stats::InputError& e) {
      fmt::print(stderr, "mightysim {}: error: {}\n", first, e.what());
      return 2;
    } catch (const boost::program_options::error& e) {
      fmt::print(stderr, "mightysim {}: error: {}\n", first, e.what());
      return 2;
    } catch (const std::exception& e) {
      fmt::print(stderr, "mightysim {}: internal error: {}\n", first, e.what());
      return 1;
    }
  }
  fmt::print(stderr, "mightysim: error: unknown command '{}'\n\n", first);
  print_usage(stderr);
  return 2;
}
