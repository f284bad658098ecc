// The [study] options, condition lines, trial seeds and the manifest they resolve to.
#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "mightysim/config/parameters.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/core/rng.hpp"
#include "mightysim/core/text.hpp"
#include "mightysim/experiment/study.hpp"

namespace mightysim {

namespace {

// Names become directory names (trials/NAME, paper/NAME): keep them portable.
void check_name(const std::string& what, const std::string& name, const std::string& source) {
  const bool ok =
      !name.empty() && name.size() <= 64 && name != "." && name != ".." &&
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
          std::string::npos &&
      name[0] != '-';
  if (!ok)
    throw InputError(fmt::format(
        "{}: {} '{}': use 1 to 64 letters, digits, '_', '-' or '.' (not starting with '-')", source,
        what, name));
}

// The 1-based lines of every `KEY = ...` (condition, sweep) in the file's [study] section, in
// file order (Program_options keeps that order, so the i-th value came from the i-th line).
std::vector<int> study_key_lines(const std::string& path, std::string_view key) {
  std::vector<int> lines;
  std::ifstream in(path);
  std::string line, section;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t(trim(line));
    if (t.empty() || t[0] == '#' || t[0] == ';') continue;
    if (t[0] == '[') {
      section = std::string(trim(std::string_view(t).substr(
          1, t.find(']') == std::string::npos ? std::string::npos : t.find(']') - 1)));
      continue;
    }
    const auto eq = t.find('=');
    if (eq != std::string::npos && section == "study" &&
        trim(std::string_view(t).substr(0, eq)) == key)
      lines.push_back(number);
  }
  return lines;
}

// A condition or sweep line, `HEAD: REST`, split at its first ':' and trimmed; nullopt when
// it has no ':'.
std::optional<std::pair<std::string, std::string>> split_head(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  return std::pair{std::string(trim(std::string_view(text).substr(0, colon))),
                   std::string(trim(std::string_view(text).substr(colon + 1)))};
}

// Why a condition or sweep cannot name `key`, which is no config key.
std::string unknown_key_reason(const std::string& key) {
  const std::string hint = key.rfind("study.", 0) == 0
                               ? " (study.* keys cannot vary between conditions)"
                               : " (see mightysim study --help)";
  return fmt::format("unknown key '{}'{}", key, hint);
}

// Each value of the repeatable [study] key `key` (study.condition, study.sweep) with where it
// came from: FILE:LINE when the config file gave it, else the command line.
std::vector<std::pair<std::string, std::string>> study_values_with_sources(
    const OptionValues& given, const OptionSources& sources, const std::string& key) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto found = given.find(key);
  if (found == given.end()) return out;
  const std::vector<std::string>& values = found->second;
  const bool from_file = !sources.from_command_line.count(key) && !sources.config_path.empty();
  const std::vector<int> lines =
      from_file ? study_key_lines(sources.config_path, std::string_view(key).substr(6))
                : std::vector<int>{};
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string where = from_file ? sources.config_path : "command line";
    if (from_file && i < lines.size()) where += fmt::format(":{}", lines[i]);
    out.emplace_back(values[i], std::move(where));
  }
  return out;
}

}  // namespace

const std::vector<StudyParameter>& study_parameters() {
  static const std::vector<StudyParameter> table = {
      {"study.condition", "ff: network.delay=0; td1: network.delay=1; td2: network.delay=2", "",
       "NAME: section.key=value, ... (NAME: letters, digits, _ - .)",
       "a named condition: overrides of the base config; repeatable; the command line's replace "
       "the file's "
       "(text: the three architectures ff, td1, td2)",
       true},
      {"study.sweep", "", "", "KEY: v1, v2, ... or KEY1+KEY2: v1, v2, ...",
       "a factor: every condition is crossed with each value of KEY (KEY1+KEY2 sets several keys "
       "to the same value); several sweeps form the cartesian product; repeatable",
       true},
      {"study.name", "study", "", "1 to 64 letters, digits, _ - .",
       "study name, recorded in the manifest"},
      {"study.runs", "30", "", "[1, 100000]",
       "seeded runs (trials) per condition, run indices from 0 (text: 30)"},
      {"study.seed", "1", "", "[0, 2^64 - 1]",
       "study seed; trial seed = mix of it, FNV-1a of the condition name and the run index"},
  };
  return table;
}

