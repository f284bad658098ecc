// The cell rule (lib/world/cells.hpp) against its definition, computed by brute force: the
// cells i whose closed interval [i * cell, (i + 1) * cell] contains v, the edge cell for a
// point outside the world. The rule itself guesses the cell by a multiplication and corrects
// the guess; the points here sit on and next to every cell border, where a wrong guess shows.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mightysim/core/rng.hpp"
#include "mightysim/world/cells.hpp"

namespace mightysim {
namespace {

void by_definition(double v, double cell, int count, int& first, int& last) {
  first = count;
  last = -1;
  for (int i = 0; i < count; ++i)
    if (i * cell <= v && v <= (i + 1) * cell) {
      first = std::min(first, i);
      last = std::max(last, i);
    }
  if (last < 0) first = last = v < 0 ? 0 : count - 1;
}

TEST(CellRule, MatchesTheDefinitionOnEveryBorderAndBetween) {
  Rng rng(5);
  int checked = 0;
  for (const double cell : {5.0, 0.1, 0.3, 1.0 / 3, 7.77, 2.5, 0.7})
    for (const double width : {100.0, 37.3, 3.0}) {
      const int count = static_cast<int>(std::ceil(width / cell));
      std::vector<double> points = {0.0, width, -1.0, width + 1};
      for (int i = 0; i <= count; ++i) {
        double up = i * cell, down = i * cell;
        for (int k = 0; k < 3; ++k) {
          points.push_back(up);
          points.push_back(down);
          up = std::nextafter(up, 1e300);
          down = std::nextafter(down, -1e300);
        }
      }
      for (int k = 0; k < 200; ++k) points.push_back(rng.uniform(0.0, width));
      std::vector<int> first(points.size()), last(points.size());
      cell_ranges(points.data(), cell, count, static_cast<int>(points.size()), first.data(),
                  last.data());
      for (std::size_t p = 0; p < points.size(); ++p) {
        int f = 0, l = 0, f_ref = 0, l_ref = 0;
        cell_range(points[p], cell, count, f, l);
        by_definition(points[p], cell, count, f_ref, l_ref);
        ASSERT_EQ(f, f_ref) << "cell " << cell << " width " << width << " v " << points[p];
        ASSERT_EQ(l, l_ref) << "cell " << cell << " width " << width << " v " << points[p];
        ASSERT_EQ(first[p], f);  // the lane version is the same rule
        ASSERT_EQ(last[p], l);
        ++checked;
      }
    }
  EXPECT_GT(checked, 5000);
}

}  // namespace
}  // namespace mightysim
