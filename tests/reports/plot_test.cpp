#include <gtest/gtest.h>

#include <cmath>

#include "mightysim/reports/plot.hpp"
#include "test_support.hpp"

namespace plot = mightysim::reports::plot;

namespace {

bool is_125_step(double step) {
  const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / mag;
  return std::fabs(m - 1) < 1e-9 || std::fabs(m - 2) < 1e-9 || std::fabs(m - 5) < 1e-9;
}

}  // namespace

TEST(ReportsPlot, NiceTicksUseOneTwoFiveStepsInsideTheRange) {
  struct Case {
    double lo, hi;
    int target;
  };
  for (const Case c : {Case{0, 1000, 5}, Case{0, 20, 6}, Case{8452.3, 9671, 6}, Case{-3.2, 0.7, 5},
                       Case{0.0012, 0.0047, 4}, Case{0, 7, 8}, Case{1e6, 3e6, 5}}) {
    const plot::Ticks t = plot::nice_ticks(c.lo, c.hi, c.target);
    ASSERT_GE(t.values.size(), 2u) << c.lo << " " << c.hi;
    EXPECT_TRUE(is_125_step(t.step)) << t.step;
    EXPECT_LE(t.values.size(), static_cast<std::size_t>(c.target * 1.5) + 2);
    EXPECT_GE(t.values.size(), static_cast<std::size_t>(c.target / 2));
    for (double v : t.values) {
      EXPECT_GE(v, c.lo - 1e-9 * t.step);
      EXPECT_LE(v, c.hi + 1e-9 * t.step);
      EXPECT_NEAR(std::remainder(v, t.step), 0.0, 1e-9 * t.step);
    }
  }
  const plot::Ticks t = plot::nice_ticks(0, 1000, 5);
  EXPECT_EQ(t.values, (std::vector<double>{0, 200, 400, 600, 800, 1000}));
  EXPECT_EQ(plot::tick_label(0.30000000000000004, 1), "0.3");
  EXPECT_EQ(plot::tick_label(-0.0, 0), "0");
}

TEST(ReportsPlot, NiceRangeWidensToTickMultiples) {
  double lo = 8452.3, hi = 9671;
  plot::nice_range(lo, hi, 6);
  EXPECT_LE(lo, 8452.3);
  EXPECT_GE(hi, 9671);
  EXPECT_EQ(lo, 8400);
  EXPECT_EQ(hi, 9800);
  double a = 5, b = 5;  // a constant curve still gets a range
  plot::nice_range(a, b, 6);
  EXPECT_LT(a, 5);
  EXPECT_GT(b, 5);
}

TEST(ReportsPlot, StylesDifferInColourDashAndMarker) {
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = i + 1; j < 6; ++j) {
      const auto a = plot::series_style(i), b = plot::series_style(j);
      EXPECT_NE(a.colour, b.colour);
      EXPECT_NE(a.dash, b.dash);
      EXPECT_NE(a.marker, b.marker);
    }
}

TEST(ReportsPlot, LineChartTicksDoNotOverlapAndLabelsAreEscaped) {
  plot::LineChart chart;
  chart.title = "a <b> & c";
  chart.x_label = "Generation";
  chart.y_label = "Fitness";
  plot::Series s;
  s.label = "x&y";
  for (int g = 0; g <= 1000; ++g) {
    s.x.push_back(g);
    s.y.push_back(8000 + g * 1.5);
  }
  chart.series.push_back(s);
  const std::string svg = plot::line_chart_svg(chart);
  EXPECT_NE(svg.find("a &lt;b&gt; &amp; c"), std::string::npos);
  EXPECT_NE(svg.find("data-label=\"x&amp;y\""), std::string::npos);
  const auto xt = mightysim::test::svg_elements(svg, "line", "xtick");
  ASSERT_GE(xt.size(), 3u);
  for (std::size_t i = 1; i < xt.size(); ++i) {
    const double gap = std::stod(xt[i].at("x1")) - std::stod(xt[i - 1].at("x1"));
    const double label_w = plot::text_width(xt[i].at("data-value"), 12);
    EXPECT_GT(gap, label_w + 4) << "tick labels would overlap";
  }
  const auto yt = mightysim::test::svg_elements(svg, "line", "ytick");
  ASSERT_GE(yt.size(), 3u);
  for (std::size_t i = 1; i < yt.size(); ++i)
    EXPECT_GT(std::stod(yt[i - 1].at("y1")) - std::stod(yt[i].at("y1")), 12 * 1.5);
}
