#include "test_support.hpp"

#include <fmt/core.h>
#include <zlib.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "mightysim/reports/report.hpp"
#include "mightysim/results/manifest.hpp"

namespace mightysim::test {

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          fmt::format("mightysim-reports-test-{}-{}", ::getpid(), counter++);
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

namespace {

// A small deterministic generator (SplitMix64), so the fake studies are the same everywhere.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace

void write_fake_study(const fs::path& dir, const FakeStudy& study) {
  using Json = nlohmann::ordered_json;
  Json base = {{"fitness.charge_steps", "100"},
               {"fitness.coverage_steps", "100"},
               {"fitness.function", "two_phase"},
               {"network.delay", "0"},
               {"network.hidden", "14"},
               {"pso.c1", "2"},
               {"pso.c2", "2"},
               {"pso.generations", std::to_string(study.generations)},
               {"pso.particles", "4"},
               {"pso.w", "0.80000000000000004"},
               {"world.cell", "5"},
               {"world.charger", "0 0 20 20"},
               {"world.height", "100"},
               {"world.obstacle", "-1 30 40 40; 45 65 55 101"},
               {"world.start", "10 10 0"},
               {"world.width", "100"}};
  for (const auto& [key, value] : study.config) base[key] = value;
  Json m;
  m["format"] = study.fitness_max ? "mightysim-results/2" : "mightysim-results/1";
  m["program_version"] = "0.1.0";
  m["study"] = {{"name", "fake"}, {"runs", study.runs}, {"seed", study.seed}};
  m["base_config"] = base;
  m["conditions"] = Json::array();
  for (std::size_t c = 0; c < study.conditions.size(); ++c) {
    Json cfg = base;
    cfg["network.delay"] = std::to_string(c);
    m["conditions"].push_back({{"name", study.conditions[c]},
                               {"overrides", {{"network.delay", std::to_string(c)}}},
                               {"config", cfg}});
  }
  m["trials"] = Json::array();
  Rng rng{study.seed};
  Json wall = Json::object();
  for (std::size_t c = 0; c < study.conditions.size(); ++c) {
    for (int k = 0; k < study.runs; ++k) {
      const std::uint64_t seed = rng.next();
      m["trials"].push_back({{"condition", study.conditions[c]}, {"run", k}, {"seed", seed}});
      const fs::path t = dir / "trials" / study.conditions[c] / fmt::format("run{}", k);
      std::string gen =
          "generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,population_best\n";
      double f = 500 + std::floor(rng.uniform() * 20);
      for (int g = 0; g <= study.generations; ++g) {
        const bool may_improve = study.improve_until < 0 || g <= study.improve_until;
        if (g > 0 && rng.uniform() < 0.4 && may_improve)
          f += std::floor(rng.uniform() * 10 + study.drift * static_cast<double>(c));
        gen += fmt::format("{},{},{},{},{},{}\n", g, f, f - 100, 100, f - 20, f - 3);
      }
      write_text(t / "generations.csv", gen);
      std::string path = "x\ty\tphase\n";
      for (int i = 0; i < 40; ++i)
        path += fmt::format("{}\t{}\tcoverage\n", 10 + i * 2, 10 + 1.5 * i);
      for (int i = 0; i < 10; ++i) path += fmt::format("{}\t{}\tcharge\n", 88 - i * 8, 68 - i * 6);
      write_text(t / "best_path.tsv", path);
      write_text(t / "best.weights", "6 14 2 0\n");
      Json s = {{"seed", seed},          {"generations", study.generations},
                {"fitness", f},          {"coverage", f - 100},
                {"charge", 100.0},       {"cells", static_cast<int>(f - 100)},
                {"coverage_bonus", 0},   {"charge_bonus", 100},
                {"steps_coverage", 100}, {"steps_charge", 1}};
      if (study.fitness_max) {
        Json replayed = s;
        replayed.erase("seed");
        replayed.erase("generations");
        s["fitness_max"] = *study.fitness_max;
        s["replayed"] = replayed;
        write_text(t / "best_cells.tsv", "step\tphase\tcolumn\trow\n");
      }
      write_text(t / "summary.json", s.dump(2) + "\n");
      wall[fmt::format("{}/run{}", study.conditions[c], k)] = 0.5;
    }
  }
  // The hash the reader checks, from the library's one definition of the canonical text.
  results::Manifest canonical;
  canonical.study_name = m["study"]["name"].get<std::string>();
  canonical.runs = study.runs;
  canonical.study_seed = study.seed;
  canonical.base_config = m["base_config"].get<std::map<std::string, std::string>>();
  for (const auto& c : m["conditions"])
    canonical.conditions.push_back({c["name"].get<std::string>(),
                                    c["overrides"].get<std::map<std::string, std::string>>(),
                                    c["config"].get<std::map<std::string, std::string>>()});
  m["config_hash"] = results::compute_config_hash(canonical);
  write_text(dir / "manifest.json", m.dump(2) + "\n");
  Json p = {{"command", "study"},
            {"start", "2026-01-01T00:00:00Z"},
            {"end", "2026-01-01T00:01:00Z"},
            {"host", "testhost"},
            {"threads", 1},
            {"shard", "1/1"},
            {"compiler", "GCC"},
            {"program_version", "0.1.0"},
            {"trials_run", m["trials"].size()},
            {"trial_wall_seconds", wall}};
  write_text(dir / "provenance.jsonl", p.dump() + "\n");
}

std::size_t CsvFile::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("no CSV column " + name);
}

CsvFile read_csv(const fs::path& path) {
  const std::string text = read_text(path);
  CsvFile out;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, first = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      if (first)
        out.header = row;
      else
        out.rows.push_back(row);
      first = false;
      row.clear();
    } else {
      field += c;
    }
  }
  return out;
}

