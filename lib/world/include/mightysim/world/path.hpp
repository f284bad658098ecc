#pragma once
// A recorded path: the position after each move and the phase of the evaluation it belongs to
// (best_path.tsv, docs/formats.md). Here, below the fitness functions that name the phases, so
// that the results reader and the report figures share the simulator's type.
#include <cstdint>

namespace mightysim {

enum class Phase : std::uint8_t { coverage = 1, charge = 2 };

// One recorded move: the position after it and the phase it belongs to.
struct PathPoint {
  double x = 0, y = 0;
  Phase phase = Phase::coverage;
};

}  // namespace mightysim
