#include <fmt/core.h>

#include "commands.hpp"
#include "mightysim/stats/error.hpp"

namespace mightysim::cli {

int run_stats(const Args&) { throw stats::InputError("mightysim stats: not implemented yet"); }

}  // namespace mightysim::cli
