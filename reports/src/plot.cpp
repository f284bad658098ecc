#include "mightysim/reports/plot.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mightysim::reports::plot {

namespace {

constexpr const char* kFont = "DejaVu Sans, Verdana, Arial, sans-serif";
constexpr double kTickFont = 12;
constexpr double kLabelFont = 14;
constexpr double kTitleFont = 16;
constexpr double kLegendFont = 13;
// A marked cell: translucent, so that a cell inside the charger or under an obstacle shows.
constexpr const char* kCellFill = "#0072B2";
constexpr double kCellOpacity = 0.3;

// Pixel coordinates: three decimals are far below a pixel and keep files deterministic.
std::string px(double v) {
  std::string s = fmt::format("{:.3f}", v);
  if (s == "-0.000") s = "0.000";
  return s;
}

void header(std::string& out, double width, double height) {
  out += fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" "
      "font-family=\"{2}\">\n"
      "<rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"#ffffff\"/>\n",
      px(width), px(height), kFont);
}

void text(std::string& out, double x, double y, std::string_view s, double size,
          std::string_view anchor = "start", std::string_view extra = "") {
  out += fmt::format(
      "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" "
      "fill=\"#000000\"{}{}>{}</text>\n",
      px(x), px(y), size, anchor, extra.empty() ? "" : " ", extra, xml_escape(s));
}

std::string dash_attr(const std::string& dash) {
  return dash.empty() ? std::string() : fmt::format(" stroke-dasharray=\"{}\"", dash);
}

void marker(std::string& out, Marker m, double x, double y, double r, const std::string& colour) {
  const std::string style =
      fmt::format("fill=\"{}\" stroke=\"#000000\" stroke-width=\"0.6\"", colour);
  switch (m) {
    case Marker::Circle:
      out += fmt::format("<circle class=\"marker\" cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>\n", px(x),
                         px(y), px(r), style);
      break;
    case Marker::Square:
      out +=
          fmt::format("<rect class=\"marker\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {}/>\n",
                      px(x - r * 0.9), px(y - r * 0.9), px(1.8 * r), px(1.8 * r), style);
      break;
    case Marker::Triangle:
      out += fmt::format("<polygon class=\"marker\" points=\"{},{} {},{} {},{}\" {}/>\n", px(x),
                         px(y - 1.2 * r), px(x + 1.1 * r), px(y + 0.8 * r), px(x - 1.1 * r),
                         px(y + 0.8 * r), style);
      break;
    case Marker::Diamond:
      out += fmt::format("<polygon class=\"marker\" points=\"{},{} {},{} {},{} {},{}\" {}/>\n",
                         px(x), px(y - 1.3 * r), px(x + 1.1 * r), px(y), px(x), px(y + 1.3 * r),
                         px(x - 1.1 * r), px(y), style);
      break;
    case Marker::Cross:
    case Marker::Plus: {
      const double a = m == Marker::Cross ? 0.8 * r : r;
      const bool diag = m == Marker::Cross;
      const std::string s = fmt::format("stroke=\"{}\" stroke-width=\"2.2\"", colour);
      if (diag) {
        out += fmt::format("<path class=\"marker\" d=\"M{} {}L{} {}M{} {}L{} {}\" {}/>\n",
                           px(x - a), px(y - a), px(x + a), px(y + a), px(x - a), px(y + a),
                           px(x + a), px(y - a), s);
      } else {
        out +=
            fmt::format("<path class=\"marker\" d=\"M{} {}L{} {}M{} {}L{} {}\" {}/>\n", px(x - a),
                        px(y), px(x + a), px(y), px(x), px(y - a), px(x), px(y + a), s);
      }
      break;
    }
  }
}

double finite_min(const std::vector<double>& v, double init) {
  for (double x : v)
    if (std::isfinite(x)) init = std::min(init, x);
  return init;
}
double finite_max(const std::vector<double>& v, double init) {
  for (double x : v)
    if (std::isfinite(x)) init = std::max(init, x);
  return init;
}