std::string describe_study_parameters() {
  std::string out;
  for (const auto& p : study_parameters()) {
    out += fmt::format("  --{:<24} default {}{}\n", p.key, p.default_value,
                       p.repeatable ? " (repeatable)" : "");
    out += fmt::format("  {:<26} {}; range {}{}\n", "", p.help, p.range,
                       p.unit.empty() ? "" : "; unit: " + p.unit);
  }
  return out;
}

std::vector<ConditionSpec> default_conditions() {
  return {{"ff", {{"network.delay", "0"}}, "default"},
          {"td1", {{"network.delay", "1"}}, "default"},
          {"td2", {{"network.delay", "2"}}, "default"}};
}

ConditionSpec parse_condition(const std::string& text, const std::string& source) {
  const auto fail = [&](const std::string& reason) -> InputError {
    return InputError(fmt::format("{}: study.condition = '{}': {}", source, trim(text), reason));
  };
  const auto parts = split_head(text);
  if (!parts) throw fail("expected 'NAME: section.key=value, ...' (no ':')");
  const auto& [name, rest] = *parts;
  ConditionSpec spec;
  spec.source = source;
  spec.name = name;
  if (spec.name.empty()) throw fail("the condition has no name before ':'");
  check_name("condition name", spec.name, fmt::format("{}: study.condition", source));
  if (rest.empty()) return spec;  // a condition equal to the base config
  for (const std::string_view raw_item : split(rest, ',')) {
    const std::string item(trim(raw_item));
    const auto eq = item.find('=');
    if (item.empty()) throw fail("an empty override (two commas, or a trailing comma)");
    if (eq == std::string::npos)
      throw fail(fmt::format("override '{}' is not section.key=value", item));
    const std::string key(trim(std::string_view(item).substr(0, eq)));
    const std::string value(trim(std::string_view(item).substr(eq + 1)));
    const Parameter* p = find_parameter(key);
    if (!p) throw fail(unknown_key_reason(key));
    if (value.empty()) throw fail(fmt::format("'{}' has no value", key));
    if (p->repeatable) {
      for (const auto& v : split(value, ';')) {
        if (trim(v).empty()) throw fail(fmt::format("'{}' has an empty value between ';'", key));
        spec.overrides.emplace_back(key, std::string(trim(v)));
      }
    } else {
      for (const auto& [k, v] : spec.overrides)
        if (k == key) throw fail(fmt::format("'{}' is given twice", key));
      spec.overrides.emplace_back(key, value);
    }
  }
  return spec;
}

std::string SweepSpec::factor() const {
  std::string out;
  for (const std::string& key : keys) out += (out.empty() ? "" : "+") + key;
  return out;
}

SweepSpec parse_sweep(const std::string& text, const std::string& source) {
  const auto fail = [&](const std::string& reason) -> InputError {
    return InputError(fmt::format("{}: study.sweep = '{}': {}", source, trim(text), reason));
  };
  const auto parts = split_head(text);
  if (!parts) throw fail("expected 'KEY: v1, v2, ...' (no ':')");
  const auto& [keys, rest] = *parts;
  SweepSpec sweep;
  sweep.source = source;
  if (keys.empty()) throw fail("no key before ':'");
  for (const std::string_view raw : split(keys, '+')) {
    const std::string key(trim(raw));
    if (key.empty()) throw fail("an empty key between '+'");
    const Parameter* p = find_parameter(key);
    if (!p) throw fail(unknown_key_reason(key));
    if (p->repeatable)
      throw fail(
          fmt::format("'{}' is repeatable and cannot be swept; list conditions instead", key));
    if (std::find(sweep.keys.begin(), sweep.keys.end(), key) != sweep.keys.end())
      throw fail(fmt::format("'{}' is given twice", key));
    sweep.keys.push_back(key);
  }
  if (rest.empty()) throw fail("no values after ':'");
  for (const std::string_view raw : split(rest, ',')) {
    const std::string value(trim(raw));
    if (value.empty()) throw fail("an empty value (two commas, or a trailing comma)");
    if (std::find(sweep.values.begin(), sweep.values.end(), value) != sweep.values.end())
      throw fail(fmt::format("the value '{}' is given twice", value));
    sweep.values.push_back(value);
  }
  return sweep;
}

