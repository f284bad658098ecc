#pragma once
// A small SVG plotting module: line charts with confidence bands and the world-and-paths
// figure. Pure text output, no dependency on the simulator; the layout estimates text widths
// from the font size so that labels do not overlap.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mightysim/results/reader.hpp"

namespace mightysim::reports::plot {

// Tick values at a 1-2-5 step (1, 2 or 5 times a power of ten).
struct Ticks {
  std::vector<double> values;
  double step = 1;
  int decimals = 0;  // digits after the point that the step needs
};

// At most about `target` ticks inside [lo, hi] (lo < hi), at multiples of the step.
Ticks nice_ticks(double lo, double hi, int target);
// [lo, hi] widened outwards to multiples of a nice step (for the value axis).
void nice_range(double& lo, double& hi, int target);
std::string tick_label(double value, int decimals);

// Estimated width in pixels of `text` in the sans-serif font at `size` px.
double text_width(std::string_view text, double size);

std::string xml_escape(std::string_view text);

enum class Marker { Circle, Square, Triangle, Diamond, Cross, Plus };

// Colour (Okabe-Ito, ordered so that neighbours differ in lightness too), dash pattern and
// marker of series i, so that series stay apart in greyscale.
struct SeriesStyle {
  std::string colour;
  std::string dash;  // SVG stroke-dasharray; empty = solid
  Marker marker = Marker::Circle;
};
SeriesStyle series_style(std::size_t i);

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> low;  // band; empty = none (both or neither)
  std::vector<double> high;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string band_label = "95% confidence band";
  std::vector<Series> series;
  double width = 880;
  double height = 520;
};

// The chart's SVG. Each curve is `<polyline class="series" data-label="..." points="...">`;
// each axis tick a `<line class="xtick|ytick" data-value="..." ...>` at its pixel position,
// so a reader can map points back to data.
std::string line_chart_svg(const LineChart& chart);

struct WorldPanel {
  std::string title;      // first line (bold)
  std::string subtitle;   // second line
  std::string condition;  // the panel's data-condition
  int run = -1;           // its data-run; -1: no trial (the attribute is left out)
  results::World world;
  std::vector<results::PathPoint> path;  // empty: the panel says "no complete trial"
  // The cells the simulator marked (best_cells.tsv), each drawn once however often it occurs;
  // the plot never derives cells from the path.
  std::vector<results::CellMark> cells;
};

struct WorldFigure {
  std::string title;
  std::vector<WorldPanel> panels;
  double panel_width = 300;  // pixels for the world's width
  std::size_t columns = 3;   // panels per row
};

// One `<g class="panel" data-condition=".." data-run="..">` per entry: the coverage grid with
// each marked cell a `<rect class="cell">` inside its panel, obstacles, charger, start pose, the
// coverage phase of the path solid and the charge phase dashed in another colour, x and y axis
// titles.
std::string world_figure_svg(const WorldFigure& figure);

}  // namespace mightysim::reports::plot
