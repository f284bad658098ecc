#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <system_error>

#include "mightysim/core/io.hpp"
#include "mightysim/core/text.hpp"
#include "mightysim/stats/descriptive.hpp"
#include "mightysim/stats/two_sample.hpp"
#include "section.hpp"

namespace mightysim::reports::sections {

namespace fs = std::filesystem;
namespace st = mightysim::stats;

OutputFolder::OutputFolder(fs::path dir, ReportOutcome& outcome)
    : dir_(std::move(dir)), outcome_(outcome) {}

void OutputFolder::write(const std::string& name, const std::string& content) {
  // Core's one atomic writer (NAME.tmp.PID, fsync, rename): two processes finishing one study at
  // once (both write the same report) do not share a temporary file; fault points report.tmp and
  // report.renamed.
  write_file_atomically(dir_ / name, content, "report");
  outcome_.files.push_back(name);
}

void OutputFolder::write(const std::string& name, const markup::Csv& csv) {
  write(name, csv.text());
}

void OutputFolder::remove(const std::string& name) {
  std::error_code ec;
  fs::remove(dir_ / name, ec);
}

namespace {

Curve curve_of(const results::ConditionResults& c) {
  Curve out;
  for (const auto& g : c.curve) {
    out.mean.push_back(g.mean);
    out.n.push_back(g.n);
    const auto sd = g.sd();
    if (sd && g.n >= 2) {
      const double half = st::t_quantile(static_cast<double>(g.n - 1), 0.975) * *sd /
                          std::sqrt(static_cast<double>(g.n));
      out.sd.push_back(*sd);
      out.low.push_back(g.mean - half);
      out.high.push_back(g.mean + half);
    } else {
      const double nan = std::nan("");
      out.sd.push_back(nan);
      out.low.push_back(nan);
      out.high.push_back(nan);
    }
  }
  return out;
}

FinalFitness final_fitness_of(const results::ConditionResults& c) {
  FinalFitness out;
  const auto& tr = c.trials;
  out.runs = tr.size();
  if (tr.empty()) return out;
  out.best = &tr[*c.best_trial];
  std::vector<double> f, cov, chg;
  for (const auto& x : tr) {
    f.push_back(x.fitness);
    cov.push_back(x.coverage);
    chg.push_back(x.charge);
  }
  out.mean = f[0], out.median = f[0], out.mean_coverage = cov[0], out.mean_charge = chg[0];
  if (f.size() >= 2) {
    const st::Descriptive d = st::describe(f);
    out.mean = d.mean;
    out.median = d.median;
    out.sd = d.sd;
    out.mean_coverage = st::mean(cov);
    out.mean_charge = st::mean(chg);
  }
  return out;
}

// Canonical config text shows numbers as %.17g ("0.80000000000000004"); a reader wants the
// shortest text that means the same double ("0.8").
std::string display_value(const std::string& v) {
  if (const auto d = to_real(v)) return fmt::format("{}", *d);
  return v;
}

}  // namespace

Context::Context(const results::ResultsFolder& results_folder, double alpha_level,
                 OutputFolder& output)
    : results(results_folder),
      alpha(alpha_level),
      alpha_text(markup::significant(alpha_level)),
      files(output) {
  min_runs = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < results.conditions.size(); ++i) {
    const auto& c = results.conditions[i];
    curves.push_back(curve_of(c));
    finals.push_back(final_fitness_of(c));
    const std::size_t n = c.trials.size();
    if (n >= 1) with_data.push_back(i);
    if (n >= 2) with_runs.push_back(i);
    min_runs = std::min(min_runs, n);
  }
}

const std::string& Context::condition_name(std::size_t i) const {
  return results.conditions[i].condition.name;
}

