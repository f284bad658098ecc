#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "mightysim/core/error.hpp"
#include "mightysim/reports/plot.hpp"
#include "mightysim/reports/report.hpp"
#include "mightysim/results/reader.hpp"
#include "mightysim/stats/compare.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/two_sample.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
namespace st = mightysim::stats;
using mightysim::reports::ReportOptions;
using mightysim::reports::write_report;
using namespace mightysim::test;

namespace {

const fs::path kSmall = fs::path(MIGHTYSIM_TEST_DATA) / "results-small";

ReportOptions quiet() {
  ReportOptions o;
  o.print_warnings = false;
  return o;
}

double num(const std::string& s) {
  return std::stod(s);
}

void expect_close(double expected, const std::string& actual, const std::string& what) {
  ASSERT_FALSE(actual.empty()) << what;
  const double a = num(actual);
  EXPECT_NEAR(a, expected, 1e-12 * std::max(1.0, std::fabs(expected))) << what;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// The trial files read here without the results reader: final fitness per run and the gbest
// curve per run, per condition in manifest order.
struct Direct {
  std::vector<std::string> names;
  std::vector<std::vector<double>> finals;
  std::vector<std::vector<std::vector<double>>> curves;  // condition, run, generation
};

Direct read_direct(const fs::path& dir) {
  Direct d;
  const auto m = nlohmann::json::parse(read_text(dir / "manifest.json"));
  for (const auto& c : m["conditions"]) d.names.push_back(c["name"].get<std::string>());
  d.finals.resize(d.names.size());
  d.curves.resize(d.names.size());
  for (std::size_t i = 0; i < d.names.size(); ++i) {
    for (int k = 0; k < m["study"]["runs"].get<int>(); ++k) {
      const fs::path t = dir / "trials" / d.names[i] / fmt::format("run{}", k);
      d.finals[i].push_back(
          nlohmann::json::parse(read_text(t / "summary.json"))["fitness"].get<double>());
      const CsvFile g = read_csv(t / "generations.csv");
      std::vector<double> curve;
      for (const auto& row : g.rows) curve.push_back(num(row[g.column("gbest_fitness")]));
      d.curves[i].push_back(curve);
    }
  }
  return d;
}

std::vector<double> mean_curve(const std::vector<std::vector<double>>& runs) {
  std::vector<double> out(runs[0].size(), 0.0);
  for (std::size_t g = 0; g < out.size(); ++g) {
    std::vector<double> col;
    for (const auto& r : runs) col.push_back(r[g]);
    out[g] = st::mean(col);
  }
  return out;
}

// Everything a report must agree with: Table 1, the paper tables and the run-level tests,
// recomputed with the statistics module from the trial files themselves.
void check_against_stats(const fs::path& results, const fs::path& report, double alpha = 0.05) {
  const Direct d = read_direct(results);
  const std::size_t k = d.names.size();

  const CsvFile t1 = read_csv(report / "table1_best_fitness.csv");
  ASSERT_EQ(t1.rows.size(), k);
  for (std::size_t i = 0; i < k; ++i) {
    const auto& row = t1.rows[i];
    EXPECT_EQ(row[t1.column("condition")], d.names[i]);
    expect_close(*std::max_element(d.finals[i].begin(), d.finals[i].end()),
                 row[t1.column("best_fitness")], "best");
    const st::Descriptive desc = st::describe(d.finals[i]);
    expect_close(desc.mean, row[t1.column("mean_fitness")], "mean");
    expect_close(desc.sd, row[t1.column("sd_fitness")], "sd");
    expect_close(desc.median, row[t1.column("median_fitness")], "median");
  }

  // The curves CSV: mean per generation across runs.
  const CsvFile cu = read_csv(report / "curves.csv");
  std::size_t row_i = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const auto mc = mean_curve(d.curves[i]);
    for (std::size_t g = 0; g < mc.size(); ++g, ++row_i) {
      ASSERT_LT(row_i, cu.rows.size());
      EXPECT_EQ(cu.rows[row_i][cu.column("condition")], d.names[i]);
      EXPECT_EQ(cu.rows[row_i][cu.column("generation")], std::to_string(g));
      EXPECT_NEAR(num(cu.rows[row_i][cu.column("mean")]), mc[g], 1e-9 * std::fabs(mc[g]));
      EXPECT_EQ(cu.rows[row_i][cu.column("n")], std::to_string(d.curves[i].size()));
    }
  }
  EXPECT_EQ(row_i, cu.rows.size());

  // Tables 2..: the ToolPak F-test and the chosen t-test on the mean curves.
  std::size_t table = 2;
  for (std::size_t a = 0; a < k; ++a) {
    for (std::size_t b = a + 1; b < k; ++b, ++table) {
      const fs::path file =
          report / fmt::format("table{}_{}_vs_{}.csv", table, d.names[a], d.names[b]);
      ASSERT_TRUE(fs::exists(file)) << file;
      const CsvFile t = read_csv(file);
      std::map<std::string, std::vector<std::string>> rows;
      for (const auto& r : t.rows) rows[r[0] + "|" + r[1]] = r;
      const auto sa = st::summarize(mean_curve(d.curves[a])),
                 sb = st::summarize(mean_curve(d.curves[b]));
      const auto f = st::f_test(sa, sb, alpha);
      const auto pooled = st::pooled_t_test(sa, sb, 0, alpha);
      const auto welch = st::welch_t_test(sa, sb, 0, alpha);
      const auto choice =
          st::choose_t_test(f, pooled, welch, sa, sb, alpha, st::VarianceTest::OneTail);
      const std::string F = "F-Test Two-Sample for Variances|";
      expect_close(sa.variance, rows.at(F + "Variance")[2], "variance A");
      expect_close(sb.variance, rows.at(F + "Variance")[3], "variance B");
      expect_close(*f.f, rows.at(F + "F")[2], "F");
      const std::string tail = *f.tail == st::Tail::Lower ? "P(F<=f) one-tail" : "P(F>=f) one-tail";
      expect_close(*f.p_one_tail, rows.at(F + tail)[2], "p F");
      expect_close(*f.f_critical_one_tail, rows.at(F + "F Critical one-tail")[2], "F crit");
      const bool w = choice.chosen == st::TTestKind::Welch;
      const std::string T = std::string(w ? "t-Test: Two-Sample Assuming Unequal Variances"
                                          : "t-Test: Two-Sample Assuming Equal Variances") +
                            "|";
      ASSERT_TRUE(rows.count(T + "t Stat")) << "the chosen test's table is missing in " << file;
      expect_close(w ? *welch.t : *pooled.t, rows.at(T + "t Stat")[2], "t");
      expect_close(w ? *welch.df_rounded : pooled.df, rows.at(T + "df")[2], "df");
      expect_close(w ? *welch.p_two_tail : *pooled.p_two_tail, rows.at(T + "P(T<=t) two-tail")[2],
                   "p t");
      EXPECT_EQ(rows.at(T + "Decision")[2], (w ? *welch.p_two_tail : *pooled.p_two_tail) < alpha
                                                ? "Means differ"
                                                : "No Difference");
    }
  }

  // Run level: compare_groups on the final fitness per run.
  const auto g = st::compare_groups(d.finals);
  const CsvFile p = read_csv(report / "run_level_pairs.csv");
  ASSERT_EQ(p.rows.size(), k * (k - 1) / 2);
  for (std::size_t i = 0; i < g.pairs.size(); ++i) {
    const auto& pr = g.pairs[i];
    const auto& row = p.rows[i];
    EXPECT_EQ(row[p.column("first")], d.names[pr.first]);
    EXPECT_EQ(row[p.column("second")], d.names[pr.second]);
    if (pr.welch.t) expect_close(*pr.welch.t, row[p.column("welch_t")], "welch t");
    if (pr.welch.p_two_tail_unrounded)
      expect_close(*pr.welch.p_two_tail_unrounded, row[p.column("welch_p")], "welch p");
    if (pr.p_welch_holm) expect_close(*pr.p_welch_holm, row[p.column("welch_p_holm")], "holm");
    expect_close(pr.mann_whitney.u, row[p.column("mann_whitney_u")], "U");
    if (pr.p_mann_whitney_holm)
      expect_close(*pr.p_mann_whitney_holm, row[p.column("mann_whitney_p_holm")], "MW holm");
    if (pr.hedges_g) expect_close(*pr.hedges_g, row[p.column("hedges_g")], "g");
    expect_close(pr.a12, row[p.column("a12")], "A12");
    EXPECT_EQ(row[p.column("a12_magnitude")], st::to_string(pr.a12_magnitude));
  }
  const CsvFile kw = read_csv(report / "run_level_kruskal_wallis.csv");
  ASSERT_GE(kw.rows.size(), 1u);
  expect_close(*g.kruskal_wallis.h, kw.rows[0][kw.column("statistic")], "H");
  expect_close(*g.kruskal_wallis.p, kw.rows[0][kw.column("p")], "KW p");
}

// Maps each curve of Figure 8 back to data through the axis ticks and compares it with the
// curves CSV.
void check_figure8_against_csv(const fs::path& report) {
  const std::string svg = read_text(report / "figure8_average_fitness.svg");
  const auto xt = svg_elements(svg, "line", "xtick"), yt = svg_elements(svg, "line", "ytick");
  ASSERT_GE(xt.size(), 2u);
  ASSERT_GE(yt.size(), 2u);
  // Pixel = a + b * value, from the first and last tick of each axis.
  const double xv0 = num(xt.front().at("data-value")), xv1 = num(xt.back().at("data-value"));
  const double xp0 = num(xt.front().at("x1")), xp1 = num(xt.back().at("x1"));
  const double yv0 = num(yt.front().at("data-value")), yv1 = num(yt.back().at("data-value"));
  const double yp0 = num(yt.front().at("y1")), yp1 = num(yt.back().at("y1"));
  const double bx = (xp1 - xp0) / (xv1 - xv0), by = (yp1 - yp0) / (yv1 - yv0);
  ASSERT_GT(bx, 0);
  ASSERT_LT(by, 0);  // SVG y grows downwards
  // Every tick lies on the same line (the transform is affine).
  for (const auto& t : yt)
    EXPECT_NEAR(num(t.at("y1")), yp0 + by * (num(t.at("data-value")) - yv0), 2e-3);

  const CsvFile cu = read_csv(report / "curves.csv");
  std::map<std::string, std::vector<std::pair<double, double>>> csv;
  for (const auto& r : cu.rows) csv[r[cu.column("condition")]].emplace_back(num(r[1]), num(r[2]));
  const auto lines = svg_elements(svg, "polyline", "series");
  ASSERT_EQ(lines.size(), csv.size());
  for (const auto& l : lines) {
    const std::string label = l.at("data-label");
    const std::string cond = label.substr(0, label.find(" (n ="));
    ASSERT_TRUE(csv.count(cond)) << label;
    const auto& expected = csv[cond];
    std::istringstream pts(l.at("points"));
    std::string pt;
    std::size_t i = 0;
    for (; pts >> pt; ++i) {
      ASSERT_LT(i, expected.size());
      const auto comma = pt.find(',');
      const double gx = xv0 + (num(pt.substr(0, comma)) - xp0) / bx;
      const double gy = yv0 + (num(pt.substr(comma + 1)) - yp0) / by;
      // Coordinates are written to 1/1000 px.
      EXPECT_NEAR(gx, expected[i].first, 1e-3 / bx + 1e-9);
      EXPECT_NEAR(gy, expected[i].second, 1e-3 / -by + 1e-9 * std::fabs(gy))
          << cond << " generation " << i;
    }
    EXPECT_EQ(i, expected.size());
  }
}

// A panel of a world figure as drawn: its data attributes and the cells inside its element.
struct DrawnPanel {
  std::string condition;
  int run = -1;  // -1: no data-run (no trial)
  std::size_t cells = 0;
  std::set<std::pair<std::string, std::string>> cell_corners;  // distinct (x, y) of the cells
  std::size_t axis_titles = 0;
};

std::vector<DrawnPanel> drawn_panels(const std::string& svg) {
  std::vector<DrawnPanel> out;
  const std::string open = "<g class=\"panel\"";
  for (auto at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const auto tag_end = svg.find('>', at);
    const std::string tag = svg.substr(at, tag_end - at);
    DrawnPanel p;
    std::smatch m;
    if (std::regex_search(tag, m, std::regex("data-condition=\"([^\"]*)\""))) p.condition = m[1];
    if (std::regex_search(tag, m, std::regex("data-run=\"([0-9]+)\""))) p.run = std::stoi(m[1]);
    // The element ends at the </g> that closes it (it holds a <g> of its own).
    int depth = 1;
    std::size_t pos = tag_end + 1;
    while (depth > 0) {
      const auto next_open = svg.find("<g ", pos), next_close = svg.find("</g>", pos);
      if (next_close == std::string::npos) throw std::runtime_error("unclosed panel");
      if (next_open < next_close) {
        ++depth;
        pos = next_open + 3;
      } else {
        --depth;
        pos = next_close + 4;
      }
    }
    const std::string body = svg.substr(tag_end, pos - tag_end);
    for (const auto& cell : svg_elements(body, "rect", "cell")) {
      ++p.cells;
      p.cell_corners.emplace(cell.at("x"), cell.at("y"));
    }
    p.axis_titles = count(body, "class=\"axis-title\"");
    out.push_back(std::move(p));
  }
  return out;
}

nlohmann::json trial_summary(const fs::path& results, const std::string& condition, int run) {
  return nlohmann::json::parse(
      read_text(results / "trials" / condition / fmt::format("run{}", run) / "summary.json"));
}

// Every panel of both Figure 7 files shades as many distinct cells as its trial's summary.json
// counts for the clean replay (read here, not through the results reader); the figure's cells
// come from best_cells.tsv, a different file.
void check_figure7_cells(const fs::path& results, const fs::path& report) {
  const auto m = nlohmann::json::parse(read_text(results / "manifest.json"));
  const std::size_t conditions = m["conditions"].size();
  const std::size_t runs = m["study"]["runs"].get<std::size_t>();
  for (const auto& [file, panels] : std::vector<std::pair<std::string, std::size_t>>{
           {"figure7_best_paths.svg", conditions},
           {"figure7_all_runs.svg", conditions * std::min<std::size_t>(runs, 30)}}) {
    const auto drawn = drawn_panels(read_text(report / file));
    ASSERT_EQ(drawn.size(), panels) << file;
    std::size_t total = 0;
    for (const auto& p : drawn) {
      ASSERT_GE(p.run, 0) << file << " " << p.condition;
      const auto summary = trial_summary(results, p.condition, p.run);
      EXPECT_EQ(p.cells, summary["replayed"]["cells"].get<std::size_t>())
          << file << ": " << p.condition << " run " << p.run;
      EXPECT_EQ(p.cell_corners.size(), p.cells) << file << ": a cell drawn twice";
      EXPECT_EQ(p.axis_titles, 2u) << file << ": " << p.condition << " run " << p.run;
      total += p.cells;
    }
    EXPECT_GT(total, 0u) << file;
  }
}

// replay.csv against every trial's summary.json, read here: one row per trial in manifest
// order, difference = replayed - recorded. Returns the differences per condition.
std::map<std::string, std::vector<double>> check_replay_csv(const fs::path& results,
                                                            const fs::path& report) {
  const auto m = nlohmann::json::parse(read_text(results / "manifest.json"));
  const CsvFile csv = read_csv(report / "replay.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"condition", "run", "recorded_fitness",
                                                  "replayed_fitness", "difference"}));
  std::map<std::string, std::vector<double>> out;
  std::size_t row = 0;
  for (const auto& c : m["conditions"]) {
    const std::string name = c["name"].get<std::string>();
    for (int k = 0; k < m["study"]["runs"].get<int>(); ++k, ++row) {
      if (row >= csv.rows.size()) {
        ADD_FAILURE() << "replay.csv has " << csv.rows.size() << " rows";
        return out;
      }
      const auto& r = csv.rows[row];
      const auto s = trial_summary(results, name, k);
      const double recorded = s["fitness"].get<double>();
      const double replayed = s["replayed"]["fitness"].get<double>();
      EXPECT_EQ(r[0], name);
      EXPECT_EQ(r[1], std::to_string(k));
      EXPECT_EQ(num(r[2]), recorded) << name << " run " << k;
      EXPECT_EQ(num(r[3]), replayed) << name << " run " << k;
      EXPECT_EQ(num(r[4]), replayed - recorded) << name << " run " << k;
      out[name].push_back(replayed - recorded);
    }
  }
  EXPECT_EQ(row, csv.rows.size());
  return out;
}

