#pragma once
// Fault injection for the reliability tests (docs/reliability.md, "Fault injection points").
//
// MIGHTYSIM_FAULT=POINT:N[:ACTION] acts the N-th time the process reaches POINT (counted over
// all its threads):
//   kill        raise SIGKILL, as `kill -9` (the default)
//   exit        _exit(kExitStatus): no destructor, no flush, no atexit handler
//   hold=FILE   create FILE.held, wait until FILE exists, then go on (a test holds the process
//               at the point while it does something else, then releases it)
// Unset, reaching a point costs one test of a flag. The points are named in points(), in the
// order a study reaches them; reaching a name that is not listed is a logic error.
#include <string_view>
#include <vector>

namespace mightysim::fault {

inline constexpr int kExitStatus = 86;
inline constexpr const char* kVariable = "MIGHTYSIM_FAULT";

struct Point {
  std::string_view name;
  std::string_view when;     // what has just been done when the point is reached
  std::string_view reached;  // how often a study reaches it: "once", "each trial", ...
};
const std::vector<Point>& points();

// Acts when MIGHTYSIM_FAULT names `point` and this is its N-th reach.
void reach(std::string_view point);
// The same for the point `base` + "." + `step` (a file's write steps), without building it
// when no fault is armed.
void reach(std::string_view base, std::string_view step);

// Checks MIGHTYSIM_FAULT (when set): InputError naming the value otherwise. main() calls it
// before any work so that a misspelt point cannot let a test run pass by never acting.
void check_environment();

}  // namespace mightysim::fault