CommandResult run_shell(const std::string& command) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out", err = tmp.path() / "err";
  const std::string full = fmt::format("{} >'{}' 2>'{}'", command, out.string(), err.string());
  const int raw = std::system(full.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

CommandResult run_mightysim(const std::vector<std::string>& args) {
  std::string cmd = std::string("'") + MIGHTYSIM_EXE + "'";
  for (const auto& a : args) {
    std::string q;
    for (const char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    cmd += " '" + q + "'";
  }
  return run_shell(cmd);
}

namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         p[3];
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::size_t png_ink_pixels(const fs::path& png, std::size_t* total) {
  const std::string data = read_text(png);
  const auto* d = reinterpret_cast<const unsigned char*>(data.data());
  static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (data.size() < 8 || std::memcmp(d, sig, 8) != 0)
    throw std::runtime_error(png.string() + ": not a PNG");
  std::uint32_t width = 0, height = 0;
  int depth = 0, colour = 0, interlace = 0;
  std::string idat;
  for (std::size_t pos = 8; pos + 12 <= data.size();) {
    const std::uint32_t len = be32(d + pos);
    const std::string type(data.data() + pos + 4, 4);
    const unsigned char* body = d + pos + 8;
    if (type == "IHDR") {
      width = be32(body);
      height = be32(body + 4);
      depth = body[8];
      colour = body[9];
      interlace = body[12];
    } else if (type == "IDAT") {
      idat.append(reinterpret_cast<const char*>(body), len);
    } else if (type == "IEND") {
      break;
    }
    pos += 12 + len;
  }
  if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0)
    throw std::runtime_error(
        fmt::format("{}: unsupported PNG (depth {}, colour {})", png.string(), depth, colour));
  const std::size_t bpp = colour == 6 ? 4 : 3;
  const std::size_t stride = width * bpp;
  std::vector<unsigned char> raw((stride + 1) * height);
  uLongf raw_len = raw.size();
  if (uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      raw_len != raw.size())
    throw std::runtime_error(png.string() + ": cannot inflate the image data");
  std::vector<unsigned char> prev(stride, 0), cur(stride);
  std::size_t ink = 0;
  for (std::uint32_t y = 0; y < height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* line = &raw[y * (stride + 1) + 1];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= bpp ? cur[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      int v = line[i];
      switch (filter) {
        case 0:
          break;
        case 1:
          v += a;
          break;
        case 2:
          v += b;
          break;
        case 3:
          v += (a + b) / 2;
          break;
        case 4:
          v += paeth(a, b, c);
          break;
        default:
          throw std::runtime_error(png.string() + ": bad PNG filter");
      }
      cur[i] = static_cast<unsigned char>(v);
    }
    for (std::uint32_t x = 0; x < width; ++x) {
      const unsigned char* p = &cur[x * bpp];
      const bool opaque = bpp == 3 || p[3] > 16;
      if (opaque && (p[0] < 235 || p[1] < 235 || p[2] < 235)) ++ink;
    }
    std::swap(prev, cur);
  }
  if (total) *total = static_cast<std::size_t>(width) * height;
  return ink;
}

std::vector<std::map<std::string, std::string>> svg_elements(const std::string& svg,
                                                             const std::string& tag,
                                                             const std::string& cls) {
  std::vector<std::map<std::string, std::string>> out;
  const std::regex element("<" + tag + "\\s([^>]*)>");
  const std::regex attr("([a-zA-Z_:][-a-zA-Z0-9_:]*)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[1];
    std::map<std::string, std::string> attrs;
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attr); a != std::sregex_iterator();
         ++a)
      attrs[(*a)[1]] = (*a)[2];
    if (attrs["class"] == cls) out.push_back(std::move(attrs));
  }
  return out;
}

namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// Splits a line into number and non-number tokens.
std::vector<std::string> tokens(const std::string& s) {
  static const std::regex num(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::vector<std::string> out;
  std::size_t last = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), num); it != std::sregex_iterator();
       ++it) {
    const auto pos = static_cast<std::size_t>(it->position());
    if (pos > last) out.push_back(s.substr(last, pos - last));
    out.push_back("#" + it->str());
    last = pos + it->length();
  }
  if (last < s.size()) out.push_back(s.substr(last));
  return out;
}

}  // namespace

std::string compare_texts(const std::string& expected, const std::string& actual, double rel) {
  const auto e = lines_of(expected), a = lines_of(actual);
  for (std::size_t i = 0; i < std::max(e.size(), a.size()); ++i) {
    const std::string el = i < e.size() ? e[i] : "<end>", al = i < a.size() ? a[i] : "<end>";
    if (el == al) continue;
    const auto et = tokens(el), at = tokens(al);
    bool same = et.size() == at.size();
    for (std::size_t j = 0; same && j < et.size(); ++j) {
      if (et[j] == at[j]) continue;
      if (et[j][0] != '#' || at[j][0] != '#') {
        same = false;
        break;
      }
      const double x = std::stod(et[j].substr(1)), y = std::stod(at[j].substr(1));
      same = std::fabs(x - y) <= rel * std::max({std::fabs(x), std::fabs(y), 1e-300});
    }
    if (!same) return fmt::format("line {}:\n  expected: {}\n  actual:   {}", i + 1, el, al);
  }
  return {};
}

std::string without_provenance(const std::string& report) {
  const auto b = report.find(reports::kProvenanceBegin);
  const auto e = report.find(reports::kProvenanceEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) return report;
  return report.substr(0, b) + report.substr(e);
}

}  // namespace mightysim::test
