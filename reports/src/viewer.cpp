#include "mightysim/reports/viewer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "mightysim/reports/plot.hpp"
#include "viewer_assets.hpp"  // generated from reports/viewer/ (reports/CMakeLists.txt)

namespace mightysim::reports {

namespace {

// The assets go inside <style> and <script> elements, which such text would end early.
static_assert(viewer_assets::kJs.find("</script") == std::string_view::npos);
static_assert(viewer_assets::kCss.find("</style") == std::string_view::npos);

using Json = nlohmann::ordered_json;

Json rect_json(const results::Rect& r) {
  return Json::array({r.x0, r.y0, r.x1, r.y1});
}

// The config keys the page needs: the world and the fitness function's rule (the page derives
// the fitness so far only where these say it can).
Json config_json(const std::map<std::string, std::string>& config) {
  Json out = Json::object();
  for (const auto& [key, value] : config)
    if (key.rfind("fitness.", 0) == 0 || key.rfind("world.", 0) == 0) out[key] = value;
  return out;
}

Json run_json(const results::ResultsFolder& r, const results::ConditionResults& c,
              const results::Trial& t) {
  const auto points =
      results::read_best_path(results::trial_dir(r.dir, c.condition.name, t.run) / "best_path.tsv");
  Json xs = Json::array(), ys = Json::array();
  std::string phases;
  phases.reserve(points.size());
  for (const auto& p : points) {
    xs.push_back(p.x);
    ys.push_back(p.y);
    phases += p.phase == results::Phase::Coverage ? 'c' : 'h';
  }
  Json j;
  j["run"] = t.run;
  j["seed"] = fmt::format("{}", t.seed);  // a uint64 does not survive a JavaScript number
  j["fitness"] = t.fitness;
  j["coverage"] = t.coverage;
  j["charge"] = t.charge;
  j["cells"] = t.cells;
  j["x"] = std::move(xs);
  j["y"] = std::move(ys);
  j["phase"] = std::move(phases);  // one letter per point: c = coverage, h = charge (home)
  return j;
}

Json data_json(const results::ResultsFolder& r, const std::vector<Table1Row>& table1,
               const ViewerOptions& options) {
  Json conditions = Json::array();
  for (const auto& c : r.conditions) {
    const auto& w = c.condition.world;
    Json world;
    world["width"] = w.width;
    world["height"] = w.height;
    world["cell"] = w.cell;
    world["obstacles"] = Json::array();
    for (const auto& o : w.obstacles) world["obstacles"].push_back(rect_json(o));
    world["charger"] = rect_json(w.charger);
    world["start"] = Json::array({w.start_x, w.start_y, w.start_heading});
    Json curve = Json::array();
    for (const auto& g : c.curve) curve.push_back(g.mean);  // as curves.csv's mean
    Json runs = Json::array();
    for (std::size_t i = 0; i < c.trials.size(); ++i)
      if (i < options.max_runs_per_condition || (c.best_trial && i == *c.best_trial))
        runs.push_back(run_json(r, c, c.trials[i]));
    Json cj;
    cj["name"] = c.condition.name;
    cj["world"] = std::move(world);
    cj["config"] = config_json(c.condition.config);
    cj["runs_complete"] = c.trials.size();
    cj["best_run"] = c.best_trial ? Json(c.trials[*c.best_trial].run) : Json(nullptr);
    cj["curve"] = std::move(curve);
    cj["runs"] = std::move(runs);
    conditions.push_back(std::move(cj));
  }
  Json rows = Json::array();
  for (const auto& t : table1)
    rows.push_back({{"condition", t.condition},
                    {"best_fitness", t.best_fitness},
                    {"best_run", t.best_run},
                    {"runs", t.runs},
                    {"mean", t.mean},
                    {"sd", t.sd}});
  Json data;
  data["study"] = r.manifest.study_name;
  data["max_runs_per_condition"] = options.max_runs_per_condition;
  data["conditions"] = std::move(conditions);
  data["table1"] = std::move(rows);
  return data;
}

// JSON inside a <script> element: '<' appears only within strings, where \u003c means the same,
// so no "</script>" or "<!--" in a condition name can end the element early.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char ch : json) {
    if (ch == '<')
      out += "\\u003c";
    else
      out += ch;
  }
  return out;
}

// The template with each {{NAME}} replaced once; the inserted text is not scanned again.
std::string fill_template(std::string_view tpl,
                          const std::vector<std::pair<std::string_view, std::string>>& values) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = tpl.find("{{", pos);
    if (open == std::string_view::npos) break;
    const std::size_t close = tpl.find("}}", open);
    if (close == std::string_view::npos) break;
    const std::string_view name = tpl.substr(open + 2, close - open - 2);
    const auto it =
        std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == name; });
    if (it == values.end())
      throw std::logic_error(fmt::format("viewer.html: unknown placeholder {{{{{}}}}}", name));
    out.append(tpl.substr(pos, open - pos));
    out += it->second;
    pos = close + 2;
  }
  out.append(tpl.substr(pos));
  return out;
}

}  // namespace

std::string viewer_html(const results::ResultsFolder& results, const std::vector<Table1Row>& table1,
                        const ViewerOptions& options) {
  const Json data = data_json(results, table1, options);
  return fill_template(viewer_assets::kHtml,
                       {{"TITLE", plot::xml_escape(results.manifest.study_name)},
                        {"STYLE", std::string(viewer_assets::kCss)},
                        {"DATA", script_safe(data.dump())},
                        {"SCRIPT", std::string(viewer_assets::kJs)}});
}

}  // namespace mightysim::reports