namespace {

// A sweep level as part of a directory name: characters outside the name alphabet become '-'.
std::string name_part(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') c = '-';
  return out;
}

// A sweep's part of a product condition's name: the common prefix of its keys' last parts
// (`coverage_target`; `c` for pso.c1+pso.c2), with '-' before the level when it ends in a digit.
std::string factor_label(const SweepSpec& sweep) {
  const auto last = [](const std::string& key) { return key.substr(key.rfind('.') + 1); };
  std::string label = last(sweep.keys.front());
  for (const std::string& key : sweep.keys) {
    const std::string part = last(key);
    std::size_t n = 0;
    while (n < label.size() && n < part.size() && label[n] == part[n]) ++n;
    label.resize(n);
  }
  while (!label.empty() && label.back() == '_') label.pop_back();
  if (label.empty()) label = last(sweep.keys.front());
  if (std::isdigit(static_cast<unsigned char>(label.back()))) label += '-';
  return label;
}

}  // namespace

std::vector<ConditionSpec> expand_conditions(const StudySettings& settings) {
  std::vector<ConditionSpec> product =
      settings.conditions.empty() ? default_conditions() : settings.conditions;
  if (settings.sweeps.empty()) return product;
  std::map<std::string, std::string> swept;  // key -> the sweep's source
  for (const SweepSpec& sweep : settings.sweeps)
    for (const std::string& key : sweep.keys) {
      if (const auto it = swept.find(key); it != swept.end())
        throw InputError(fmt::format("{}: study.sweep: '{}' is already swept at {}", sweep.source,
                                     key, it->second));
      swept[key] = sweep.source;
    }
  for (ConditionSpec& c : product) {
    for (const auto& entry : c.overrides)
      if (const auto it = swept.find(entry.first); it != swept.end())
        throw InputError(fmt::format(
            "{}: study.condition '{}' overrides '{}', which the sweep at {} varies; drop one",
            c.source, c.name, entry.first, it->second));
    c.factors = {{"base", c.name}};
  }
  // `exact` stays true while every name part is the level itself, so that distinct levels
  // give distinct names; otherwise the name gets a hash of the levels.
  struct Partial {
    ConditionSpec spec;
    std::string full;  // base and every factor=level, for the hash suffix
    bool exact = true;
  };
  std::vector<Partial> partial;
  for (const ConditionSpec& c : product) partial.push_back({c, c.name, true});
  for (const SweepSpec& sweep : settings.sweeps) {
    const std::string label = factor_label(sweep);
    std::vector<Partial> next;
    for (const Partial& p : partial)
      for (const std::string& value : sweep.values) {
        Partial q = p;
        const std::string part = name_part(value);
        q.exact = q.exact && part == value;
        q.spec.name += fmt::format("_{}{}", label, part);
        q.full += fmt::format("\n{}={}", sweep.factor(), value);
        for (const std::string& key : sweep.keys) q.spec.overrides.emplace_back(key, value);
        q.spec.factors.emplace_back(sweep.factor(), value);
        next.push_back(std::move(q));
      }
    partial = std::move(next);
  }
  std::string sweep_sources;
  for (const SweepSpec& sweep : settings.sweeps)
    sweep_sources += (sweep_sources.empty() ? "" : ", ") + sweep.source;
  product.clear();
  for (Partial& p : partial) {
    p.spec.source += " (study.sweep at " + sweep_sources + ")";
    if (p.spec.name.size() > 64 || !p.exact) {
      const std::string suffix = fmt::format("_{:08x}", fnv1a64(p.full) & 0xffffffffULL);
      p.spec.name =
          p.spec.name.substr(0, std::min<std::size_t>(p.spec.name.size(), 64 - suffix.size()));
      while (!p.spec.name.empty() && (p.spec.name.back() == '_' || p.spec.name.back() == '.'))
        p.spec.name.pop_back();
      p.spec.name += suffix;
    }
    product.push_back(std::move(p.spec));
  }
  return product;
}

