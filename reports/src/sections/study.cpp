// Section "Study": what was run (the manifest), what differs between the conditions, and the
// provenance block.
#include <fmt/core.h>

#include <algorithm>
#include <set>

#include "section.hpp"

namespace mightysim::reports::sections {

namespace {

std::string duration_text(double s) {
  if (s < 120) return fmt::format("{:.1f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min ({:.0f} s)", s / 60, s);
  return fmt::format("{:.2f} h ({:.0f} s)", s / 3600, s);
}

// The canonical value of `key` in each condition that records it.
std::vector<std::string> values_of(const Context& ctx, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& c : ctx.results.conditions)
    if (const auto it = c.condition.config.find(key); it != c.condition.config.end())
      out.push_back(it->second);
  return out;
}

bool some_value_is(const std::vector<std::string>& values, std::initializer_list<const char*> of) {
  return std::any_of(values.begin(), values.end(), [&](const std::string& v) {
    return std::find(of.begin(), of.end(), v) != of.end();
  });
}

// The PSO line: the update rule, neighbourhood, coefficients and box (docs/pso.md); the
// neighbours, w_end and bound only where some condition uses them.
std::string pso_parameters(const Context& ctx) {
  const auto value = [&](const std::string& key) { return ctx.value_across(key); };
  const std::vector<std::string> variants = values_of(ctx, "pso.variant");
  const bool recorded = !variants.empty();
  std::vector<std::string> parts;
  if (recorded) {
    parts.push_back("variant = " + value("pso.variant"));
    parts.push_back("topology = " + value("pso.topology"));
    if (some_value_is(values_of(ctx, "pso.topology"), {"ring", "random"}))
      parts.push_back("neighbours = " + value("pso.neighbours"));
  }
  const bool all_inertia = std::all_of(variants.begin(), variants.end(),
                                       [](const std::string& v) { return v == "inertia"; });
  parts.push_back(fmt::format("w{} = {}", all_inertia ? "" : " (inertia only)", value("pso.w")));
  // pso.w_end left unset is canonically pso.w: a schedule is a condition where they differ.
  const bool schedule =
      std::any_of(ctx.results.conditions.begin(), ctx.results.conditions.end(), [](const auto& c) {
        const auto& config = c.condition.config;
        const auto w = config.find("pso.w"), w_end = config.find("pso.w_end");
        return w != config.end() && w_end != config.end() && w->second != w_end->second;
      });
  if (schedule) parts.push_back("w_end = " + value("pso.w_end"));
  parts.push_back(fmt::format("c1 = {}, c2 = {}, initial range = {}, vmax = {} (0 = off)",
                              value("pso.c1"), value("pso.c2"), value("pso.init_range"),
                              value("pso.vmax")));
  if (recorded) {
    parts.push_back("boundary = " + value("pso.boundary"));
    if (some_value_is(values_of(ctx, "pso.boundary"), {"clamp", "reflect"}))
      parts.push_back("bound = " + value("pso.bound"));
  }
  std::string text = markup::join(parts, ", ", ", ");
  if (!recorded)
    text +=
        "; variant, topology and box not recorded (a folder written before version 0.2.0, whose "
        "PSO is the paper's: the inertia rule, gbest, no box)";
  return text;
}

// The one table of the study's settings, in report.md and in study.csv.
void write_settings(const Context& ctx, std::string& md) {
  const auto& r = ctx.results;
  const auto& m = r.manifest;
  const std::size_t k = r.conditions.size();
  std::vector<std::string> names;
  for (const auto& c : r.conditions) names.push_back(markup::escape(c.condition.name));
  markup::Table t{{"Item", "Value"}, {}, {}};
  markup::Csv csv{{"item", "value"}, {}};
  const auto both = [&](const std::string& item, const std::string& md_value,
                        const std::string& csv_value) {
    t.rows.push_back({item, md_value});
    csv.rows.push_back({item, csv_value});
  };
  const auto value = [&](const std::string& key) { return ctx.value_across(key); };
  both("Study", markup::escape(m.study_name), m.study_name);
  both("Conditions",
       k <= Context::kConditionsNamedPerValue
           ? fmt::format("{} ({})", markup::join(names, ", ", ", "), k)
           : fmt::format("{}, listed in the table below", k),
       fmt::format("{}", k));
  both("Runs per condition", fmt::format("{}", m.runs), fmt::format("{}", m.runs));
  const std::string gens = value("pso.generations");
  both("Generations", fmt::format("{} (generation 0 is the initial swarm)", gens), gens);
  both("Particles", value("pso.particles"), value("pso.particles"));
  const std::string pso = pso_parameters(ctx);
  both("PSO parameters", pso, pso);
  const std::string net = fmt::format("hidden = {}, delay = {}, bias = {}", value("network.hidden"),
                                      value("network.delay"), value("network.bias"));
  both("Network", net, net);
  const std::string fitness = fmt::format(
      "{}: coverage phase {} steps, charge phase {} steps, coverage target {} (0 = all cells)",
      value("fitness.function"), value("fitness.coverage_steps"), value("fitness.charge_steps"),
      value("fitness.coverage_target"));
  both("Fitness function", fitness, fitness);
  both("Study seed", fmt::format("{}", m.study_seed), fmt::format("{}", m.study_seed));
  both("Program version", m.program_version, m.program_version);
  if (!m.config_hash.empty()) both("Config hash", "`" + m.config_hash + "`", m.config_hash);
  both("Trials complete", fmt::format("{} of {}", r.trials_complete, r.trials_expected),
       fmt::format("{}", r.trials_complete));
  md += t.text() + "\n";
  ctx.files.write("study.csv", csv);
}

// The conditions' overrides and complete trials, and every key whose value differs.
void write_conditions(const Context& ctx, std::string& md) {
  const auto& r = ctx.results;
  markup::Table ct{{"Condition", "Overrides", "Complete trials"}, {false, false, true}, {}};
  markup::Csv ccsv{{"condition", "overrides", "trials_complete", "trials_expected"}, {}};
  for (const auto& c : r.conditions) {
    std::vector<std::string> o;
    for (const auto& [key, v] : c.condition.overrides) o.push_back(fmt::format("{}={}", key, v));
    std::size_t expected = 0;
    for (const auto& ref : r.manifest.trials) expected += ref.condition == c.condition.name;
    const std::string ov = o.empty() ? "(none)" : markup::join(o, ", ", ", ");
    ct.rows.push_back({markup::escape(c.condition.name), "`" + ov + "`",
                       fmt::format("{} / {}", c.trials.size(), expected)});
    ccsv.rows.push_back(
        {c.condition.name, ov, fmt::format("{}", c.trials.size()), fmt::format("{}", expected)});
  }
  md += ct.text() + "\n";
  ctx.files.write("conditions.csv", ccsv);
  if (r.conditions.size() < 2) return;
  std::set<std::string> keys;
  for (const auto& c : r.conditions)
    for (const auto& [key, v] : c.condition.config) keys.insert(key);
  std::vector<std::string> differing;
  for (const auto& key : keys) {
    std::set<std::string> vals;
    for (const auto& c : r.conditions) {
      const auto it = c.condition.config.find(key);
      vals.insert(it == c.condition.config.end() ? "" : it->second);
    }
    if (vals.size() > 1)
      differing.push_back(fmt::format("`{}` = {}", key, markup::escape(ctx.value_across(key))));
  }
  md += differing.empty()
            ? std::string(
                  "The conditions' resolved configurations are identical (only their names "
                  "differ).\n\n")
            : fmt::format("Keys whose resolved values differ between the conditions: {}.\n\n",
                          markup::join(differing, "; ", "; "));
}

// The only lines that depend on when and where the study ran.
void write_provenance(const Context& ctx, std::string& md) {
  const auto& provenance = ctx.results.provenance;
  md += fmt::format("{}\n", kProvenanceBegin);
  if (provenance.empty()) {
    md += "- Date: unknown (no provenance.jsonl)\n- Host: unknown\n- Run time: unknown\n";
  } else {
    std::string first = provenance.front().start, last = provenance.front().end;
    std::vector<std::string> hosts, invocations;
    double wall = 0;
    for (const auto& p : provenance) {
      if (!p.start.empty() && (first.empty() || p.start < first)) first = p.start;
      if (!p.end.empty() && p.end > last) last = p.end;
      const std::string h = fmt::format("{} ({} {}, {} threads, {})", p.host.empty() ? "?" : p.host,
                                        p.command, p.shard.empty() ? "-" : p.shard, p.threads,
                                        p.compiler.empty() ? "?" : p.compiler);
      if (std::find(hosts.begin(), hosts.end(), h) == hosts.end()) hosts.push_back(h);
      wall += p.total_trial_wall_seconds();
      invocations.push_back(p.command);
    }
    md += fmt::format("- Date: {} to {}\n", first.empty() ? "?" : first, last.empty() ? "?" : last);
    md += fmt::format("- Host: {}\n", markup::join(hosts, "; ", "; "));
    md +=
        fmt::format("- Run time: {} of trial wall time over {} invocation(s) ({})\n",
                    duration_text(wall), provenance.size(), markup::join(invocations, ", ", ", "));
  }
  md += fmt::format("{}\n\n", kProvenanceEnd);
}

class Study final : public Section {
 public:
  std::string title(const Context&) const override { return "Study"; }
  void render(const Context& ctx, std::string& md) const override {
    write_settings(ctx, md);
    write_conditions(ctx, md);
    write_provenance(ctx, md);
  }
};

}  // namespace

std::unique_ptr<Section> study_section() {
  return std::make_unique<Study>();
}

}  // namespace mightysim::reports::sections