// rsvg-convert must render each figure; the PNG must have ink, unlike a blank render.
void check_rendering(const fs::path& report) {
  TempDir tmp;
  const fs::path blank_svg = tmp.path() / "blank.svg", blank_png = tmp.path() / "blank.png";
  write_text(
      blank_svg,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"300\"><rect width=\"400\" "
      "height=\"300\" fill=\"#ffffff\"/></svg>\n");
  const auto b =
      run_shell(fmt::format("rsvg-convert '{}' -o '{}'", blank_svg.string(), blank_png.string()));
  ASSERT_EQ(b.status, 0) << "rsvg-convert (Debian librsvg2-bin) is needed: " << b.err;
  EXPECT_EQ(png_ink_pixels(blank_png), 0u);
  for (const char* name :
       {"figure8_average_fitness.svg", "figure7_best_paths.svg", "figure7_all_runs.svg"}) {
    const fs::path png = tmp.path() / (std::string(name) + ".png");
    const auto r =
        run_shell(fmt::format("rsvg-convert '{}' -o '{}'", (report / name).string(), png.string()));
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << name << ": " << r.err;
    std::size_t total = 0;
    const std::size_t ink = png_ink_pixels(png, &total);
    EXPECT_GT(total, 300u * 300u) << name;
    EXPECT_GT(ink, total / 50) << name << " renders (nearly) blank";
    EXPECT_LT(ink, total * 9 / 10) << name << " renders (nearly) solid";
  }
}

