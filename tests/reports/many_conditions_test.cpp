// A report of many conditions. The run-level matrix of a study with more than 6 pairs, from a
// real tiny sweep study of 5 conditions: the legend, the k x k layout, and cells whose
// Holm-adjusted Welch p and A12 are recomputed here from study.csv, independently of the statistics
// module (Welch's t and df by hand, the t tail from Boost.Math, Holm's step-down by hand, A12 by
// counting pairs).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <map>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>

#include "mightysim/reports/plot.hpp"
#include "mightysim/reports/report.hpp"
#include "test_support.hpp"

namespace {

using namespace mightysim::test;

const char* const kStudy = R"([study]
name = matrix
runs = 4
seed = 11
condition = ff: network.delay=0
sweep = fitness.charge_steps: 100, 104, 108, 300, 304
[pso]
particles = 4
generations = 3
[fitness]
coverage_steps = 100
)";
const std::vector<std::string> kNames = {"ff_charge_steps100", "ff_charge_steps104",
                                         "ff_charge_steps108", "ff_charge_steps300",
                                         "ff_charge_steps304"};
constexpr int kGenerations = 3;

double mean(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// Welch's two-sided p: t = (mx - my) / sqrt(vx/nx + vy/ny), Welch-Satterthwaite df.
double welch_p(const std::vector<double>& x, const std::vector<double>& y) {
  const double a = variance(x) / static_cast<double>(x.size());
  const double b = variance(y) / static_cast<double>(y.size());
  const double t = (mean(x) - mean(y)) / std::sqrt(a + b);
  const double df =
      (a + b) * (a + b) /
      (a * a / static_cast<double>(x.size() - 1) + b * b / static_cast<double>(y.size() - 1));
  return 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::fabs(t)));
}

// P(X > Y) + P(X = Y) / 2 over every pair of runs.
double a12(const std::vector<double>& x, const std::vector<double>& y) {
  double wins = 0;
  for (double u : x)
    for (double v : y) wins += u > v ? 1.0 : (u == v ? 0.5 : 0.0);
  return wins / static_cast<double>(x.size() * y.size());
}

// Holm's step-down adjustment: sorted ascending, p_(i) -> max over j <= i of (m - j + 1) p_(j),
// capped at 1.
std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size());
  double running = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(p.size() - i) * p[order[i]]));
    out[order[i]] = running;
  }
  return out;
}

std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) {
    const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

// A number printed to 2 significant digits agrees with `expected`.
void expect_two_digits(const std::string& printed, double expected, const std::string& what) {
  const double shown = std::stod(printed);
  const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(expected))) - 1);
  EXPECT_LE(std::fabs(shown - expected), 0.5 * unit * (1 + 1e-9)) << what << ": " << printed;
}

