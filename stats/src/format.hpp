#pragma once
// Number formatting for the library's notes (no fmt dependency). Internal.
#include <cstdio>
#include <string>

namespace mightysim::stats::detail {

inline std::string g6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace mightysim::stats::detail
