#pragma once
// Helpers of the report tests: temporary folders, hand-made results folders, the CLI, CSV and
// SVG parsing and PNG decoding.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mightysim::test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A results folder that follows the contract (docs/formats.md), with synthetic, deterministic
// trials: gbest curves that never decrease, condition i drifting upwards by `drift * i`.
struct FakeStudy {
  std::vector<std::string> conditions = {"ff", "td1"};
  int runs = 5;
  int generations = 30;
  std::uint64_t seed = 1;
  double drift = 0;
  int improve_until = -1;  // the last generation whose gbest may improve; -1: every one
  std::map<std::string, std::string> config;  // keys added to (or replacing) the base config
  // Set: a results folder of format 2, each summary.json with this fitness_max and a replay
  // equal to the recorded result, and a best_cells.tsv without cells. Unset: format 1.
  std::optional<double> fitness_max;
};
void write_fake_study(const fs::path& dir, const FakeStudy& study);

std::string read_text(const fs::path& path);
void write_text(const fs::path& path, const std::string& text);

struct CsvFile {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const;  // throws when absent
};
CsvFile read_csv(const fs::path& path);

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};
// Runs the mightysim binary with `args` (shell-quoted here).
CommandResult run_mightysim(const std::vector<std::string>& args);
CommandResult run_shell(const std::string& command);

// Pixels of an 8-bit RGB/RGBA PNG that are not (near) white or transparent; throws for a PNG
// it cannot decode. `total` receives width * height.
std::size_t png_ink_pixels(const fs::path& png, std::size_t* total = nullptr);

// Every `<TAG ... attr="value" ...>` of a class in an SVG, as attribute maps.
std::vector<std::map<std::string, std::string>> svg_elements(const std::string& svg,
                                                             const std::string& tag,
                                                             const std::string& cls);

// Compares two texts line by line; numbers in differing lines may differ by `rel` relatively.
// Returns an empty string when they agree, else the first difference.
std::string compare_texts(const std::string& expected, const std::string& actual,
                          double rel = 1e-9);

// report.md without the lines between the provenance markers.
std::string without_provenance(const std::string& report);

}  // namespace mightysim::test
