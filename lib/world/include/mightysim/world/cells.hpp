#pragma once
// The one cell rule: which coverage cells a point marks. The simulator's coverage count and the
// report's Figure 7 shading both use it, so the figure shades the cells the fitness counted.
#include <algorithm>

namespace mightysim {

// The column (or row) range [first, last] of cells whose closed interval [i*cell, (i+1)*cell]
// contains v, among `count` cells: one cell inside, two on a shared border. Coordinates outside
// the world go to the nearest edge cell.
inline void cell_range(double v, double cell, int count, int& first, int& last) {
  int i = static_cast<int>(v / cell);
  i = std::clamp(i, 0, count - 1);
  if (i * cell > v && i > 0) --i;  // guard against the division rounding up
  if ((i + 1) * cell < v && i + 1 < count) ++i;
  first = last = i;
  if (i > 0 && v == i * cell) first = i - 1;
  if (i + 1 < count && v == (i + 1) * cell) last = i + 1;
}

}  // namespace mightysim
