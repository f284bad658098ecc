#include "mightysim/results/trial_files.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mightysim/core/error.hpp"
#include "mightysim/core/io.hpp"
#include "mightysim/core/text.hpp"

namespace mightysim::results {

namespace {

namespace fs = std::filesystem;

// A whole file; nullopt when it cannot be opened or read.
std::optional<std::string> slurp(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return s.str();
}

std::string must_read(const fs::path& path) {
  auto text = slurp(path);
  if (!text) throw InputError(fmt::format("{}: missing or unreadable", path.string()));
  return std::move(*text);
}

}  // namespace

std::string generations_csv_header() {
  return "generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,population_best,"
         "swarm_diversity,mean_velocity_norm\n";
}

std::string generations_csv_line(const GenerationLog& log) {
  return fmt::format("{},{},{},{},{},{},{},{}\n", log.generation, log.gbest_fitness,
                     log.gbest_coverage, log.gbest_charge, log.population_mean, log.population_best,
                     log.swarm_diversity, log.mean_velocity_norm);
}

std::vector<double> read_gbest_curve(const fs::path& path, int generations) {
  const auto bad = [&](const std::string& why) {
    return InputError(fmt::format("{}: {}", path.string(), why));
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad("missing or unreadable");
  std::string line;
  if (!std::getline(in, line)) throw bad("empty");
  const auto header = split(trim(line), ',');
  std::size_t gen_col = header.size(), fit_col = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "generation") gen_col = i;
    if (header[i] == "gbest_fitness") fit_col = i;
  }
  if (gen_col == header.size() || fit_col == header.size())
    throw bad("header lacks generation or gbest_fitness");
  std::vector<double> out;
  // Grows with the file: a manifest's generation count alone allocates nothing.
  out.reserve(std::min<std::size_t>(static_cast<std::size_t>(generations) + 1, 1 << 16));
  std::size_t line_no = 1;
  bool last_had_newline = true;
  while (std::getline(in, line)) {
    ++line_no;
    last_had_newline = !in.eof();
    if (trim(line).empty()) continue;
    const auto fields = split(trim(line), ',');
    if (fields.size() != header.size())
      throw bad(
          fmt::format("line {}: {} fields, header has {}", line_no, fields.size(), header.size()));
    const auto g = to_real(fields[gen_col]);
    const auto f = to_real(fields[fit_col]);
    if (!g || !f) throw bad(fmt::format("line {}: not a number", line_no));
    if (*g != static_cast<double>(out.size()))
      throw bad(
          fmt::format("line {}: generation {} where {} was expected", line_no, *g, out.size()));
    out.push_back(*f);
  }
  if (!last_had_newline) throw bad("last line has no line end (truncated)");
  if (out.size() != static_cast<std::size_t>(generations) + 1)
    throw bad(fmt::format("{} generations where {} were expected (truncated)", out.size(),
                          static_cast<std::size_t>(generations) + 1));
  return out;
}

std::string format_best_path(const std::vector<PathPoint>& path) {
  std::string out = "x\ty\tphase\n";
  for (const auto& p : path)
    out += fmt::format("{:.17g}\t{:.17g}\t{}\n", p.x, p.y,
                       p.phase == Phase::coverage ? "coverage" : "charge");
  return out;
}

namespace {

// The rows of a tab-separated file with the given header: calls row(line_no, fields) for each
// non-empty line after it, every one with `columns` fields. Names the file and line on error.
template <typename Row>
void parse_tsv_rows(std::string_view text, const std::string& source, std::string_view header,
                    std::size_t columns, Row&& row) {
  const auto lines = split(text, '\n');
  if (trim(lines[0]) != header) {
    std::string shown;
    for (const char c : header) shown += c == '\t' ? std::string("<TAB>") : std::string(1, c);
    throw InputError(fmt::format("{}: header is not {}", source, shown));
  }
  // A complete file ends with a line end (so split's last field is empty).
  if (text.back() != '\n')
    throw InputError(fmt::format("{}: last line has no line end (truncated)", source));
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const std::size_t line_no = i + 1;
    const auto line = trim(lines[i]);
    if (line.empty()) continue;
    const auto fields = split(line, '\t');
    if (fields.size() != columns)
      throw InputError(fmt::format("{}: line {}: {} fields where {} were expected", source, line_no,
                                   fields.size(), columns));
    row(line_no, fields);
  }
}

Phase parse_phase(std::string_view field, const std::string& source, std::size_t line_no) {
  if (field == "coverage") return Phase::coverage;
  if (field == "charge") return Phase::charge;
  throw InputError(fmt::format("{}: line {}: phase '{}' is neither coverage nor charge", source,
                               line_no, field));
}

}  // namespace

std::vector<PathPoint> parse_best_path(std::string_view text, const std::string& source) {
  std::vector<PathPoint> out;
  parse_tsv_rows(text, source, "x\ty\tphase", 3, [&](std::size_t line_no, const auto& fields) {
    const auto x = to_real(fields[0]);
    const auto y = to_real(fields[1]);
    if (!x || !y) throw InputError(fmt::format("{}: line {}: not a number", source, line_no));
    out.push_back({*x, *y, parse_phase(fields[2], source, line_no)});
  });
  return out;
}

std::vector<PathPoint> read_best_path(const fs::path& path) {
  return parse_best_path(must_read(path), path.string());
}

std::string format_best_cells(const std::vector<CellMark>& cells) {
  std::string out = "step\tphase\tcolumn\trow\n";
  for (const auto& c : cells)
    out += fmt::format("{}\t{}\t{}\t{}\n", c.step,
                       c.phase == Phase::coverage ? "coverage" : "charge", c.column, c.row);
  return out;
}