std::map<std::string, std::string> report_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    out[e.path().filename().string()] = read_text(e.path());
  return out;
}

}  // namespace

// ---- a real small study -----------------------------------------------------------------------

// A study run once for all tests of the fixture Derived (its SetUpTestSuite writes results()).
template <class Derived>
class SharedStudy : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path results() { return dir_->path() / "res"; }
  static fs::path report() { return dir_->path() / "res" / "report"; }
  static inline TempDir* dir_ = nullptr;
};

class RealStudy : public SharedStudy<RealStudy> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const fs::path ini = dir_->path() / "tiny.ini";
    write_text(ini,
               "[study]\nname = tiny\nruns = 4\nseed = 3\ncondition = ff: network.delay=0\n"
               "condition = td1: network.delay=1\ncondition = td2: network.delay=2\n"
               "[pso]\nparticles = 4\ngenerations = 12\n[fitness]\ncoverage_steps = "
               "200\ncharge_steps = 200\n");
    const auto r =
        run_mightysim({"study", "--config", ini.string(), "--out", (dir_->path() / "res").string(),
                       "--threads", "2", "--quiet", "--no-report"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto rep = run_mightysim({"report", (dir_->path() / "res").string()});
    ASSERT_EQ(rep.status, 0) << rep.err;
    ASSERT_TRUE(rep.err.empty()) << rep.err;
  }
};

