#include "mightysim/reports/viewer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "mightysim/core/error.hpp"
#include "mightysim/reports/plot.hpp"
#include "viewer_assets.hpp"  // generated from reports/viewer/ (reports/CMakeLists.txt)

namespace mightysim::reports {

namespace {

// The assets go inside <style> and <script> elements, which such text would end early.
static_assert(viewer_assets::kJs.find("</script") == std::string_view::npos);
static_assert(viewer_assets::kCss.find("</style") == std::string_view::npos);

namespace fs = std::filesystem;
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

// JSON text of a small object, '<' written as \u003c (the same inside a JSON string, where
// alone it can occur), so that no "</script>" or "<!--" in a condition name ends the page's
// data element early.
std::string script_safe(const Json& j) {
  std::string out;
  for (const char ch : j.dump()) {
    if (ch == '<')
      out += "\\u003c";
    else
      out += ch;
  }
  return out;
}

// The JSON text of `object` (not empty) with `members` (`,"key":value...` text) added before its
// closing brace.
std::string with_members(const Json& object, const std::string& members) {
  std::string out = script_safe(object);
  out.pop_back();  // '}'
  return out + members + "}";
}

// A run's metadata, its path's coordinates as JSON arrays (the shortest text that reads back to
// the same double, so the page holds best_path.tsv's exact values), its phases as one letter
// per point: c = coverage, h = charge (home), and from results format 2 on the cells the
// simulator marked (best_cells.tsv) as one flat array step, column, row, ... The arrays are
// written as text: a study of 10000 moves per path embeds millions of numbers, too many to hold
// as JSON values first.
void append_run(std::string& out, const results::ResultsFolder& r,
                const results::ConditionResults& c, const results::Trial& t) {
  const fs::path dir = results::trial_dir(r.dir, c.condition.name, t.run);
  const fs::path file = dir / "best_path.tsv";
  const auto points = results::read_best_path(file);
  Json meta;
  meta["run"] = t.run;
  meta["seed"] = fmt::format("{}", t.seed);  // a uint64 does not survive a JavaScript number
  meta["fitness"] = t.fitness;
  meta["coverage"] = t.coverage;
  meta["charge"] = t.charge;
  meta["cells"] = t.cells;
  if (t.replayed) {  // the replay the path and the cells come from
    meta["replayed_fitness"] = t.replayed->fitness;
    meta["replayed_cells"] = t.replayed->cells;
  }
  std::string xs = ",\"x\":[", ys = ",\"y\":[", phases = ",\"phase\":\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(fmt::format("{}: point {} is not finite", file.string(), i + 1));
    if (i) xs += ',', ys += ',';
    // fmt::format, not format_to: clang's mangling of fmt 9's vformat_to differs from the
    // GCC-built libfmt's, so the fuzz (clang) build could not link format_to.
    xs += fmt::format("{}", p.x);
    ys += fmt::format("{}", p.y);
    phases += p.phase == results::Phase::coverage ? 'c' : 'h';
  }
  std::string marks;
  if (r.manifest.format_version() >= 2) {
    marks = ",\"marks\":[";
    bool first = true;
    for (const auto& m : results::read_best_cells(dir / "best_cells.tsv")) {
      if (m.step < 0 || static_cast<std::size_t>(m.step) >= points.size())
        throw InputError(fmt::format("{}: step {} is not a move of best_path.tsv ({} moves)",
                                     (dir / "best_cells.tsv").string(), m.step, points.size()));
      marks += fmt::format("{}{},{},{}", first ? "" : ",", m.step, m.column, m.row);
      first = false;
    }
    marks += "]";
  }
  out += with_members(meta, xs + "]" + ys + "]" + phases + "\"" + marks);
}

std::string data_text(const results::ResultsFolder& r, const std::vector<Table1Row>& table1,
                      const ViewerOptions& options) {
  Json rows = Json::array();
  for (const auto& t : table1)
    rows.push_back({{"condition", t.condition},
                    {"best_fitness", t.best_fitness},
                    {"best_run", t.best_run},
                    {"runs", t.runs},
                    {"mean", t.mean},
                    {"sd", t.sd}});
  Json head;
  head["study"] = r.manifest.study_name;
  head["max_runs_per_condition"] = options.max_runs_per_condition;
  head["table1"] = std::move(rows);
  std::string conditions = ",\"conditions\":[";
  for (std::size_t ci = 0; ci < r.conditions.size(); ++ci) {
    const auto& c = r.conditions[ci];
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
    Json meta;
    meta["name"] = c.condition.name;
    meta["world"] = std::move(world);
    meta["config"] = config_json(c.condition.config);
    meta["runs_complete"] = c.trials.size();
    meta["best_run"] = c.best_trial ? Json(c.trials[*c.best_trial].run) : Json(nullptr);
    meta["curve"] = std::move(curve);
    std::string runs = ",\"runs\":[";
    bool first = true;
    for (std::size_t i = 0; i < c.trials.size(); ++i) {
      if (i >= options.max_runs_per_condition && !(c.best_trial && i == *c.best_trial)) continue;
      if (!first) runs += ',';
      first = false;
      append_run(runs, r, c, c.trials[i]);
    }
    if (ci) conditions += ',';
    conditions += with_members(meta, runs + "]");
  }
  return with_members(head, conditions + "]");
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
  return fill_template(viewer_assets::kHtml,
                       {{"TITLE", plot::xml_escape(results.manifest.study_name)},
                        {"STYLE", std::string(viewer_assets::kCss)},
                        {"DATA", data_text(results, table1, options)},
                        {"SCRIPT", std::string(viewer_assets::kJs)}});
}

}  // namespace mightysim::reports