std::vector<CellMark> parse_best_cells(std::string_view text, const std::string& source) {
  std::vector<CellMark> out;
  parse_tsv_rows(
      text, source, "step\tphase\tcolumn\trow", 4, [&](std::size_t line_no, const auto& fields) {
        CellMark c;
        int* counts[] = {&c.step, &c.column, &c.row};
        const std::string_view texts[] = {fields[0], fields[2], fields[3]};
        for (int k = 0; k < 3; ++k) {
          const auto v = to_real(texts[k]);
          if (!v || *v < 0 || *v > 1e9 || *v != std::floor(*v))
            throw InputError(
                fmt::format("{}: line {}: '{}' is not a count", source, line_no, texts[k]));
          *counts[k] = static_cast<int>(*v);
        }
        c.phase = parse_phase(fields[1], source, line_no);
        out.push_back(c);
      });
  return out;
}

std::vector<CellMark> read_best_cells(const fs::path& path) {
  return parse_best_cells(must_read(path), path.string());
}

namespace {

// The eight keys of a result, in the documented order (summary.json's top level and replayed).
void put_result(nlohmann::ordered_json& j, const EpisodeResult& r) {
  j["fitness"] = r.fitness;
  j["coverage"] = r.coverage;
  j["charge"] = r.charge;
  j["cells"] = r.cells;
  j["coverage_bonus"] = r.coverage_bonus;
  j["charge_bonus"] = r.charge_bonus;
  j["steps_coverage"] = r.steps_coverage;
  j["steps_charge"] = r.steps_charge;
}

// Reads the eight keys of a result from `j`; with `all`, each must be there (fitness, coverage
// and charge finite numbers, the rest integers); without, only fitness, coverage and charge.
// The error text names the first key that is missing or of the wrong type.
std::optional<std::string> get_result(const nlohmann::json& j, EpisodeResult& r, bool all) {
  for (const auto& [key, out] :
       {std::pair{"fitness", &r.fitness}, std::pair{"coverage", &r.coverage},
        std::pair{"charge", &r.charge}}) {
    if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
      return fmt::format("\"{}\" missing or not a number", key);
    *out = j[key].get<double>();
  }
  for (const auto& [key, out] :
       {std::pair{"cells", &r.cells}, std::pair{"coverage_bonus", &r.coverage_bonus},
        std::pair{"charge_bonus", &r.charge_bonus}, std::pair{"steps_coverage", &r.steps_coverage},
        std::pair{"steps_charge", &r.steps_charge}}) {
    const bool ok = j.contains(key) && j[key].is_number_integer() &&
                    j[key].get<long long>() >= std::numeric_limits<int>::min() &&
                    j[key].get<long long>() <= std::numeric_limits<int>::max();
    if (ok)
      *out = j[key].get<int>();
    else if (all)
      return fmt::format("\"{}\" missing or not an integer", key);
  }
  return std::nullopt;
}

}  // namespace

std::string trial_summary_json(const TrialSummary& s) {
  nlohmann::ordered_json j;
  j["seed"] = s.seed;
  j["generations"] = s.generations;
  put_result(j, s);
  j["fitness_max"] = s.fitness_max ? nlohmann::ordered_json(*s.fitness_max) : nullptr;
  if (!s.replayed) throw std::logic_error("trial_summary_json: a summary without its replay");
  nlohmann::ordered_json replayed = nlohmann::ordered_json::object();
  put_result(replayed, *s.replayed);
  j["replayed"] = replayed;
  return j.dump(2) + "\n";
}

TrialSummary parse_trial_summary(std::string_view text, const std::string& source,
                                 int format_version) {
  const auto bad = [&](const std::string& why) {
    return InputError(fmt::format("{}: {}", source, why));
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("not valid JSON ({})", e.what()));
  }
  if (!j.is_object()) throw bad("not a JSON object");
  TrialSummary s;
  if (!j.contains("seed") || !j["seed"].is_number_unsigned())
    throw bad("\"seed\" missing or not unsigned");
  s.seed = j["seed"].get<std::uint64_t>();
  if (j.contains("generations") && j["generations"].is_number_integer())
    s.generations = j["generations"].get<int>();
  // The recorded result's fields beyond fitness, coverage and charge are descriptive; tolerate
  // their absence.
  if (const auto error = get_result(j, s, false)) throw bad(*error);
  if (format_version < 2) return s;
  if (!j.contains("fitness_max") || !(j["fitness_max"].is_null() || j["fitness_max"].is_number()))
    throw bad("\"fitness_max\" missing or neither a number nor null");
  if (j["fitness_max"].is_number()) s.fitness_max = j["fitness_max"].get<double>();
  if (!j.contains("replayed") || !j["replayed"].is_object())
    throw bad("\"replayed\" missing or not an object");
  EpisodeResult& replayed = s.replayed.emplace();
  if (const auto error = get_result(j["replayed"], replayed, true))
    throw bad("replayed: " + *error);
  return s;
}

TrialSummary read_trial_summary(const fs::path& path, int format_version) {
  return parse_trial_summary(must_read(path), path.string(), format_version);
}

void write_trial_files(const fs::path& dir, const TrialRecord& trial) {
  const std::string contents[] = {
      trial.generations_csv, trial.weights, format_best_path(trial.best_path),
      format_best_cells(trial.best_cells), trial_summary_json(trial.summary)};
  static_assert(std::size(contents) == std::size(kTrialFiles));
  for (std::size_t i = 0; i < std::size(kTrialFiles); ++i)
    write_file_atomically(dir / kTrialFiles[i].name, contents[i], kTrialFiles[i].fault_point);
}

}  // namespace mightysim::results