TEST_F(RealStudy, WritesEveryFile) {
  for (const char* f :
       {"report.md", "study.csv", "conditions.csv", "table1_best_fitness.csv", "final_fitness.csv",
        "curves.csv", "figure8_average_fitness.svg", "table2_ff_vs_td1.csv", "table3_ff_vs_td2.csv",
        "table4_td1_vs_td2.csv", "series_autocorrelation.csv", "run_level_pairs.csv",
        "run_level_kruskal_wallis.csv", "figure7_best_paths.svg", "figure7_all_runs.svg",
        "convergence.csv", "replay.csv", "viewer.html"})
    EXPECT_TRUE(fs::exists(report() / f)) << f;
  for (const auto& e : fs::directory_iterator(report())) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST_F(RealStudy, SectionsComeInTheIssuesOrder) {
  const std::string md = read_text(report() / "report.md");
  const std::vector<std::string> order = {"# Study report: tiny",   "## 1. Study",
                                          "## 2. Table 1",          "## 3. Figure 8",
                                          "## 4. Tables 2-4",       "### Table 2: ff vs td1",
                                          "### Table 3: ff vs td2", "### Table 4: td1 vs td2",
                                          "lag-1 autocorrelation",  "## 5. Run-level comparison",
                                          "**Verdict.**",           "## 6. Figure 7",
                                          "## 7. Convergence"};
  std::size_t pos = 0;
  for (const auto& s : order) {
    const auto p = md.find(s, pos);
    ASSERT_NE(p, std::string::npos) << "missing or out of order: " << s;
    pos = p;
  }
  EXPECT_NE(md.find("network.delay"), std::string::npos);  // what differs between the conditions
  EXPECT_NE(md.find("| Study seed | 3 |"), std::string::npos);
  EXPECT_NE(md.find("w = 0.8, c1 = 2, c2 = 2"), std::string::npos);
  EXPECT_EQ(md.find("Incomplete results"), std::string::npos);
}

TEST_F(RealStudy, TablesAgreeWithTheStatisticsModule) {
  check_against_stats(results(), report());
}

TEST_F(RealStudy, Figure8CurvesMatchTheCurvesCsv) {
  check_figure8_against_csv(report());
}

TEST_F(RealStudy, FiguresRenderWithRsvgConvert) {
  check_rendering(report());
}

TEST_F(RealStudy, Figure7DrawsEachConditionsBestPathInBothPhases) {
  const std::string svg = read_text(report() / "figure7_best_paths.svg");
  EXPECT_EQ(svg_elements(svg, "g", "panel").size(), 3u);
  EXPECT_EQ(svg_elements(svg, "polyline", "path-coverage").size(), 3u);
  EXPECT_EQ(svg_elements(svg, "rect", "charger").size(), 3u);
  EXPECT_EQ(svg_elements(svg, "rect", "obstacle").size(), 6u);
  // The best trial of each condition is the one with the highest final fitness.
  const CsvFile t1 = read_csv(report() / "table1_best_fitness.csv");
  for (const auto& row : t1.rows)
    EXPECT_NE(svg.find(fmt::format("run {}: fitness {}", row[t1.column("best_run")],
                                   row[t1.column("best_fitness")])),
              std::string::npos)
        << row[0];
}

TEST_F(RealStudy, Figure7ShadesTheCellsTheReplayCounted) {
  check_figure7_cells(results(), report());
}

// The default profile starts every evaluation clean: the replay is the recorded result exactly.
TEST_F(RealStudy, RecordedAndReplayedAgreeExactlyUnderTheCleanProfile) {
  const auto differences = check_replay_csv(results(), report());
  ASSERT_EQ(differences.size(), 3u);
  for (const auto& [name, d] : differences) {
    ASSERT_EQ(d.size(), 4u) << name;
    for (double x : d) EXPECT_EQ(x, 0.0) << name;
  }
  const CsvFile csv = read_csv(report() / "replay.csv");
  for (const auto& r : csv.rows) {
    EXPECT_EQ(r[2], r[3]);
    EXPECT_EQ(r[4], "0");
  }
  const std::string md = read_text(report() / "report.md");
  EXPECT_NE(md.find("Over the study, 0 of 12 runs change by more than 1 %."), std::string::npos);
  EXPECT_NE(md.find("so the two must agree exactly"), std::string::npos);
}

// The listing carries state between evaluations (fitness.state = carried): a recorded best may
// replay otherwise from a clean state, and the report says by how much.
class ListingStudy : public SharedStudy<ListingStudy> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const fs::path ini =
        fs::path(MIGHTYSIM_TEST_DATA).parent_path().parent_path() / "configs" / "listing.ini";
    const auto r = run_mightysim({"study", "--config", ini.string(), "--out", results().string(),
                                  "--study.runs", "3", "--pso.generations", "10", "--pso.particles",
                                  "5", "--fitness.coverage_steps", "300", "--fitness.charge_steps",
                                  "300", "--threads", "2", "--quiet", "--no-report"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto rep = run_mightysim({"report", results().string()});
    ASSERT_EQ(rep.status, 0) << rep.err;
  }
};

TEST_F(ListingStudy, ReplayCsvAndSectionGiveTheDifferencesOfTheSummaries) {
  const auto differences = check_replay_csv(results(), report());
  const std::string md = read_text(report() / "report.md");
  std::size_t runs = 0, changed = 0, nonzero = 0;
  for (const auto& [name, d] : differences) {
    // The section's row: the mean difference, and the runs changed by more than 1 %.
    std::size_t c = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      const double recorded = trial_summary(results(), name, static_cast<int>(k))["fitness"];
      if (std::fabs(d[k]) > 0.01 * std::fabs(recorded)) ++c;
      if (d[k] != 0) ++nonzero;
    }
    std::string mean = fmt::format("{:.3f}", st::mean(d));
    if (mean == "-0.000") mean = "0.000";
    EXPECT_NE(md.find(fmt::format(" {} | {} of {} |", mean, c, d.size())), std::string::npos)
        << name << ": mean difference " << mean << ", " << c << " changed";
    runs += d.size();
    changed += c;
  }
  EXPECT_GT(nonzero, 0u) << "no run of the carried-state study replays otherwise";
  EXPECT_NE(
      md.find(fmt::format("Over the study, {} of {} runs change by more than 1 %.", changed, runs)),
      std::string::npos);
  EXPECT_NE(md.find("This study carries state"), std::string::npos);
}