std::string Context::value_across(const std::string& key) const {
  std::vector<std::pair<std::string, std::string>> values;
  std::set<std::string> distinct;
  for (const auto& c : results.conditions) {
    const auto it = c.condition.config.find(key);
    const std::string v = it == c.condition.config.end() ? "?" : display_value(it->second);
    values.emplace_back(c.condition.name, v);
    distinct.insert(v);
  }
  if (distinct.size() <= 1) return distinct.empty() ? "?" : *distinct.begin();
  std::vector<std::string> parts;
  if (values.size() <= kConditionsNamedPerValue) {
    for (const auto& [n, v] : values) parts.push_back(fmt::format("{} ({})", v, n));
    return markup::join(parts, ", ", ", ");
  }
  // Many conditions: each distinct value once, in order of first appearance, with its count.
  std::vector<std::pair<std::string, std::size_t>> counted;
  for (const auto& entry : values) {
    const std::string& v = entry.second;
    auto it =
        std::find_if(counted.begin(), counted.end(), [&](const auto& c) { return c.first == v; });
    if (it == counted.end())
      counted.emplace_back(v, 1);
    else
      ++it->second;
  }
  for (const auto& [v, n] : counted)
    parts.push_back(fmt::format("{} ({} condition{})", v, n, n == 1 ? "" : "s"));
  return markup::join(parts, ", ", ", ");
}

std::vector<std::string> Context::factor_names() const {
  std::vector<std::string> names;
  if (!results.conditions.empty())
    for (const auto& f : results.conditions.front().condition.factors) names.push_back(f.first);
  return names;
}

const std::string& Context::factor_level(std::size_t i, std::size_t f) const {
  return results.conditions.at(i).condition.factors.at(f).second;
}

bool Context::conditions_are_the_papers() const {
  const auto& c = results.conditions;
  return !c.empty() && std::all_of(c.begin(), c.end(), [](const results::ConditionResults& x) {
    return paper_architecture(x.condition.name) != nullptr;
  });
}

bool Context::carried_state() const {
  for (const auto& c : results.conditions) {
    const auto& config = c.condition.config;
    const auto state = config.find("fitness.state"), buffer = config.find("network.buffer");
    if ((state != config.end() && state->second == "carried") ||
        (buffer != config.end() && buffer->second == "persistent"))
      return true;
  }
  return false;
}

bool Context::has_replay() const {
  return results.manifest.format_version() >= 2;
}

std::optional<double> Context::fitness_max(std::size_t i) const {
  std::optional<double> out;
  for (const auto& t : results.conditions.at(i).trials)
    if (t.fitness_max) out = std::max(out.value_or(*t.fitness_max), *t.fitness_max);
  return out;
}

std::string Context::profile_sentence() const {
  // A folder written before a key existed has no value for it.
  const auto shown = [&](const std::string& key) {
    const std::string v = value_across(key);
    return v == "?" ? std::string("not recorded in this folder") : markup::escape(v);
  };
  return fmt::format(
      "This study's profile: `fitness.coverage_target` = {} (0 = all cells, the text's rule; the "
      "listing stops at 100) and `fitness.state` = {} (`clean`, the text's; `carried`, the "
      "listing's).",
      shown("fitness.coverage_target"), shown("fitness.state"));
}

Table1Row Context::table1_row(std::size_t i) const {
  const FinalFitness& f = finals[i];
  if (!f.best) {
    const std::string none = markup::kUndefined;
    return {condition_name(i), none, none, "0", none, none};
  }
  return {
      condition_name(i),         markup::fitness(f.best->fitness), fmt::format("{}", f.best->run),
      fmt::format("{}", f.runs), markup::three_decimals(f.mean),   markup::three_decimals(f.sd)};
}

const st::PaperArchitecture* paper_architecture(const std::string& condition) {
  for (const auto& a : st::paper_architectures())
    if (a.condition == condition) return &a;
  return nullptr;
}

std::string pair_name(const std::string& a, const std::string& b) {
  return a + " vs " + b;
}

std::optional<std::size_t> reach_generation(const std::vector<double>& mean, double fraction) {
  const double d = mean.back() - mean.front();
  if (!(d > 0)) return std::nullopt;
  for (std::size_t g = 0; g < mean.size(); ++g)
    if (mean[g] - mean.front() >= fraction * d) return g;
  return mean.size() - 1;
}

}  // namespace mightysim::reports::sections