TEST(ReportRunLevelMatrix, FiveConditionsGiveALegendAndAMatrixOfHolmPAndA12) {
  TempDir tmp;
  const fs::path ini = tmp.path() / "matrix.ini", res = tmp.path() / "res";
  write_text(ini, kStudy);
  const auto run = run_mightysim(
      {"study", "--config", ini.string(), "--out", res.string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(run.status, 0) << run.err;

  // The final gbest fitness of every run, read from study.csv.
  const CsvFile study = read_csv(res / "study.csv");
  const std::size_t c_condition = study.column("condition"), c_gen = study.column("generation"),
                    c_fitness = study.column("gbest_fitness");
  std::map<std::string, std::vector<double>> finals;
  for (const auto& row : study.rows)
    if (std::stoi(row[c_gen]) == kGenerations)
      finals[row[c_condition]].push_back(std::stod(row[c_fitness]));
  ASSERT_EQ(finals.size(), kNames.size());
  std::vector<std::vector<double>> groups;
  for (const auto& name : kNames) {
    ASSERT_EQ(finals[name].size(), 4u) << name;
    groups.push_back(finals[name]);
  }

  // Every pair (i < j) in the report's order (1,2), (1,3), ..., and its adjusted p.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<double> raw;
  for (std::size_t i = 0; i < groups.size(); ++i)
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      pairs.emplace_back(i, j);
      raw.push_back(welch_p(groups[i], groups[j]));
    }
  ASSERT_EQ(pairs.size(), 10u);
  const std::vector<double> adjusted = holm(raw);

  const std::string md = read_text(res / "report" / "report.md");
  std::vector<std::string> lines;
  {
    std::stringstream in(md);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  // The legend: C1..C5 with the condition, its factor levels, runs, mean and SD.
  const auto legend = std::find(lines.begin(), lines.end(),
                                "| # | Condition | `base` | `fitness.charge_steps` | Runs | "
                                "Mean final | SD |");
  ASSERT_NE(legend, lines.end()) << md;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    const std::vector<std::string> row = cells_of(*(legend + 2 + static_cast<long>(i)));
    ASSERT_EQ(row.size(), 7u) << *(legend + 2 + static_cast<long>(i));
    EXPECT_EQ(row[0], fmt::format("C{}", i + 1));
    EXPECT_EQ(row[1], std::regex_replace(kNames[i], std::regex("_"), "\\_"));
    EXPECT_EQ(row[2], "ff");
    EXPECT_EQ(row[3], kNames[i].substr(std::string("ff_charge_steps").size()));
    EXPECT_EQ(row[4], "4");
    EXPECT_NEAR(std::stod(row[5]), mean(groups[i]), 5e-4);
    EXPECT_NEAR(std::stod(row[6]), std::sqrt(variance(groups[i])), 5e-4);
  }
  // The matrix: a header of C1..C5 and 5 rows of 5 cells, the diagonal empty.
  const auto header = std::find(lines.begin(), lines.end(), "|  | C1 | C2 | C3 | C4 | C5 |");
  ASSERT_NE(header, lines.end()) << md;
  std::vector<std::vector<std::string>> matrix;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    const std::vector<std::string> row = cells_of(*(header + 2 + static_cast<long>(i)));
    ASSERT_EQ(row.size(), 6u) << *(header + 2 + static_cast<long>(i));
    EXPECT_EQ(row[0], fmt::format("**C{}**", i + 1));
    EXPECT_EQ(row[1 + i], "");
    matrix.push_back(std::vector<std::string>(row.begin() + 1, row.end()));
  }
  EXPECT_EQ(cells_of(*(header + 2 + static_cast<long>(kNames.size()))).size(), 0u)
      << "the matrix has more than 5 rows";
  // Every cell: "p[\*] / A12" of the row against the column.
  const std::regex cell(R"(([0-9.e+-]+)(\\\*)? / ([0-9.e+-]+))");
  std::size_t significant = 0, between = 0;
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const auto [i, j] = pairs[n];
    for (const bool upper : {true, false}) {
      const std::string text = upper ? matrix[i][j] : matrix[j][i];
      const std::string where = fmt::format("cell {} {}: '{}'", upper ? i : j, upper ? j : i, text);
      std::smatch m;
      ASSERT_TRUE(std::regex_match(text, m, cell)) << where;
      expect_two_digits(m[1], adjusted[n], where + " Holm-adjusted Welch p");
      EXPECT_EQ(m[2].matched, adjusted[n] < 0.05) << where;
      const double a = upper ? a12(groups[i], groups[j]) : a12(groups[j], groups[i]);
      if (a == 0) {
        EXPECT_EQ(m[3], "0") << where;
      } else {
        expect_two_digits(m[3], a, where + " A12");
      }
    }
    significant += adjusted[n] < 0.05;
    between += a12(groups[i], groups[j]) > 0 && a12(groups[i], groups[j]) < 1;
  }
  // The study has cells of each kind: below and above alpha, and an A12 strictly inside (0, 1).
  EXPECT_GT(significant, 0u);
  EXPECT_LT(significant, pairs.size());
  EXPECT_GT(between, 0u);
  // The CSV keeps the full numbers.
  const CsvFile csv = read_csv(res / "report" / "run_level_pairs.csv");
  ASSERT_EQ(csv.rows.size(), pairs.size());
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    EXPECT_EQ(csv.rows[n][csv.column("first")], kNames[pairs[n].first]);
    EXPECT_EQ(csv.rows[n][csv.column("second")], kNames[pairs[n].second]);
    EXPECT_NEAR(std::stod(csv.rows[n][csv.column("welch_p_holm")]), adjusted[n],
                1e-9 * adjusted[n]);
    EXPECT_DOUBLE_EQ(std::stod(csv.rows[n][csv.column("a12")]),
                     a12(groups[pairs[n].first], groups[pairs[n].second]));
  }
  // The verdict counts the differing pairs.
  EXPECT_NE(md.find(fmt::format("after Holm adjustment over the 10 pairs (Welch t-test): {} of "
                                "them differ significantly",
                                significant)),
            std::string::npos)
      << md;
}

}  // namespace