TEST_F(ListingStudy, Figure7ShadesTheReplaysCellsAndGivesBothFitnesses) {
  check_figure7_cells(results(), report());
  // Each condition's best run (highest recorded fitness): its panel and the caption give the
  // recorded fitness and the clean replay's.
  const std::string svg = read_text(report() / "figure7_best_paths.svg");
  const std::string md = read_text(report() / "report.md");
  const CsvFile t1 = read_csv(report() / "table1_best_fitness.csv");
  for (const auto& row : t1.rows) {
    const std::string& name = row[t1.column("condition")];
    const int run = std::stoi(row[t1.column("best_run")]);
    const auto s = trial_summary(results(), name, run);
    const std::string both = fmt::format("recorded {}, clean replay {}", s["fitness"].get<double>(),
                                         s["replayed"]["fitness"].get<double>());
    EXPECT_NE(svg.find(fmt::format("run {}: {} ({} cells)", run, both,
                                   s["replayed"]["cells"].get<int>())),
              std::string::npos)
        << both;
    EXPECT_NE(md.find(fmt::format("{} run {}: {}", name, run, both)), std::string::npos) << both;
  }
}

TEST_F(ListingStudy, FiguresRenderWithRsvgConvert) {
  check_rendering(report());
}

TEST_F(RealStudy, RerunningGivesIdenticalFiles) {
  TempDir again;
  write_text(again.path() / "table9_x_vs_y.csv", "stale pair table of an earlier report\n");
  write_report(results(), again.path(), quiet());
  EXPECT_FALSE(fs::exists(again.path() / "table9_x_vs_y.csv"));
  const auto a = report_files(report()), b = report_files(again.path());
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) EXPECT_EQ(text, b.at(name)) << name;
}

TEST(ReportShards, ShardedAndUnshardedStudiesDifferOnlyInProvenance) {
  TempDir tmp;
  const fs::path ini = tmp.path() / "s.ini";
  write_text(ini,
             "[study]\nname = sh\nruns = 3\nseed = 9\ncondition = a: network.delay=0\ncondition = "
             "b: network.delay=1\n"
             "[pso]\nparticles = 3\ngenerations = 6\n[fitness]\ncoverage_steps = 120\ncharge_steps "
             "= 120\n");
  const auto p = [&](const char* n) { return (tmp.path() / n).string(); };
  ASSERT_EQ(run_mightysim(
                {"study", "--config", ini.string(), "--out", p("one"), "--quiet", "--no-report"})
                .status,
            0);
  for (const char* shard : {"1/2", "2/2"}) {
    const auto r =
        run_mightysim({"study", "--config", ini.string(), "--out", p(shard[0] == '1' ? "s1" : "s2"),
                       "--shard", shard, "--quiet", "--no-report"});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const auto m = run_mightysim({"merge", p("s1"), p("s2"), "--out", p("merged")});
  ASSERT_EQ(m.status, 0) << m.err;
  write_report(p("one"), p("rep1"), quiet());
  write_report(p("merged"), p("rep2"), quiet());
  const auto a = report_files(p("rep1")), b = report_files(p("rep2"));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) {
    if (name == "report.md") {
      EXPECT_EQ(without_provenance(text), without_provenance(b.at(name)));
      EXPECT_NE(text.find(mightysim::reports::kProvenanceBegin), std::string::npos);
    } else {
      EXPECT_EQ(text, b.at(name)) << name;
    }
  }
}

// ---- the fixed folder (golden) ----------------------------------------------------------------

// Two fixed folders: results-small (results format 1, the text's profile) and results-format2
// (format 2, a real tiny study under the listing's carried state: recorded and replayed differ).
class ReportGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(ReportGolden, FixedResultsFolderGivesTheCheckedReport) {
  TempDir tmp;
  const fs::path folder = fs::path(MIGHTYSIM_TEST_DATA) / GetParam();
  write_report(folder, tmp.path(), quiet());
  const fs::path expected = folder / "expected-report";
  std::set<std::string> golden;
  for (const auto& e : fs::directory_iterator(expected)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".md" && e.path().extension() != ".csv") continue;
    if (name == "README.md") continue;
    golden.insert(name);
    ASSERT_TRUE(fs::exists(tmp.path() / name)) << name;
    const std::string diff = compare_texts(read_text(e.path()), read_text(tmp.path() / name));
    EXPECT_TRUE(diff.empty()) << name << ": " << diff;
  }
  EXPECT_GE(golden.size(), 13u);
  check_against_stats(folder, tmp.path());
  check_figure8_against_csv(tmp.path());
  check_rendering(tmp.path());
  if (fs::exists(folder / "trials" / "ff" / "run0" / "best_cells.tsv")) {
    EXPECT_TRUE(golden.count("replay.csv"));
    check_replay_csv(folder, tmp.path());
    check_figure7_cells(folder, tmp.path());
  } else {
    EXPECT_FALSE(fs::exists(tmp.path() / "replay.csv"));  // format 1: no replay recorded
  }
}

INSTANTIATE_TEST_SUITE_P(Reports, ReportGolden,
                         ::testing::Values("results-small", "results-format2"),
                         [](const auto& info) {
                           return info.param == "results-small" ? std::string("Format1")
                                                                : std::string("Format2");
                         });

// ---- generality: 2, 3 and 4 conditions, 1 run -------------------------------------------------

class PairwiseTables : public ::testing::TestWithParam<int> {};