// Ticks whose labels, `size` px, fit `pixels_per_unit` apart with a gap; fewer when they would not.
Ticks fitting_ticks(double lo, double hi, int target, double pixels_per_unit, double size,
                    bool horizontal) {
  for (int t = std::max(target, 2); t >= 2; --t) {
    Ticks ticks = nice_ticks(lo, hi, t);
    double need = 0;
    for (double v : ticks.values)
      need = std::max(
          need, horizontal ? text_width(tick_label(v, ticks.decimals), size) + 14 : size * 1.8);
    if (ticks.step * pixels_per_unit >= need) return ticks;
  }
  return nice_ticks(lo, hi, 1);
}

}  // namespace

Ticks nice_ticks(double lo, double hi, int target) {
  Ticks t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    t.values = {lo};
    return t;
  }
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  // The nice step nearest the raw one, so the count stays near the target.
  const double mult = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
  t.step = mult * mag;
  const double power = std::floor(std::log10(t.step) + 1e-9);
  t.decimals = power < 0 ? static_cast<int>(-power) : 0;
  const double first = std::ceil(lo / t.step - 1e-9);
  for (double k = first;; k += 1) {
    double v = k * t.step;
    if (v > hi + t.step * 1e-9) break;
    if (std::fabs(v) < t.step * 1e-9) v = 0;
    t.values.push_back(v);
  }
  return t;
}

void nice_range(double& lo, double& hi, int target) {
  if (!(hi > lo)) {
    const double pad = std::max(std::fabs(lo) * 0.05, 1.0);
    lo -= pad;
    hi += pad;
  }
  const Ticks t = nice_ticks(lo, hi, target);
  lo = std::floor(lo / t.step + 1e-9) * t.step;
  hi = std::ceil(hi / t.step - 1e-9) * t.step;
}

std::string tick_label(double value, int decimals) {
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-' ? 1 : 0);
  return s;
}

