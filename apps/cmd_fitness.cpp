#include <fmt/core.h>

#include "commands.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/fitness/fitness.hpp"
#include "options.hpp"

namespace mightysim::cli {

int run_fitness(const Args& args) {
  po::options_description own("fitness options");
  own.add_options()("help,h", "show this help")(
      "list", "list the fitness functions with their parameters and defaults");
  // `mightysim fitness list` is the same as --list.
  Args given = args;
  if (!given.empty() && given[0] == "list") given[0] = "--list";
  po::variables_map vm;
  po::store(parse_arguments(given, own), vm);
  if (vm.count("help")) {
    fmt::print(
        "usage: mightysim fitness --list\n  lists the fitness functions with their parameters and "
        "defaults\n");
    return 0;
  }
  if (!vm.count("list")) throw InputError("usage: mightysim fitness --list");
  fmt::print("{}", describe_fitness_functions());
  return 0;
}

}  // namespace mightysim::cli
