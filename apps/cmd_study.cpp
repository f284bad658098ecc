#include "commands.hpp"
#include "mightysim/error.hpp"

namespace mightysim::cli {

int run_study(const Args&) { throw InputError("study: not implemented yet"); }
int run_merge(const Args&) { throw InputError("merge: not implemented yet"); }

}  // namespace mightysim::cli
