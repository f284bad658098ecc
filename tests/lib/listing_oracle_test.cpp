// The listing profile against the listing itself: the listing's replay (MIGHTYSIM_ORACLE_DIR,
// by default ../shared/oracle/listing) runs the paper's Appendix A code on one weights file.
// Random weight files for delays 0, 1, 2 and scales 1, 3, 10 must give the same fitness and
// components under configs/listing.ini, and the same path to 1e-9 for at least the first 300 steps
// (docs/reproduction.md reports how far it agrees).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string capture(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int raw = pclose(pipe);
  if (status) *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return out;
}

std::map<std::string, std::string> fields(const std::string& line) {
  std::map<std::string, std::string> out;
  std::istringstream in(line);
  std::string token;
  while (in >> token)
    if (const auto eq = token.find('='); eq != std::string::npos)
      out[token.substr(0, eq)] = token.substr(eq + 1);
  return out;
}

std::vector<std::pair<double, double>> read_path(const fs::path& file, bool header) {
  std::ifstream in(file);
  std::string line;
  if (header) std::getline(in, line);
  std::vector<std::pair<double, double>> points;
  double x, y;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    if (row >> x >> y) points.emplace_back(x, y);
  }
  return points;
}

class ListingOracle : public ::testing::Test {
 protected:
  // The listing's folder: MIGHTYSIM_ORACLE_DIR (.ci/run sets it), by default
  // ../shared/oracle/listing beside the source tree. Set but missing is a failure; the test
  // skips only when the variable is unset and the default is missing (a clone outside this
  // project's CI; tests/allowed-skips.txt).
  static void SetUpTestSuite() {
    const char* given = std::getenv("MIGHTYSIM_ORACLE_DIR");
    const fs::path source =
        given ? fs::path(given)
              : fs::path(MIGHTYSIM_SOURCE_DIR) / ".." / "shared" / "oracle" / "listing";
    if (!fs::exists(source / "Makefile")) {
      if (given)
        setup_error_ = "MIGHTYSIM_ORACLE_DIR=" + source.string() + " holds no Makefile";
      else
        skip_reason_ = source.string() +
                       " is not beside the checkout and MIGHTYSIM_ORACLE_DIR "
                       "is unset";
      return;
    }
    work_ = fs::temp_directory_path() / ("mightysim_oracle_" + std::to_string(::getpid()));
    fs::create_directories(work_);
    int status = -1;
    const std::string log =
        capture("make -s -C '" + source.string() + "' O='" + work_.string() + "'", &status);
    if (status == 0)
      replay_ = work_ / "replay";
    else
      setup_error_ = "building replay failed:\n" + log;
  }
  static void TearDownTestSuite() {
    if (!work_.empty()) fs::remove_all(work_);
  }
  static inline fs::path work_, replay_;
  static inline std::string setup_error_, skip_reason_;
};

TEST_F(ListingOracle, EvaluateAgreesWithTheListingOnFitnessAndPath) {
  ASSERT_EQ(setup_error_, "");
  if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
  const std::string ours = std::string(MIGHTYSIM_BIN) + " evaluate --config '" +
                           (fs::path(MIGHTYSIM_SOURCE_DIR) / "configs" / "listing.ini").string() +
                           "'";
  int files = 0, moving = 0;
  for (int delay : {0, 1, 2})
    for (int scale : {1, 3, 10})
      for (int seed : {1, 2, 3}) {
        const std::string name =
            "d" + std::to_string(delay) + "s" + std::to_string(scale) + "n" + std::to_string(seed);
        const fs::path weights = work_ / (name + ".weights");
        int status = -1;
        capture(replay_.string() + " --random-weights " +
                    std::to_string(1000 * seed + 10 * delay + scale) + " --delay " +
                    std::to_string(delay) + " --scale " + std::to_string(scale) + " --out '" +
                    weights.string() + "'",
                &status);
        ASSERT_EQ(status, 0) << name;
        const fs::path their_path = work_ / (name + ".listing.tsv"),
                       our_path = work_ / (name + ".ours.tsv");
        auto theirs = fields(capture(
            replay_.string() + " '" + weights.string() + "' --path '" + their_path.string() + "'",
            &status));
        ASSERT_EQ(status, 0) << name;
        auto mine = fields(capture(
            ours + " --weights '" + weights.string() + "' --path '" + our_path.string() + "'",
            &status));
        ASSERT_EQ(status, 0) << name;
        // replay's `coverage` is the cell count (Hits); ours names it `cells`.
        EXPECT_EQ(mine["fitness"], theirs["fitness"]) << name;
        EXPECT_EQ(mine["cells"], theirs["coverage"]) << name;
        for (const char* key : {"coverage_bonus", "charge_bonus", "steps_coverage", "steps_charge"})
          EXPECT_EQ(mine[key], theirs[key]) << name << " " << key;
        const auto a = read_path(their_path, false), b = read_path(our_path, true);
        ASSERT_EQ(a.size(), b.size()) << name;
        ASSERT_GE(a.size(), 300u);
        for (std::size_t i = 0; i < 300; ++i) {
          ASSERT_NEAR(a[i].first, b[i].first, 1e-9) << name << " step " << i;
          ASSERT_NEAR(a[i].second, b[i].second, 1e-9) << name << " step " << i;
        }
        ++files;
        if (std::stoi(theirs["coverage"]) > 4) ++moving;
      }
  EXPECT_EQ(files, 27);
  EXPECT_GE(moving, 5) << "the random controllers should include some that explore";
}

}  // namespace
