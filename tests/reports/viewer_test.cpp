// report/viewer.html's embedded data against the trial files, read here without the results
// reader. The page in a real browser: tests/viewer (label `browser`).
#include "mightysim/reports/viewer.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mightysim/reports/report.hpp"
#include "mightysim/results/reader.hpp"
#include "test_support.hpp"

namespace {

using namespace mightysim::test;
using Json = nlohmann::json;

mightysim::reports::ReportOptions quiet() {
  mightysim::reports::ReportOptions o;
  o.print_warnings = false;
  return o;
}

// The JSON of <script type="application/json" id="viewer-data">.
Json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"viewer-data\">";
  const auto begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const auto end = html.find("</script>", begin);
  return Json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

struct Point {
  double x, y;
  char phase;
};

std::vector<Point> tsv_points(const fs::path& path) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  std::vector<Point> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    out.push_back({std::stod(line.substr(0, t1)), std::stod(line.substr(t1 + 1, t2 - t1 - 1)),
                   line.substr(t2 + 1) == "coverage" ? 'c' : 'h'});
  }
  return out;
}

void expect_run_matches_files(const Json& run, const fs::path& trial) {
  const auto points = tsv_points(trial / "best_path.tsv");
  const Json summary = Json::parse(read_text(trial / "summary.json"));
  ASSERT_EQ(run["x"].size(), points.size()) << trial;
  const std::string phases = run["phase"];
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(run["x"][i].get<double>(), points[i].x) << trial << " point " << i;
    EXPECT_EQ(run["y"][i].get<double>(), points[i].y) << trial << " point " << i;
    EXPECT_EQ(phases[i], points[i].phase) << trial << " point " << i;
  }
  EXPECT_EQ(run["fitness"].get<double>(), summary["fitness"].get<double>()) << trial;
  EXPECT_EQ(run["cells"].get<int>(), summary["cells"].get<int>()) << trial;
  EXPECT_EQ(run["seed"].get<std::string>(),
            fmt::format("{}", summary["seed"].get<std::uint64_t>()));
}

}  // namespace

TEST(ViewerPage, EmbedsEveryRunsPathExactlyAndNeedsNoNetwork) {
  TempDir tmp;
  FakeStudy study;
  study.runs = 4;
  write_fake_study(tmp.path() / "res", study);
  const auto outcome =
      mightysim::reports::write_report(tmp.path() / "res", tmp.path() / "rep", quiet());
  EXPECT_NE(std::find(outcome.files.begin(), outcome.files.end(), "viewer.html"),
            outcome.files.end());
  const std::string html = read_text(tmp.path() / "rep" / "viewer.html");
  // Self-contained: no external script, style or address but the SVG namespace.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  std::string rest = html;
  for (std::size_t p; (p = rest.find("http://www.w3.org/2000/svg")) != std::string::npos;)
    rest.erase(p, 26);
  EXPECT_EQ(rest.find("http"), std::string::npos);
  EXPECT_EQ(html.find("{{"), std::string::npos);  // every placeholder filled

  const Json data = page_data(html);
  ASSERT_EQ(data["conditions"].size(), study.conditions.size());
  for (std::size_t c = 0; c < study.conditions.size(); ++c) {
    const Json& cond = data["conditions"][c];
    EXPECT_EQ(cond["name"], study.conditions[c]);
    EXPECT_EQ(cond["runs_complete"], study.runs);
    EXPECT_EQ(cond["curve"].size(), static_cast<std::size_t>(study.generations + 1));
    ASSERT_EQ(cond["runs"].size(), static_cast<std::size_t>(study.runs));
    for (int k = 0; k < study.runs; ++k) {
      EXPECT_EQ(cond["runs"][k]["run"], k);
      expect_run_matches_files(cond["runs"][k], tmp.path() / "res" / "trials" /
                                                    study.conditions[c] / fmt::format("run{}", k));
    }
  }
  // Table 1 is report.md's: the same best fitness and run as table1_best_fitness.csv.
  const CsvFile t1 = read_csv(tmp.path() / "rep" / "table1_best_fitness.csv");
  ASSERT_EQ(data["table1"].size(), t1.rows.size());
  for (std::size_t i = 0; i < t1.rows.size(); ++i) {
    EXPECT_EQ(data["table1"][i]["best_run"], t1.rows[i][t1.column("best_run")]);
    EXPECT_EQ(std::stod(data["table1"][i]["best_fitness"].get<std::string>()),
              std::stod(t1.rows[i][t1.column("best_fitness")]));
  }
}

TEST(ViewerPage, CapsTheRunsPerConditionButKeepsTheBest) {
  TempDir tmp;
  FakeStudy study;
  study.runs = 6;
  write_fake_study(tmp.path() / "res", study);
  const auto results = mightysim::results::read_results(tmp.path() / "res");
  mightysim::reports::ViewerOptions options;
  options.max_runs_per_condition = 2;
  const Json data = page_data(mightysim::reports::viewer_html(results, {}, options));
  EXPECT_EQ(data["max_runs_per_condition"], 2);
  for (std::size_t c = 0; c < results.conditions.size(); ++c) {
    const auto& cr = results.conditions[c];
    std::vector<int> expected = {0, 1};
    const int best = cr.trials[*cr.best_trial].run;
    if (best >= 2) expected.push_back(best);
    std::vector<int> embedded;
    for (const auto& r : data["conditions"][c]["runs"]) embedded.push_back(r["run"]);
    EXPECT_EQ(embedded, expected) << cr.condition.name;
    EXPECT_EQ(data["conditions"][c]["best_run"], best);
  }
}