TEST_P(PairwiseTables, KConditionsGiveKChooseTwoTables) {
  const int k = GetParam();
  TempDir tmp;
  FakeStudy fs_;
  fs_.conditions.clear();
  for (int i = 0; i < k; ++i)
    fs_.conditions.push_back(std::string(1, static_cast<char>('a' + i)) + "cond");
  fs_.runs = 6;
  fs_.drift = 3;
  write_fake_study(tmp.path() / "res", fs_);
  const auto outcome = write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  EXPECT_EQ(outcome.trials_complete, static_cast<std::size_t>(k * 6));
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  const std::size_t pairs = static_cast<std::size_t>(k * (k - 1) / 2);
  EXPECT_EQ(count(md, "### Table "), pairs);
  EXPECT_NE(md.find(fmt::format("## 4. Tables 2-{}:", 1 + pairs)), std::string::npos);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(tmp.path() / "rep"))
    files +=
        std::regex_match(e.path().filename().string(), std::regex("table[0-9]+_.*_vs_.*\\.csv"));
  EXPECT_EQ(files, pairs);
  EXPECT_EQ(read_csv(tmp.path() / "rep" / "run_level_pairs.csv").rows.size(), pairs);
  check_against_stats(tmp.path() / "res", tmp.path() / "rep");
  check_figure8_against_csv(tmp.path() / "rep");
  const std::string svg = read_text(tmp.path() / "rep" / "figure7_best_paths.svg");
  EXPECT_EQ(svg_elements(svg, "g", "panel").size(), static_cast<std::size_t>(k));
  EXPECT_EQ(svg_elements(svg, "polyline", "series").size(), 0u);
  EXPECT_EQ(svg_elements(read_text(tmp.path() / "rep" / "figure8_average_fitness.svg"), "polyline",
                         "series")
                .size(),
            static_cast<std::size_t>(k));
}

INSTANTIATE_TEST_SUITE_P(Reports, PairwiseTables, ::testing::Values(2, 3, 4));

// The run-level section says what the runs could detect at 80 % power. 30 runs, 1 pair,
// alpha 0.05: d = 0.7356 (noncentral t; an independent quadrature,
// tests/stats/reference/power_check.py 30,0.7356219641260182,0.05, gives power 0.8000000) and
// A12 = 0.5 +- (1.959964 + 0.841621) / sqrt(6 * 30) = 0.5 +- 0.208818 (Noether, by hand).
// 3 runs and 3 pairs (the golden folder) detect no A12: delta = 0.76 > 0.5.
TEST(ReportRunLevel, StatesTheSmallestDetectableEffects) {
  TempDir tmp;
  FakeStudy f;
  f.runs = 30;
  f.generations = 5;
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_NE(md.find("**Power.** With 30 runs per condition and 1 pair(s), each pair tested at "
                    "alpha / 1 = 0.05 "),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Cohen's |d| >= 0.736 (Welch t-test"), std::string::npos) << md;
  EXPECT_NE(md.find("A12 >= 0.709 or A12 <= 0.291 (Mann-Whitney U"), std::string::npos) << md;
  const std::string golden = read_text(kSmall / "expected-report" / "report.md");
  EXPECT_NE(golden.find("detects no A12 at all with so few runs"), std::string::npos);
}

TEST(ReportGenerality, FourConditionsRender) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"ff", "td1", "td2", "td3"};
  f.drift = 2;
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  check_rendering(tmp.path() / "rep");
}

TEST(ReportGenerality, OneRunStillRendersAndSaysWhatNeedsMoreRuns) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"ff", "td1", "td2"};
  f.runs = 1;
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_NE(md.find("**Not possible with these results:**"), std::string::npos);
  EXPECT_NE(md.find("need at least 2 complete runs"), std::string::npos);
  EXPECT_NE(md.find("### Table 4: td1 vs td2"), std::string::npos);  // curves of one run each
  EXPECT_EQ(read_csv(tmp.path() / "rep" / "run_level_pairs.csv").rows.size(), 0u);
  const CsvFile cu = read_csv(tmp.path() / "rep" / "curves.csv");
  EXPECT_EQ(cu.rows[0][cu.column("sd")], "");
  EXPECT_EQ(
      svg_elements(read_text(tmp.path() / "rep" / "figure8_average_fitness.svg"), "polygon", "band")
          .size(),
      0u);
  check_figure8_against_csv(tmp.path() / "rep");
  check_rendering(tmp.path() / "rep");
}

TEST(ReportGenerality, VerdictFollowsTheNumbers) {
  // A large drift makes the conditions differ; none makes them alike. The verdict must say so.
  TempDir tmp;
  FakeStudy differ;
  differ.conditions = {"low", "high"};
  differ.runs = 10;
  differ.drift = 40;
  write_fake_study(tmp.path() / "d", differ);
  write_report(tmp.path() / "d", tmp.path() / "rd", quiet());
  const std::string d = read_text(tmp.path() / "rd" / "report.md");
  EXPECT_NE(d.find("one pair differs significantly: low vs high"), std::string::npos) << d;
  EXPECT_NE(d.find("large: high tends to end higher than low"), std::string::npos);
  // The flat curve's variance is far below the steep one's: F < 1 and the correct rule picks
  // Welch, where the paper's inverted rule would have kept the pooled test.
  EXPECT_NE(d.find("**unequal variances** → t-Test: Two-Sample Assuming Unequal Variances"),
            std::string::npos);
  EXPECT_NE(d.find("would have chosen the equal-variances (pooled) t-test, not the one the correct "
                   "rule chose"),
            std::string::npos)
      << d;

  FakeStudy same = differ;
  same.drift = 0;
  same.conditions = {"x", "y"};
  write_fake_study(tmp.path() / "s", same);
  write_report(tmp.path() / "s", tmp.path() / "rs", quiet());
  const std::string s = read_text(tmp.path() / "rs" / "report.md");
  const CsvFile p = read_csv(tmp.path() / "rs" / "run_level_pairs.csv");
  const double holm = num(p.rows[0][p.column("welch_p_holm")]);
  if (holm >= 0.05)
    EXPECT_NE(s.find("no pair differs significantly: x vs y"), std::string::npos) << s;
  else
    EXPECT_NE(s.find("one pair differs significantly: x vs y"), std::string::npos) << s;
  EXPECT_NE(
      s.find(fmt::format("Holm-adjusted p = {}", p.rows[0][p.column("welch_p_holm")].substr(0, 4))),
      std::string::npos);
}

// ---- bad input ---------------------------------------------------------------------------------