StudySettings build_study_settings(const OptionValues& given, const OptionSources& sources) {
  StudySettings s;
  const auto single = [&](const char* key) -> std::optional<std::string> {
    const auto found = given.find(key);
    if (found == given.end()) return std::nullopt;
    const std::vector<std::string>& values = found->second;
    if (values.size() > 1)
      throw InputError(fmt::format("{}: {}: given {} times (a duplicate key); give it once",
                                   sources.where(key), key, values.size()));
    return std::string(trim(values[0]));
  };
  try {
    if (const auto v = single("study.name")) {
      s.name = *v;
      check_name("study.name", s.name, sources.where("study.name"));
    }
    if (const auto v = single("study.runs")) {
      s.runs = parse_count("study.runs", *v);
      if (s.runs < 1 || s.runs > 100000)
        throw InputError(fmt::format("study.runs = {}: must be in [1, 100000]", s.runs));
    }
    if (const auto v = single("study.seed")) s.seed = parse_u64("study.seed", *v);
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.rfind("study.", 0) == 0) {
      const std::string key = message.substr(0, message.find_first_of(" :"));
      throw InputError(fmt::format("{}: {}", sources.where(key), message));
    }
    throw;
  }
  for (const auto& [text, where] : study_values_with_sources(given, sources, "study.condition"))
    s.conditions.push_back(parse_condition(text, where));
  for (const auto& [text, where] : study_values_with_sources(given, sources, "study.sweep"))
    s.sweeps.push_back(parse_sweep(text, where));
  return s;
}

std::uint64_t trial_seed(std::uint64_t study_seed, std::string_view condition, int run) {
  std::uint64_t h = splitmix64(study_seed);
  h = splitmix64(h ^ fnv1a64(condition));
  return splitmix64(h ^ static_cast<std::uint64_t>(run));
}

Manifest make_manifest(const StudySettings& settings, const ModelConfig& base,
                       const std::string& program_version) {
  Manifest m;
  m.program_version = program_version;
  m.study_name = settings.name;
  m.runs = settings.runs;
  m.study_seed = settings.seed;
  if (settings.runs < 1 || settings.runs > 100000)
    throw InputError(fmt::format("study.runs = {}: must be in [1, 100000]", settings.runs));
  base.validate();
  m.base_config = canonical_values(base);
  const std::vector<ConditionSpec> conditions = expand_conditions(settings);
  std::map<std::string, std::string> seen;  // name -> source
  for (const ConditionSpec& spec : conditions) {
    if (const auto it = seen.find(spec.name); it != seen.end())
      throw InputError(
          fmt::format("{}: study.condition: duplicate condition name '{}' (first given at {})",
                      spec.source, spec.name, it->second));
    seen[spec.name] = spec.source;
    // Group the overrides by key, keeping the order of first appearance.
    std::vector<std::pair<std::string, std::vector<std::string>>> grouped;
    for (const auto& entry : spec.overrides) {
      // Not a structured binding: clang 14 (the fuzz preset) cannot capture one in a lambda.
      const std::string& key = entry.first;
      const std::string& value = entry.second;
      auto it = std::find_if(grouped.begin(), grouped.end(),
                             [&](const auto& g) { return g.first == key; });
      if (it == grouped.end()) {
        grouped.push_back({key, {}});
        it = grouped.end() - 1;
      }
      it->second.push_back(value);
    }
    ModelConfig config = base;
    try {
      for (const auto& [key, values] : grouped) {
        const Parameter* p = find_parameter(key);
        if (!p) throw InputError(fmt::format("unknown key '{}'", key));
        if (!p->repeatable && values.size() > 1)
          throw InputError(fmt::format("'{}' is given twice", key));
        p->set(config, values);
      }
      config.validate();
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{}: study.condition '{}': {}", spec.source, spec.name, e.what()));
    }
    std::map<std::string, std::string> canonical = canonical_values(config), overrides;
    for (const auto& [key, values] : grouped) overrides[key] = canonical.at(key);
    m.conditions.push_back(
        results::make_condition(spec.name, std::move(overrides), std::move(canonical)));
    m.conditions.back().factors = spec.factors;
  }
  for (const auto& c : m.conditions)
    for (int k = 0; k < m.runs; ++k)
      m.trials.push_back({c.name, k, trial_seed(m.study_seed, c.name, k)});
  m.config_hash = results::compute_config_hash(m);
  return m;
}

