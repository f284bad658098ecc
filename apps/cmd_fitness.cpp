#include <fmt/core.h>

#include "commands.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/fitness/fitness.hpp"

namespace mightysim::cli {

int run_fitness(const Args& args) {
  if (args.size() == 1 && (args[0] == "--list" || args[0] == "list")) {
    fmt::print("{}", describe_fitness_functions());
    return 0;
  }
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    fmt::print(
        "usage: mightysim fitness --list\n  lists the fitness functions with their parameters and "
        "defaults\n");
    return 0;
  }
  throw InputError("usage: mightysim fitness --list");
}

}  // namespace mightysim::cli