TEST(ReportInput, MissingAndTruncatedTrialsAreNamedSkippedAndReported) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"ff", "td1"};
  f.runs = 4;
  write_fake_study(tmp.path() / "res", f);
  const fs::path t = tmp.path() / "res" / "trials";
  fs::remove(t / "ff" / "run1" / "summary.json");  // an unfinished trial
  {
    std::string g = read_text(t / "td1" / "run2" / "generations.csv");  // truncated mid-line
    write_text(t / "td1" / "run2" / "generations.csv", g.substr(0, g.size() / 2));
  }
  {
    std::string p = read_text(t / "td1" / "run3" / "best_path.tsv");
    write_text(t / "td1" / "run3" / "best_path.tsv", p.substr(0, p.size() - 7));
  }
  fs::remove_all(t / "ff" / "run3");
  const auto r = run_mightysim(
      {"report", (tmp.path() / "res").string(), "--out", (tmp.path() / "rep").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* name :
       {"ff/run1/summary.json", "td1/run2/generations.csv", "td1/run3/best_path.tsv", "ff/run3"})
    EXPECT_NE(r.err.find(name), std::string::npos) << name << " not named in: " << r.err;
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  const auto warn = md.find("**Incomplete results.** 4 of the manifest's 8 trials are complete");
  ASSERT_NE(warn, std::string::npos) << md;
  EXPECT_LT(warn, md.find("## 1. Study"));  // at the top
  EXPECT_NE(md.find("td1/run2/generations.csv"), std::string::npos);
  const CsvFile t1 = read_csv(tmp.path() / "rep" / "table1_best_fitness.csv");
  EXPECT_EQ(t1.rows[0][t1.column("runs")], "2");
  EXPECT_EQ(t1.rows[1][t1.column("runs")], "2");
  EXPECT_EQ(read_csv(tmp.path() / "rep" / "curves.csv").rows[0][6], "2");
}

TEST(ReportInput, MissingOrCorruptManifestExitsWithStatus2) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  auto r = run_mightysim({"report", (tmp.path() / "empty").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("manifest.json"), std::string::npos) << r.err;

  FakeStudy f;
  write_fake_study(tmp.path() / "bad", f);
  write_text(tmp.path() / "bad" / "manifest.json",
             "{\"format\": \"mightysim-results/1\", \"study\": ");
  r = run_mightysim({"report", (tmp.path() / "bad").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;

  r = run_mightysim({"report", (tmp.path() / "nonexistent").string()});
  EXPECT_EQ(r.status, 2);
  r = run_mightysim({"report"});
  EXPECT_EQ(r.status, 2);
  r = run_mightysim({"report", (tmp.path() / "bad").string(), "--alpha", "1.5"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THROW(write_report(tmp.path() / "empty", tmp.path() / "out", quiet()),
               mightysim::InputError);
}

TEST(ReportInput, ReaderParsesTheWorldFromCanonicalStrings) {
  const auto w = mightysim::results::parse_world({{"world.obstacle", "-1 30 40 40; 45 65 55 101"},
                                                  {"world.charger", "0 0 20 20"},
                                                  {"world.start", "10 10 0.5"},
                                                  {"world.width", "120"},
                                                  {"world.height", "80"},
                                                  {"world.cell", "4"}});
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_EQ(w.obstacles[1].x0, 45);
  EXPECT_EQ(w.obstacles[1].y1, 101);
  EXPECT_EQ(w.width, 120);
  EXPECT_EQ(w.height, 80);
  EXPECT_EQ(w.cell, 4);
  EXPECT_EQ(w.start_heading, 0.5);
  EXPECT_TRUE(mightysim::results::parse_world({{"world.obstacle", "none"}}).obstacles.empty());
  EXPECT_THROW(mightysim::results::parse_world({{"world.charger", "0 0 20"}}),
               mightysim::InputError);
}

// ---- the paper beside us, the convergence note, Figure 8's early panel and legend -------------

TEST(ReportPaper, ThePapersConditionNamesGetItsTable1AndCurveMeans) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"ff", "td1", "td2"};
  f.config = {{"fitness.coverage_target", "100"}, {"fitness.state", "carried"}};
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  // The paper's Table 1 (9671, 9677, 9676) and the means of Tables 2-4, as printed.
  const std::map<std::string, std::pair<double, double>> paper = {
      {"ff", {9671, 8602.905}}, {"td1", {9677, 8507.866}}, {"td2", {9676, 8538.431}}};
  const CsvFile t1 = read_csv(tmp.path() / "rep" / "table1_best_fitness.csv");
  const CsvFile finals = read_csv(tmp.path() / "rep" / "final_fitness.csv");
  const CsvFile curves = read_csv(tmp.path() / "rep" / "curves.csv");
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  ASSERT_EQ(t1.rows.size(), 3u);
  for (const auto& row : t1.rows) {
    const std::string& name = row[t1.column("condition")];
    EXPECT_EQ(std::stod(row[t1.column("paper_best_fitness")]), paper.at(name).first);
    double best = -1, curve_sum = 0;
    int points = 0;
    for (const auto& fr : finals.rows)
      if (fr[finals.column("condition")] == name)
        best = std::max(best, std::stod(fr[finals.column("fitness")]));
    for (const auto& cr : curves.rows)
      if (cr[curves.column("condition")] == name)
        curve_sum += std::stod(cr[curves.column("mean")]), ++points;
    const double difference = best - paper.at(name).first;  // integral: the fake's are integers
    EXPECT_NE(md.find(fmt::format("{} {}", name, difference)), std::string::npos) << name << md;
    const double curve_mean = curve_sum / points;
    EXPECT_NE(md.find(fmt::format("{} {:.3f} (paper {:.3f}, difference {:+.3f})", name, curve_mean,
                                  paper.at(name).second, curve_mean - paper.at(name).second)),
              std::string::npos)
        << name;
  }
  EXPECT_NE(md.find("| Paper best fitness |"), std::string::npos);
  EXPECT_NE(md.find("`fitness.coverage_target` = 100"), std::string::npos);
  EXPECT_NE(md.find("`fitness.state` = carried"), std::string::npos);
  EXPECT_EQ(md.find("No paper values apply"), std::string::npos);
}

TEST(ReportPaper, OtherConditionNamesSayThatNoPaperValuesApply) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"ff", "wide"};
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_EQ(md.find("Paper best fitness"), std::string::npos);
  EXPECT_NE(md.find("No paper values apply: the paper's Table 1"), std::string::npos);
  EXPECT_NE(md.find("No paper values apply: the paper's curve means"), std::string::npos);
  const CsvFile t1 = read_csv(tmp.path() / "rep" / "table1_best_fitness.csv");
  EXPECT_EQ(std::find(t1.header.begin(), t1.header.end(), "paper_best_fitness"), t1.header.end());
}