namespace {

// Above 12 conditions the matrix leaves report.md for run_level_matrix.md, and the legend says
// which conditions each differs from: checked against run_level_pairs.csv's Holm-adjusted
// Welch p and A12, read back here. The folder is synthetic (13 conditions drifting apart).
TEST(ReportRunLevelMatrix, ThirteenConditionsPutTheMatrixInItsOwnFile) {
  TempDir tmp;
  FakeStudy f;
  f.conditions.clear();
  for (int i = 0; i < 13; ++i) f.conditions.push_back(fmt::format("c{}", i + 1));
  f.runs = 6;
  f.generations = 20;
  f.drift = 2;
  write_fake_study(tmp.path() / "res", f);
  mightysim::reports::ReportOptions quiet;
  quiet.print_warnings = false;
  mightysim::reports::write_report(tmp.path() / "res", tmp.path() / "rep", quiet);
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  const std::string file = read_text(tmp.path() / "rep" / "run_level_matrix.md");
  EXPECT_EQ(md.find("|  | C1 | C2 |"), std::string::npos) << "the matrix is still in report.md";
  std::string header = "|  |";
  for (int j = 1; j <= 13; ++j) header += fmt::format(" C{} |", j);
  EXPECT_NE(file.find(header + "\n"), std::string::npos) << file;
  EXPECT_NE(file.find("| **C13** |"), std::string::npos);
  EXPECT_NE(md.find("it is in `run_level_matrix.md`"), std::string::npos);
  // The paper's 78 tables and their one-line summary are in paper_tables.md; report.md counts
  // the pairs whose means differ by the paper's method, as the summary's lines say.
  const std::string paper = read_text(tmp.path() / "rep" / "paper_tables.md");
  std::size_t summary_lines = 0, differing = 0;
  {
    std::stringstream in(paper);
    for (std::string line; std::getline(in, line);)
      if (std::regex_match(line, std::regex(R"(\| [0-9]+ \| c[0-9]+ vs c[0-9]+ \|.*)"))) {
        ++summary_lines;
        differing += line.find("| **the means differ** |") != std::string::npos;
      }
  }
  EXPECT_EQ(summary_lines, 78u);
  EXPECT_EQ(md.find("| Table | Pair |"), std::string::npos);
  EXPECT_NE(md.find(fmt::format("By the paper's method {} of the 78 pairs' mean curves differ",
                                differing)),
            std::string::npos)
      << md;

  std::vector<std::set<std::string>> above(13), below(13);
  const CsvFile pairs = read_csv(tmp.path() / "rep" / "run_level_pairs.csv");
  ASSERT_EQ(pairs.rows.size(), 78u);
  std::size_t differ = 0;
  for (const auto& row : pairs.rows) {
    const int a = std::stoi(row[pairs.column("first")].substr(1)) - 1;
    const int b = std::stoi(row[pairs.column("second")].substr(1)) - 1;
    if (std::stod(row[pairs.column("welch_p_holm")]) >= 0.05) continue;
    ++differ;
    const bool first_higher = std::stod(row[pairs.column("a12")]) >= 0.5;
    const int hi = first_higher ? a : b, lo = first_higher ? b : a;
    above[hi].insert(fmt::format("C{}", lo + 1));
    below[lo].insert(fmt::format("C{}", hi + 1));
  }
  EXPECT_GT(differ, 0u);
  EXPECT_LT(differ, 78u);
  const auto listed = [](const std::string& cell) {
    std::set<std::string> out;
    if (cell == "none") return out;
    std::stringstream in(cell);
    for (std::string item; std::getline(in, item, ',');)
      out.insert(item.substr(item.find_first_not_of(' ')));
    return out;
  };
  for (int i = 0; i < 13; ++i) {
    const auto at = md.find(fmt::format("| C{} | c{} |", i + 1, i + 1));
    ASSERT_NE(at, std::string::npos) << i;
    const std::vector<std::string> row = cells_of(md.substr(at, md.find('\n', at) - at));
    ASSERT_EQ(row.size(), 7u);
    EXPECT_EQ(listed(row[5]), above[i]) << row[5];
    EXPECT_EQ(listed(row[6]), below[i]) << row[6];
  }
}

}  // namespace

namespace {

// 36 curves (configs/pso-variants.ini): every one its own colour and dash pair, and the legend
// (one entry per curve and the band's line) inside the figure, which grows to hold it.
TEST(ReportManySeries, ThirtySixCurvesHaveDistinctStylesAndALegendThatFits) {
  namespace plot = mightysim::reports::plot;
  std::set<std::pair<std::string, std::string>> styles;
  for (std::size_t i = 0; i < 36; ++i) {
    const auto st = plot::series_style(i);
    styles.insert({st.colour, st.dash});
  }
  EXPECT_EQ(styles.size(), 36u);
  plot::LineChart chart;
  chart.title = "many";
  for (int i = 0; i < 36; ++i) {
    plot::Series s;
    s.label = fmt::format("constriction_delay{}_topologyvon_neumann (n = 10)", i);
    s.x = {0, 1, 2};
    s.y = {1.0 * i, 2.0 * i, 3.0 * i};
    chart.series.push_back(s);
  }
  const std::string svg = plot::line_chart_svg(chart);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      svg, m, std::regex(R"re(<svg [^>]*width="([0-9.]+)" height="([0-9.]+)")re")));
  const double width = std::stod(m[1]), height = std::stod(m[2]);
  const auto legend = svg_elements(svg, "line", "legend");
  ASSERT_EQ(legend.size(), 36u);
  for (const auto& line : legend) {
    EXPECT_LT(std::stod(line.at("y1")) + 9, height);
    EXPECT_LE(std::stod(line.at("x2")), width);
  }
  ASSERT_EQ(svg_elements(svg, "polyline", "series").size(), 36u);
  // The plot area (the framed rectangle) keeps at least half of the default width.
  ASSERT_TRUE(std::regex_search(
      svg, m,
      std::regex(
          R"re(<rect x="[0-9.]+" y="[0-9.]+" width="([0-9.]+)" height="[0-9.]+" fill="none")re")));
  EXPECT_GE(std::stod(m[1]), 440);
}

}  // namespace