std::string describe_manifest_difference(const Manifest& a, const Manifest& b) {
  std::vector<std::string> diffs;
  const auto note = [&](const std::string& what, const std::string& x, const std::string& y) {
    if (x != y) diffs.push_back(fmt::format("{}: '{}' in the folder, '{}' now", what, x, y));
  };
  note("program version", a.program_version, b.program_version);
  note("study.name", a.study_name, b.study_name);
  note("study.runs", std::to_string(a.runs), std::to_string(b.runs));
  note("study.seed", std::to_string(a.study_seed), std::to_string(b.study_seed));
  std::set<std::string> keys;
  for (const auto& [k, v] : a.base_config) keys.insert(k);
  for (const auto& [k, v] : b.base_config) keys.insert(k);
  for (const auto& k : keys) {
    const auto x = a.base_config.count(k) ? a.base_config.at(k) : "(absent)";
    const auto y = b.base_config.count(k) ? b.base_config.at(k) : "(absent)";
    note(k, x, y);
  }
  const auto names = [](const Manifest& m) {
    std::string out;
    for (const auto& c : m.conditions) out += (out.empty() ? "" : ", ") + c.name;
    return out;
  };
  note("conditions", names(a), names(b));
  if (names(a) == names(b))
    for (std::size_t i = 0; i < a.conditions.size(); ++i)
      for (const auto& [k, v] : a.conditions[i].config) {
        const auto& other = b.conditions[i].config;
        note(fmt::format("condition {} {}", a.conditions[i].name, k), v,
             other.count(k) ? other.at(k) : "(absent)");
      }
  std::string out;
  for (std::size_t i = 0; i < diffs.size() && i < 6; ++i) out += (i ? "; " : "") + diffs[i];
  if (diffs.size() > 6) out += fmt::format("; and {} more", diffs.size() - 6);
  return out;
}

std::string ShardSpec::text() const {
  return fmt::format("{}/{}", index, count);
}

ShardSpec parse_shard(const std::string& raw) {
  const std::string text(trim(raw));
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError(
        fmt::format("--shard '{}': expected I/N, e.g. 2/8 (shard 2 of 8, counted from 1)", raw));
  ShardSpec s;
  try {
    s.index = parse_count("--shard I", text.substr(0, slash));
    s.count = parse_count("--shard N", text.substr(slash + 1));
  } catch (const InputError& e) {
    throw InputError(fmt::format("--shard '{}': {}", raw, e.what()));
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw InputError(fmt::format("--shard '{}': needs 1 <= I <= N", raw));
  return s;
}

std::optional<ShardSpec> shard_from_environment(
    const std::function<const char*(const char*)>& getenv_fn) {
  const char* id = getenv_fn("SLURM_ARRAY_TASK_ID");
  if (!id || !*id) return std::nullopt;
  const auto number = [&](const char* name) {
    const char* v = getenv_fn(name);
    if (!v || !*v)
      throw InputError(
          fmt::format("SLURM_ARRAY_TASK_ID is set but {} is not; give --shard I/N", name));
    try {
      return parse_count(name, v);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} (from the environment); give --shard I/N", e.what()));
    }
  };
  const int task = number("SLURM_ARRAY_TASK_ID");
  const int min = number("SLURM_ARRAY_TASK_MIN");
  const int count = number("SLURM_ARRAY_TASK_COUNT");
  ShardSpec s{task - min + 1, count};
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw InputError(
        fmt::format("SLURM_ARRAY_TASK_ID {} - SLURM_ARRAY_TASK_MIN {} + 1 = {} is not in [1, "
                    "SLURM_ARRAY_TASK_COUNT {}] (an array with gaps or a step?); give --shard I/N",
                    task, min, s.index, count));
  return s;
}

}  // namespace mightysim