double text_width(std::string_view s, double size) {
  double w = 0;
  for (const char c : s) {
    if (c == ' ') {
      w += 0.32;
    } else if (std::string_view(".,:;!|'ilIj()[]").find(c) != std::string_view::npos) {
      w += 0.34;
    } else if ((c >= 'A' && c <= 'Z') || c == 'm' || c == 'w' || c == '%') {
      w += 0.78;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      w += 0.35;  // a UTF-8 byte; a multi-byte character counts about one wide glyph
    } else {
      w += 0.64;
    }
  }
  return w * size;
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SeriesStyle series_style(std::size_t i) {
  // Okabe-Ito colours; the lightness alternates dark/light and every series has its own dash
  // pattern and marker, so the curves stay apart in greyscale.
  static const SeriesStyle kStyles[] = {
      {"#0072B2", "", Marker::Circle},           {"#E69F00", "9 4", Marker::Square},
      {"#000000", "2 3", Marker::Triangle},      {"#CC79A7", "12 3 3 3", Marker::Diamond},
      {"#009E73", "6 2 2 2 2 2", Marker::Cross}, {"#D55E00", "4 4", Marker::Plus},
      {"#56B4E9", "14 4", Marker::Circle},       {"#666666", "1 2", Marker::Square},
  };
  constexpr std::size_t n = sizeof(kStyles) / sizeof(kStyles[0]);
  // Beyond the first n, the colour cycles and the dash and marker shift by the cycle, so the
  // first n * n series differ from each other in colour or dash (series i and i + n share the
  // colour, never the dash).
  const std::size_t cycle = i / n;
  return {kStyles[i % n].colour, kStyles[(i + cycle) % n].dash,
          kStyles[(i + 3 * cycle) % n].marker};
}

std::string line_chart_svg(const LineChart& chart) {
  // Data ranges.
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const Series& s : chart.series) {
    xlo = finite_min(s.x, xlo);
    xhi = finite_max(s.x, xhi);
    ylo = finite_min(s.low, finite_min(s.y, ylo));
    yhi = finite_max(s.high, finite_max(s.y, yhi));
  }
  if (!std::isfinite(xlo)) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  if (!(xhi > xlo)) xhi = xlo + 1;
  nice_range(ylo, yhi, 6);

  // Layout: y tick labels decide the left margin, the legend the right one. Many series get
  // a tighter legend, and the chart grows taller when even that would not fit beside the plot.
  const double top = 48, bottom_space = 64;
  const std::size_t k = chart.series.size();
  const double legend_pitch = k > 12 ? 18 : 24;
  const double legend_h = 10 + (static_cast<double>(k) + 1) * legend_pitch;
  const double height = std::max(chart.height, top + legend_h + bottom_space);
  const double plot_h = height - top - bottom_space;
  const Ticks yt = fitting_ticks(ylo, yhi, 8, plot_h / (yhi - ylo), kTickFont, false);
  double ylab_w = 0;
  for (double v : yt.values)
    ylab_w = std::max(ylab_w, text_width(tick_label(v, yt.decimals), kTickFont));
  const double left = 12 + kLabelFont + 12 + ylab_w + 8;
  double legend_w = text_width("shaded: " + chart.band_label, kLegendFont) - 50;
  for (const Series& s : chart.series)
    legend_w = std::max(legend_w, text_width(s.label, kLegendFont));
  legend_w += 20 + 40 + 10 + 16;
  // Long labels widen the chart rather than squeeze the plot below half of it.
  const double width = std::max(chart.width, left + legend_w + chart.width / 2);
  const double x0 = left, x1 = width - legend_w, y0 = top, y1 = top + plot_h;
  const double plot_w = x1 - x0;
  const auto X = [&](double v) { return x0 + (v - xlo) / (xhi - xlo) * plot_w; };
  const auto Y = [&](double v) { return y1 - (v - ylo) / (yhi - ylo) * plot_h; };
  const Ticks xt =
      fitting_ticks(xlo, xhi, static_cast<int>(plot_w / 80), plot_w / (xhi - xlo), kTickFont, true);

  std::string out;
  header(out, width, height);
  text(out, (x0 + x1) / 2, 28, chart.title, kTitleFont, "middle", "font-weight=\"bold\"");
  // Grid and ticks.
  out += "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double v : yt.values)
    out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", px(x0), px(Y(v)),
                       px(x1), px(Y(v)));
  for (double v : xt.values)
    out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", px(X(v)), px(y0),
                       px(X(v)), px(y1));
  out += "</g>\n";
  for (double v : yt.values) {
    out += fmt::format(
        "<line class=\"ytick\" data-value=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
        "stroke=\"#000000\"/>\n",
        tick_label(v, yt.decimals), px(x0 - 5), px(Y(v)), px(x0), px(Y(v)));
    text(out, x0 - 8, Y(v) + kTickFont * 0.35, tick_label(v, yt.decimals), kTickFont, "end");
  }
  for (double v : xt.values) {
    out += fmt::format(
        "<line class=\"xtick\" data-value=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
        "stroke=\"#000000\"/>\n",
        tick_label(v, xt.decimals), px(X(v)), px(y1), px(X(v)), px(y1 + 5));
    text(out, X(v), y1 + 8 + kTickFont, tick_label(v, xt.decimals), kTickFont, "middle");
  }
  text(out, (x0 + x1) / 2, height - 16, chart.x_label, kLabelFont, "middle");
  const double ly = (y0 + y1) / 2;
  text(out, 12 + kLabelFont, ly, chart.y_label, kLabelFont, "middle",
       fmt::format("transform=\"rotate(-90 {} {})\"", px(12 + kLabelFont), px(ly)));

  // Bands first, so that every curve lies on top of every band.
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    if (s.low.size() != s.x.size() || s.high.size() != s.x.size() || s.x.empty()) continue;
    std::string pts;
    for (std::size_t j = 0; j < s.x.size(); ++j)
      pts += fmt::format("{},{} ", px(X(s.x[j])), px(Y(s.high[j])));
    for (std::size_t j = s.x.size(); j-- > 0;)
      pts += fmt::format("{},{} ", px(X(s.x[j])), px(Y(s.low[j])));
    pts.pop_back();
    out += fmt::format(
        "<polygon class=\"band\" data-label=\"{}\" points=\"{}\" fill=\"{}\" fill-opacity=\"0.16\" "
        "stroke=\"none\"/>\n",
        xml_escape(s.label), pts, series_style(i).colour);
  }
  for (std::size_t i = 0; i < k; ++i) {
    const Series& s = chart.series[i];
    const SeriesStyle st = series_style(i);
    std::string pts;
    for (std::size_t j = 0; j < s.x.size(); ++j)
      pts += fmt::format("{},{} ", px(X(s.x[j])), px(Y(s.y[j])));
    if (!pts.empty()) pts.pop_back();
    out += fmt::format(
        "<polyline class=\"series\" data-label=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"2\" "
        "stroke-linejoin=\"round\"{}/>\n",
        xml_escape(s.label), pts, st.colour, dash_attr(st.dash));
    // Ten markers per curve, staggered between the series so that they do not sit on each other.
    if (s.x.size() >= 2) {
      for (int m = 0; m < 10; ++m) {
        const double frac = (m + (i + 1.0) / (k + 1.0)) / 10.0;
        const std::size_t j = static_cast<std::size_t>(std::lround(frac * (s.x.size() - 1)));
        marker(out, st.marker, X(s.x[j]), Y(s.y[j]), 4.5, st.colour);
      }
    } else if (s.x.size() == 1) {
      marker(out, st.marker, X(s.x[0]), Y(s.y[0]), 4.5, st.colour);
    }
  }
  out += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\"/>\n",
      px(x0), px(y0), px(plot_w), px(plot_h));

  // Legend, right of the plot area.
  const double lx = x1 + 20;
  double lyy = y0 + 10;
  for (std::size_t i = 0; i < k; ++i) {
    const SeriesStyle st = series_style(i);
    // A series' band swatch: its own colour at the band's opacity, behind its line.
    if (!chart.series[i].low.empty())
      out += fmt::format(
          "<rect class=\"legend-band\" x=\"{}\" y=\"{}\" width=\"40\" height=\"12\" "
          "fill=\"{}\" fill-opacity=\"0.16\"/>\n",
          px(lx), px(lyy - 6), st.colour);
    out += fmt::format(
        "<line class=\"legend\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" "
        "stroke-width=\"2\"{}/>\n",
        px(lx), px(lyy), px(lx + 40), px(lyy), st.colour, dash_attr(st.dash));
    marker(out, st.marker, lx + 20, lyy, 4.5, st.colour);
    text(out, lx + 50, lyy + kLegendFont * 0.35, chart.series[i].label, kLegendFont);
    lyy += legend_pitch;
  }
  bool any_band = false;
  for (const Series& s : chart.series) any_band = any_band || !s.low.empty();
  // The bands' meaning in words: each swatch above already shows its series' band colour.
  if (any_band) text(out, lx, lyy + kLegendFont * 0.35, "shaded: " + chart.band_label, kLegendFont);
  out += "</svg>\n";
  return out;
}

