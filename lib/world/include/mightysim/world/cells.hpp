#pragma once
// The one cell rule: which coverage cells a point marks. The simulator's coverage count and the
// report's Figure 7 shading both use it, so the figure shades the cells the fitness counted.
#include <algorithm>

namespace mightysim {

// The column (or row) range [first, last] of cells whose closed interval [i*cell, (i+1)*cell]
// contains v, among `count` cells: one cell inside, two on a shared border. Coordinates outside
// the world go to the nearest edge cell. Written without branches (each correction adds a
// comparison's 0 or 1) so that cell_ranges below compiles to SIMD.
inline void cell_range(double v, double cell, int count, int& first, int& last) {
  int i = std::clamp(static_cast<int>(v / cell), 0, count - 1);
  i -= (i * cell > v) & (i > 0);                // the division rounded up
  i += ((i + 1) * cell < v) & (i + 1 < count);  // or down
  first = i - ((i > 0) & (v == i * cell));
  last = i + ((i + 1 < count) & (v == (i + 1) * cell));
}

// The same rule for n values at once (the kernel's lanes).
inline void cell_ranges(const double* v, double cell, int count, int n, int* first, int* last) {
  for (int k = 0; k < n; ++k) cell_range(v[k], cell, count, first[k], last[k]);
}

}  // namespace mightysim