TEST(ReportConvergence, TheAllCellsSentenceOnlyUnderThatRule) {
  const std::string sentence = "under the all-cells (400-cell) rule";
  for (const auto& [target, expected] :
       std::vector<std::pair<std::string, bool>>{{"0", true}, {"400", true}, {"100", false}}) {
    TempDir tmp;
    FakeStudy f;
    f.config = {{"fitness.coverage_target", target}};
    write_fake_study(tmp.path() / "res", f);
    write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
    const std::string md = read_text(tmp.path() / "rep" / "report.md");
    EXPECT_EQ(md.find(sentence) != std::string::npos, expected) << "coverage_target " << target;
  }
}

TEST(ReportFigure8, EarlyPanelShowsTheGenerationsWhereTheCurvesStillRise) {
  TempDir tmp;
  FakeStudy f;
  f.generations = 200;
  f.improve_until = 8;  // every curve is flat after generation 8: 95 % of the gain by then
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  // 10 % of 200 generations is 20, later than generation 8: the panel shows generations 0-20.
  const std::string svg = read_text(tmp.path() / "rep" / "figure8_early_generations.svg");
  const auto lines = svg_elements(svg, "polyline", "series");
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& line : lines) {
    const std::string& points = line.at("points");
    EXPECT_EQ(std::count(points.begin(), points.end(), ','), 21) << line.at("data-label");
  }
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_NE(md.find("![Figure 8, generations 0-20](figure8_early_generations.svg)"),
            std::string::npos);

  // A study whose curves rise to the end has no early panel (nor a stale one).
  FakeStudy late;
  late.generations = 200;
  write_fake_study(tmp.path() / "late", late);
  write_report(tmp.path() / "late", tmp.path() / "rep", quiet());
  EXPECT_FALSE(fs::exists(tmp.path() / "rep" / "figure8_early_generations.svg"));
}

TEST(ReportFigure8, EachLegendEntryShowsItsOwnBandColour) {
  TempDir tmp;
  FakeStudy f;
  f.conditions = {"a", "b", "c"};
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const std::string svg = read_text(tmp.path() / "rep" / "figure8_average_fitness.svg");
  const auto bands = svg_elements(svg, "polygon", "band");
  const auto swatches = svg_elements(svg, "rect", "legend-band");
  ASSERT_EQ(bands.size(), 3u);
  ASSERT_EQ(swatches.size(), bands.size());
  for (std::size_t i = 0; i < bands.size(); ++i) {
    EXPECT_EQ(swatches[i].at("fill"), bands[i].at("fill"));
    EXPECT_EQ(swatches[i].at("fill-opacity"), bands[i].at("fill-opacity"));
  }
  // Nothing else is translucent: no shared swatch of one colour for all the bands.
  std::size_t translucent = 0;
  for (auto at = svg.find("fill-opacity"); at != std::string::npos;
       at = svg.find("fill-opacity", at + 1))
    ++translucent;
  EXPECT_EQ(translucent, bands.size() + swatches.size());
}

// The band is drawn inside [0, fitness_max]; curves.csv keeps it unclipped.
TEST(ReportFigure8, BandIsClippedToTheFeasibleRange) {
  TempDir tmp;
  FakeStudy f;
  f.fitness_max = 510;  // the fake curves start at 500-519 and rise
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const CsvFile cu = read_csv(tmp.path() / "rep" / "curves.csv");
  double csv_high = 0;
  for (const auto& r : cu.rows)
    if (!r[cu.column("ci_high")].empty())
      csv_high = std::max(csv_high, num(r[cu.column("ci_high")]));
  ASSERT_GT(csv_high, 510) << "the test needs a band above fitness_max";
  const std::string svg = read_text(tmp.path() / "rep" / "figure8_average_fitness.svg");
  const auto yt = svg_elements(svg, "line", "ytick");
  ASSERT_GE(yt.size(), 2u);
  const double yv0 = num(yt.front().at("data-value")), yv1 = num(yt.back().at("data-value"));
  const double yp0 = num(yt.front().at("y1")), yp1 = num(yt.back().at("y1"));
  const double by = (yp1 - yp0) / (yv1 - yv0);
  const auto bands = svg_elements(svg, "polygon", "band");
  ASSERT_EQ(bands.size(), 2u);
  double highest = 0;
  for (const auto& b : bands) {
    std::istringstream pts(b.at("points"));
    std::string pt;
    while (pts >> pt) {
      const double v = yv0 + (num(pt.substr(pt.find(',') + 1)) - yp0) / by;
      EXPECT_LE(v, 510 + 1e-2);
      EXPECT_GE(v, -1e-2);
      highest = std::max(highest, v);
    }
  }
  EXPECT_NEAR(highest, 510, 1e-2);
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_NE(md.find("The band is clipped to the feasible range, from 0 (no fitness is negative) "
                    "to the highest fitness the fitness function can give (`summary.json`'s "
                    "`fitness_max`: 510)"),
            std::string::npos);

  // A format 1 folder records no fitness_max: the band is drawn as computed, and the caption
  // says so.
  FakeStudy old;
  write_fake_study(tmp.path() / "old", old);
  write_report(tmp.path() / "old", tmp.path() / "rep1", quiet());
  const std::string md1 = read_text(tmp.path() / "rep1" / "report.md");
  EXPECT_NE(md1.find("The band of every condition is not clipped"), std::string::npos);
  EXPECT_EQ(md1.find("clipped to the feasible range"), std::string::npos);
}

// figure7_all_runs.svg draws at most the first 30 complete runs of a condition, and the section
// says so.
TEST(ReportFigure7, AllRunsDrawsTheFirst30RunsOfALargerStudy) {
  TempDir tmp;
  FakeStudy f;
  f.runs = 31;
  f.generations = 3;
  f.fitness_max = 10400;
  write_fake_study(tmp.path() / "res", f);
  write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  const auto panels = drawn_panels(read_text(tmp.path() / "rep" / "figure7_all_runs.svg"));
  ASSERT_EQ(panels.size(), 60u);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    EXPECT_EQ(panels[i].condition, i < 30 ? "ff" : "td1");
    EXPECT_EQ(panels[i].run, static_cast<int>(i % 30));
  }
  const std::string md = read_text(tmp.path() / "rep" / "report.md");
  EXPECT_NE(md.find("of a condition with more than 30 complete runs only the first 30 (in run "
                    "order) are drawn"),
            std::string::npos);
}
