#include "commands.hpp"
#include "mightysim/error.hpp"

namespace mightysim::cli {

int run_report(const Args&) { throw InputError("report: not implemented yet"); }

}  // namespace mightysim::cli