std::string world_figure_svg(const WorldFigure& fig) {
  const std::size_t k = std::max<std::size_t>(fig.panels.size(), 1);
  const std::size_t cols = std::min<std::size_t>(k, std::max<std::size_t>(fig.columns, 1));
  const std::size_t rows = (k + cols - 1) / cols;
  // Every panel is panel_width wide; the row height fits the tallest world.
  double aspect = fig.panels.empty() ? 1.0 : 0.0;
  for (const auto& p : fig.panels) aspect = std::max(aspect, p.world.height / p.world.width);
  const double pw = fig.panel_width, ph = pw * aspect;
  const double pad_left = 58, pad_top = 46, pad_bottom = 44, pad_right = 18;
  const double cell_w = pad_left + pw + pad_right, cell_h = pad_top + ph + pad_bottom;
  const double title_h = 40;
  const double width = std::max(cols * cell_w + 20, 560.0);

  // Legend items, wrapped into rows that fit the width.
  struct Item {
    std::string kind, label;
  };
  const std::vector<Item> items = {{"obstacle", "obstacle"},
                                   {"charger", "charger"},
                                   {"cell", "cell the simulator marked (best_cells.tsv)"},
                                   {"coverage", "coverage phase"},
                                   {"charge", "return-to-charger phase"},
                                   {"start", "start"},
                                   {"end", "end of the path"}};
  std::vector<std::vector<const Item*>> legend_rows(1);
  double row_w = 0;
  for (const Item& it : items) {
    const double w = 40 + text_width(it.label, kLegendFont) + 24;
    if (row_w + w > width - 40 && !legend_rows.back().empty()) {
      legend_rows.emplace_back();
      row_w = 0;
    }
    legend_rows.back().push_back(&it);
    row_w += w;
  }
  const double legend_h = legend_rows.size() * 24 + 12;
  const double height = title_h + rows * cell_h + legend_h;

  std::string out;
  header(out, width, height);
  text(out, width / 2, 26, fig.title, kTitleFont, "middle", "font-weight=\"bold\"");
  const std::string cov_colour = "#0072B2", charge_colour = "#D55E00";

  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const WorldPanel& panel = fig.panels[p];
    const results::World& w = panel.world;
    const double s = pw / w.width;
    const double ox = (p % cols) * cell_w + 10 + pad_left,
                 oy = title_h + (p / cols) * cell_h + pad_top;
    const double wh = w.height * s;
    const auto X = [&](double x) { return ox + x * s; };
    const auto Y = [&](double y) { return oy + (w.height - y) * s; };
    out += fmt::format("<g class=\"panel\" data-condition=\"{}\"{}>\n", xml_escape(panel.condition),
                       panel.run >= 0 ? fmt::format(" data-run=\"{}\"", panel.run) : "");
    // Titles, shrunk to the panel width when long.
    const double avail = pw + pad_left;
    const double tsize = std::min(14.0, 14.0 * avail / std::max(1.0, text_width(panel.title, 14)));
    text(out, ox + pw / 2, oy - 26, panel.title, tsize, "middle", "font-weight=\"bold\"");
    const double ssize =
        std::min(12.0, 12.0 * avail / std::max(1.0, text_width(panel.subtitle, 12)));
    text(out, ox + pw / 2, oy - 9, panel.subtitle, ssize, "middle");
    out += fmt::format(
        "<clipPath id=\"world{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" "
        "height=\"{}\"/></clipPath>\n",
        p, px(ox), px(oy), px(pw), px(wh));
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n",
                       px(ox), px(oy), px(pw), px(wh));
    out += fmt::format("<g clip-path=\"url(#world{})\">\n", p);
    const auto rect = [&](const results::Rect& r, const char* cls, const char* fill,
                          const char* stroke) {
      const double x0 = std::max(r.x0, 0.0), x1 = std::min(r.x1, w.width);
      const double y0 = std::max(r.y0, 0.0), y1 = std::min(r.y1, w.height);
      if (!(x1 > x0 && y1 > y0)) return;
      out += fmt::format(
          "<rect class=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" "
          "stroke=\"{}\" stroke-width=\"1\"/>\n",
          cls, px(X(x0)), px(Y(y1)), px((x1 - x0) * s), px((y1 - y0) * s), fill, stroke);
    };
    // The charger and the obstacles under the cells: a cell marked inside the charger, or under
    // an obstacle (the listing marks the point before the clamp), stays visible.
    rect(w.charger, "charger", "#ffd94a", "#8a6d00");
    for (const auto& o : w.obstacles) rect(o, "obstacle", "#6e6e6e", "#000000");
    // The marked cells, each once, in the order first marked.
    const int ncols = static_cast<int>(std::ceil(w.width / w.cell - 1e-9));
    const int nrows = static_cast<int>(std::ceil(w.height / w.cell - 1e-9));
    if (ncols > 0 && nrows > 0 && static_cast<long>(ncols) * nrows <= 1'000'000) {
      std::vector<char> drawn(static_cast<std::size_t>(ncols) * nrows, 0);
      for (const auto& cell : panel.cells) {
        if (cell.column < 0 || cell.column >= ncols || cell.row < 0 || cell.row >= nrows) continue;
        char& seen = drawn[static_cast<std::size_t>(cell.row) * ncols + cell.column];
        if (seen) continue;
        seen = 1;
        out += fmt::format(
            "<rect class=\"cell\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" "
            "fill=\"{}\" fill-opacity=\"{}\"/>\n",
            px(X(cell.column * w.cell)), px(Y((cell.row + 1) * w.cell)), px(w.cell * s),
            px(w.cell * s), kCellFill, kCellOpacity);
      }
      if (w.cell * s >= 3) {  // a grid finer than 3 px is only grey
        std::string d;
        for (int c = 1; c < ncols; ++c)
          d += fmt::format("M{} {}V{}", px(X(c * w.cell)), px(oy), px(oy + wh));
        for (int r = 1; r < nrows; ++r)
          d += fmt::format("M{} {}H{}", px(ox), px(Y(r * w.cell)), px(ox + pw));
        out += fmt::format(
            "<path class=\"grid\" d=\"{}\" stroke=\"#c8c8c8\" stroke-width=\"0.5\" "
            "fill=\"none\"/>\n",
            d);
      }
    }
    // The path: coverage phase solid, the charge phase dashed from where the coverage ended.
    std::string cov = fmt::format("{},{}", px(X(w.start_x)), px(Y(w.start_y)));
    std::string chg;
    double lastx = w.start_x, lasty = w.start_y;
    for (const auto& pt : panel.path) {
      if (pt.phase == results::Phase::coverage) {
        cov += fmt::format(" {},{}", px(X(pt.x)), px(Y(pt.y)));
      } else {
        if (chg.empty()) chg = fmt::format("{},{}", px(X(lastx)), px(Y(lasty)));
        chg += fmt::format(" {},{}", px(X(pt.x)), px(Y(pt.y)));
      }
      lastx = pt.x;
      lasty = pt.y;
    }
    if (!panel.path.empty()) {
      out += fmt::format(
          "<polyline class=\"path-coverage\" points=\"{}\" fill=\"none\" stroke=\"{}\" "
          "stroke-width=\"1.3\" "
          "stroke-linejoin=\"round\"/>\n",
          cov, cov_colour);
      if (!chg.empty())
        out += fmt::format(
            "<polyline class=\"path-charge\" points=\"{}\" fill=\"none\" stroke=\"{}\" "
            "stroke-width=\"2\" "
            "stroke-dasharray=\"5 3\" stroke-linejoin=\"round\"/>\n",
            chg, charge_colour);
    }
    out += "</g>\n";
    if (panel.path.empty()) text(out, ox + pw / 2, oy + wh / 2, "no complete trial", 14, "middle");
    out += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\" "
        "stroke-width=\"1.2\"/>\n",
        px(ox), px(oy), px(pw), px(wh));
    // Start pose (with a heading tick) and the path's end.
    const double sx = X(w.start_x), sy = Y(w.start_y);
    out += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\" stroke-width=\"2\"/>\n",
        px(sx), px(sy), px(sx + 10 * std::cos(w.start_heading)),
        px(sy - 10 * std::sin(w.start_heading)));
    out += fmt::format(
        "<circle class=\"start\" cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"#ffffff\" stroke=\"#000000\" "
        "stroke-width=\"2\"/>\n",
        px(sx), px(sy));
    if (!panel.path.empty())
      out += fmt::format(
          "<rect class=\"end\" x=\"{}\" y=\"{}\" width=\"8\" height=\"8\" fill=\"#000000\"/>\n",
          px(X(lastx) - 4), px(Y(lasty) - 4));
    // Axis ticks of world units.
    const Ticks xt = fitting_ticks(0, w.width, 5, s, 11, true);
    for (double v : xt.values) {
      out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\"/>\n",
                         px(X(v)), px(oy + wh), px(X(v)), px(oy + wh + 4));
      text(out, X(v), oy + wh + 16, tick_label(v, xt.decimals), 11, "middle");
    }
    const Ticks yt = fitting_ticks(0, w.height, 5, s, 11, false);
    for (double v : yt.values) {
      out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000000\"/>\n",
                         px(ox - 4), px(Y(v)), px(ox), px(Y(v)));
      text(out, ox - 7, Y(v) + 4, tick_label(v, yt.decimals), 11, "end");
    }
    double ylab_w = 0;
    for (double v : yt.values)
      ylab_w = std::max(ylab_w, text_width(tick_label(v, yt.decimals), 11));
    text(out, ox + pw / 2, oy + wh + 34, "x (world units)", 12, "middle", "class=\"axis-title\"");
    const double yx = ox - 7 - ylab_w - 10;
    text(out, yx, oy + wh / 2, "y (world units)", 12, "middle",
         fmt::format("class=\"axis-title\" transform=\"rotate(-90 {} {})\"", px(yx),
                     px(oy + wh / 2)));
    out += "</g>\n";
  }

  // Legend.
  double ly = title_h + rows * cell_h + 14;
  for (const auto& row : legend_rows) {
    double row_width = 0;
    for (const Item* it : row) row_width += 40 + text_width(it->label, kLegendFont) + 24;
    double lx = (width - row_width) / 2;
    for (const Item* it : row) {
      const std::string& kd = it->kind;
      if (kd == "obstacle" || kd == "charger" || kd == "cell") {
        const char* fill = kd == "obstacle" ? "#6e6e6e" : kd == "charger" ? "#ffd94a" : kCellFill;
        const char* stroke = kd == "obstacle" ? "#000000" : kd == "charger" ? "#8a6d00" : "#c8c8c8";
        out += fmt::format(
            "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"14\" fill=\"{}\"{} stroke=\"{}\"/>\n",
            px(lx), px(ly - 7), fill,
            kd == "cell" ? fmt::format(" fill-opacity=\"{}\"", kCellOpacity) : std::string(),
            stroke);
      } else if (kd == "coverage" || kd == "charge") {
        out += fmt::format(
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n",
            px(lx), px(ly), px(lx + 30), px(ly), kd == "coverage" ? cov_colour : charge_colour,
            kd == "coverage" ? "1.6" : "2", kd == "coverage" ? "" : " stroke-dasharray=\"5 3\"");
      } else if (kd == "start") {
        out += fmt::format(
            "<circle cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"#ffffff\" stroke=\"#000000\" "
            "stroke-width=\"2\"/>\n",
            px(lx + 15), px(ly));
      } else {
        out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"8\" height=\"8\" fill=\"#000000\"/>\n",
                           px(lx + 11), px(ly - 4));
      }
      text(out, lx + 38, ly + kLegendFont * 0.35, it->label, kLegendFont);
      lx += 40 + text_width(it->label, kLegendFont) + 24;
    }
    ly += 24;
  }
  out += "</svg>\n";
  return out;
}

}  // namespace mightysim::reports::plot
