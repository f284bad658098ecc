#pragma once
// The one cell rule: which coverage cells a point marks. The simulator's coverage count and the
// report's Figure 7 shading both use it, so the figure shades the cells the fitness counted.
#include <algorithm>

namespace mightysim {

// The column (or row) range [first, last] of cells whose closed interval [i*cell, (i+1)*cell]
// contains v, among `count` cells: one cell inside, two on a shared border. Coordinates outside
// the world go to the nearest edge cell. Written without branches (each correction adds a
// comparison's 0 or 1) so that cell_ranges below compiles to SIMD.
//
// The first guess multiplies by the reciprocal, which is cheaper than dividing and gives the
// same range: for fewer than 2^50 cells, both v * (1 / cell) and v / cell lie within one cell
// of T, the last i with i * cell <= v (each is v / cell to within a few rounding errors), and
// from T - 1, T or T + 1 the two corrections reach T, or T - 1 for a v exactly on the border
// T * cell, whose range is [T - 1, T] either way.
inline void cell_range(double v, double cell, int count, int& first, int& last) {
  int i = std::clamp(static_cast<int>(v * (1.0 / cell)), 0, count - 1);
  i -= (i * cell > v) & (i > 0);                // the guess was one cell too high
  i += ((i + 1) * cell < v) & (i + 1 < count);  // or too low
  first = i - ((i > 0) & (v == i * cell));
  last = i + ((i + 1 < count) & (v == (i + 1) * cell));
}

// The same rule for n values at once (the kernel's lanes).
inline void cell_ranges(const double* v, double cell, int count, int n, int* first, int* last) {
  for (int k = 0; k < n; ++k) cell_range(v[k], cell, count, first[k], last[k]);
}

}  // namespace mightysim
