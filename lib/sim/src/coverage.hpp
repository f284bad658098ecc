#pragma once
// The kernel's per-lane coverage bitmaps (private to lib/sim), marked by world's one cell rule.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "lanes.hpp"
#include "mightysim/world/cells.hpp"
#include "mightysim/world/world.hpp"

namespace mightysim::detail {

// The per-lane coverage bitmaps that the fitness tasks mark and clear.
struct CoverageMap {
  double cell = 1;
  int columns = 0, rows = 0, words_per_lane = 0;
  std::vector<std::uint64_t> visited;  // [slot][word]
  // The cell ranges of the point each lane of a block marks next, computed for the whole block
  // at once in SIMD (prepare); mark() takes them when it is asked for that very point.
  std::vector<double> ready_x, ready_y;     // [slot]
  std::vector<int> col0, col1, row0, row1;  // [slot]

  explicit CoverageMap(const WorldConfig& world)
      : cell(world.cell),
        columns(world.columns()),
        rows(world.rows()),
        words_per_lane((world.columns() * world.rows() + 63) / 64) {}

  void resize(std::size_t slots) {
    visited.assign(slots * words_per_lane, 0);
    // NaN equals no point, so a lane marks nothing from a range it did not prepare.
    for (auto* v : {&ready_x, &ready_y}) v->assign(slots, std::numeric_limits<double>::quiet_NaN());
    for (auto* v : {&col0, &col1, &row0, &row1}) v->assign(slots, 0);
  }
  const std::uint64_t* bits(int slot) const {
    return &visited[static_cast<std::size_t>(slot) * words_per_lane];
  }
  std::uint64_t* bits(int slot) {
    return &visited[static_cast<std::size_t>(slot) * words_per_lane];
  }
  // The cell ranges of block b's points (px, py): kLanes values each.
  void prepare(int b, const double* px, const double* py) {
    const std::size_t s = static_cast<std::size_t>(b) * kLanes;
    cell_ranges(px, cell, columns, kLanes, &col0[s], &col1[s]);
    cell_ranges(py, cell, rows, kLanes, &row0[s], &row1[s]);
    std::copy_n(px, kLanes, &ready_x[s]);
    std::copy_n(py, kLanes, &ready_y[s]);
  }
  int mark(int slot, double px, double py) {
    return mark(slot, px, py, [](int, int) {});
  }
  // The same, calling on_new(column, row) for each cell it newly marks (a recorded replay).
  template <class OnNew>
  int mark(int slot, double px, double py, OnNew on_new) {
    int c0, c1, r0, r1;
    if (px == ready_x[slot] && py == ready_y[slot]) {  // the rule is a function of the point
      c0 = col0[slot];
      c1 = col1[slot];
      r0 = row0[slot];
      r1 = row1[slot];
    } else {
      cell_range(px, cell, columns, c0, c1);
      cell_range(py, cell, rows, r0, r1);
    }
    std::uint64_t* b = bits(slot);
    int added = 0;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const int index = r * columns + c;
        const std::uint64_t mask = std::uint64_t{1} << (index & 63);
        const bool fresh = (b[index >> 6] & mask) == 0;
        added += fresh;
        b[index >> 6] |= mask;
        if (fresh) on_new(c, r);  // compiles away for the no-op of the unrecorded step
      }
    return added;
  }
  void clear(int slot) { std::fill_n(bits(slot), words_per_lane, 0); }
  void move_slot(int from, int to) { std::copy_n(bits(from), words_per_lane, bits(to)); }
};

}  // namespace mightysim::detail
