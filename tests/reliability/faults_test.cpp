// Fault tests of `mightysim study` (docs/reliability.md): kill -9 at random moments then resume,
// an output path that names a regular file, a write that fails partway (RLIMIT_FSIZE, as
// `ulimit -f`), and two studies at once on the same trials with a kill -9 in between.
#include <gtest/gtest.h>
#include <sys/file.h>

#include <cstdlib>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

using namespace mightysim::reliability;
using V = std::vector<std::string>;

// Short trials (milliseconds each in Release) and a study small enough for the sanitizer pass.
const V kTiny = {"--fitness.coverage_steps", "200", "--fitness.charge_steps", "200",
                 "--pso.generations",        "5",   "--study.runs",           "3"};
// Many generations and short paths: study.csv is the largest file of the folder.
const V kWrite = {"--fitness.coverage_steps", "50", "--fitness.charge_steps", "50",
                  "--pso.generations",        "60", "--study.runs",           "3"};
// Trials long enough (tens of milliseconds) for kills to land in the middle of the study.
const V kSlower = {"--fitness.coverage_steps", "300", "--fitness.charge_steps", "300",
                   "--pso.generations",        "120", "--study.runs",           "3"};

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// Every file of a results folder but provenance.jsonl and report/ (whose provenance lines
// differ by design), by relative path.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && e.path().filename() != "provenance.jsonl" &&
        name.rfind("report/", 0) != 0)
      files[name] = slurp(e.path());
  }
  return files;
}

void expect_same_tree(const fs::path& expected, const fs::path& found) {
  const auto a = tree(expected), b = tree(found);
  std::set<std::string> names;
  for (const auto& [k, v] : a) names.insert(k);
  for (const auto& [k, v] : b) names.insert(k);
  int differences = 0;
  for (const auto& n : names)
    if (!(a.count(n) && b.count(n) && a.at(n) == b.at(n)) && ++differences <= 5)
      ADD_FAILURE() << n << (a.count(n) ? "" : " missing in " + expected.string())
                    << (b.count(n) ? "" : " missing in " + found.string()) << " differs";
  EXPECT_EQ(differences, 0) << expected << " vs " << found;
  EXPECT_GT(a.size(), 30u);
}

std::vector<fs::path> complete_trial_dirs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::exists(dir / "trials", ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir / "trials", ec))
    if (e.path().filename() == "summary.json") out.push_back(e.path().parent_path());
  return out;
}

// True when some process holds the flock on `path`.
bool lock_held(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases it if we got it
  return held;
}

// Lock files of the folder that some process holds.
std::vector<std::string> held_locks(const fs::path& dir) {
  std::vector<std::string> held;
  std::error_code ec;
  if (!fs::exists(dir / "locks", ec)) return held;
  for (const auto& e : fs::recursive_directory_iterator(dir / "locks", ec))
    if (e.is_regular_file() && lock_held(e.path())) held.push_back(e.path().string());
  return held;
}

void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

double g_reference_seconds = 0;  // wall time of the uninterrupted run of kSlower

const fs::path& slower_reference() {
  static const fs::path dir = [] {
    const fs::path d = scratch("slower_reference");
    const Result r = run(V{"study", "--out", d.string(), "--quiet", "--threads", "2"} + kSlower);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    g_reference_seconds = r.wall_seconds;
    return d;
  }();
  return dir;
}

const fs::path& write_reference() {
  static const fs::path dir = [] {
    const fs::path d = scratch("write_reference");
    const Result r = run(V{"study", "--out", d.string(), "--quiet", "--threads", "1"} + kWrite);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    return d;
  }();
  return dir;
}

// ---- kill -9 at random moments, resume each time ----

TEST(StudyFaultsLong, KillNineAtRandomMomentsThenResumeGivesIdenticalFiles) {
  const fs::path& expected = slower_reference();
  const std::map<std::string, std::string> expected_files = tree(expected);
  // The moments are random; MIGHTYSIM_KILL_SEED repeats a failing schedule.
  std::uint64_t seed = std::random_device{}();
  if (const char* s = std::getenv("MIGHTYSIM_KILL_SEED")) seed = std::strtoull(s, nullptr, 10);
  std::mt19937_64 rng(seed);
  // Kill moments within the time an uninterrupted run takes, whatever the engine's speed.
  const int span_ms = std::max(20, static_cast<int>(g_reference_seconds * 900));
  std::uniform_int_distribution<int> delay_ms(1, span_ms);
  SCOPED_TRACE(fmt::format("MIGHTYSIM_KILL_SEED={}; delays 1 to {} ms", seed, span_ms));

  const fs::path dir = scratch("random_kills");
  int kills = 0;
  for (int round = 0; round < 6; ++round) {
    const bool started = fs::exists(dir / "manifest.json");
    const V args = started
                       ? V{"study", "--resume", dir.string(), "--threads", "2", "--quiet"}
                       : V{"study", "--out", dir.string(), "--threads", "2", "--quiet"} + kSlower;
    const int ms = delay_ms(rng);
    SCOPED_TRACE(fmt::format("round {}: kill after {} ms", round, ms));
    const Child child = spawn(args, scratch_root() / fmt::format("kill{}.log", round));
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(child.pid, SIGKILL);
    const Result r = wait_for(child);
    if (r.signal == SIGKILL) {
      ++kills;
    } else {
      EXPECT_EQ(r.exit_code, 0) << r.describe();  // it finished before the kill
    }
    // The kernel dropped every lock of the dead process: none is stale.
    EXPECT_TRUE(held_locks(dir).empty()) << held_locks(dir)[0];
    // Every trial marked complete is complete and exactly as in the uninterrupted run.
    for (const fs::path& trial : complete_trial_dirs(dir))
      for (const char* file :
           {"summary.json", "generations.csv", "best.weights", "best_path.tsv"}) {
        const std::string rel = fs::relative(trial / file, dir).string();
        ASSERT_TRUE(expected_files.count(rel)) << rel;
        EXPECT_EQ(slurp(trial / file), expected_files.at(rel)) << rel << " after a kill";
      }
  }
  EXPECT_GE(kills, 3) << "most runs should have been killed mid-study";
  const Result r = run(V{"study", fs::exists(dir / "manifest.json") ? "--resume" : "--out",
                         dir.string(), "--threads", "2", "--quiet"} +
                       (fs::exists(dir / "manifest.json") ? V{} : kSlower));
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  expect_same_tree(expected, dir);
  expect_no_temporaries(dir);
}

// ---- an output path that cannot be written: refused before any work ----

TEST(StudyFaults, OutputPathNamingARegularFileIsRefusedBeforeAnyWork) {
  const fs::path dir = scratch("regular_file");
  fs::create_directories(dir);
  const fs::path file = dir / "not_a_folder";
  std::ofstream(file) << "keep me\n";
  const fs::path results =
      copy_to_scratch(fs::path(kSource) / "tests/data/results-small", "regular_file_results");
  const std::vector<V> commands = {
      V{"study", "--out", file.string(), "--quiet"} + kTiny,
      V{"study", "--out", (file / "sub").string(), "--quiet"} + kTiny,
      V{"train", "--out", file.string(), "--generations", "2"},
      V{"report", results.string(), "--out", file.string()},
      V{"merge", results.string(), "--out", file.string()},
  };
  for (const V& args : commands) {
    SCOPED_TRACE(args[0] + " " + args[1] + " " + args[2]);
    const Result r = run(args, {}, std::chrono::seconds(60));
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("error:"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    EXPECT_LT(r.wall_seconds, 20.0) << "work started before the check";
    EXPECT_EQ(slurp(file), "keep me\n");
  }
  EXPECT_FALSE(fs::exists(results / "report")) << "the report was written before the check";
}

// ---- a write that fails partway: clear error, finished trials kept ----

TEST(StudyFaults, AWriteThatFailsPartwayIsReportedAndFinishedTrialsAreKept) {
  const fs::path& expected = write_reference();
  // study.csv is the largest file (9 trials x 61 rows); the trial files and the manifest are
  // smaller. A file-size limit between them lets every trial finish and fails study.csv partway.
  const auto size = [&](const char* name) { return fs::file_size(expected / name); };
  std::uintmax_t largest_other = size("manifest.json");
  for (const auto& e : fs::recursive_directory_iterator(expected / "trials"))
    if (e.is_regular_file()) largest_other = std::max(largest_other, e.file_size());
  ASSERT_GT(size("study.csv"), largest_other + 512);
  const rlim_t limit = static_cast<rlim_t>((largest_other + size("study.csv")) / 2);

  const fs::path dir = scratch("file_size_limit");
  SpawnOptions options;
  options.file_size_limit = limit;
  Result r = run(V{"study", "--out", dir.string(), "--quiet", "--threads", "1"} + kWrite, options);
  EXPECT_EQ(r.signal, 0) << "killed by a signal (SIGXFSZ not ignored?) " << r.describe();
  EXPECT_NE(r.exit_code, 0) << r.describe();
  EXPECT_NE(r.exit_code, -1) << r.describe();
  EXPECT_NE(r.output.find("study.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  // Every trial finished before the failing write and is kept, byte for byte.
  const auto finished = complete_trial_dirs(dir);
  EXPECT_EQ(finished.size(), 9u);
  const auto expected_files = tree(expected);
  for (const fs::path& trial : finished)
    for (const char* file : {"summary.json", "generations.csv", "best.weights", "best_path.tsv"}) {
      const std::string rel = fs::relative(trial / file, dir).string();
      EXPECT_EQ(slurp(trial / file), expected_files.at(rel)) << rel;
    }
  EXPECT_FALSE(fs::exists(dir / "study.csv")) << "a half-written study.csv was left";
  expect_no_temporaries(dir);

  // Without the limit, a resume finishes the folder: identical to an uninterrupted run.
  r = run(V{"study", "--resume", dir.string(), "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  expect_same_tree(expected, dir);

  // A limit below the manifest's size: refused before any trial runs.
  const fs::path dir2 = scratch("file_size_limit_manifest");
  options.file_size_limit = 1024;
  r = run(V{"study", "--out", dir2.string(), "--quiet"} + kTiny, options);
  EXPECT_EQ(r.signal, 0) << r.describe();
  EXPECT_NE(r.exit_code, 0) << r.describe();
  EXPECT_NE(r.output.find("manifest.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_TRUE(complete_trial_dirs(dir2).empty());
}

// ---- two studies at once on the same trials; kill -9 leaves no stale lock ----

TEST(StudyFaults, TwoStudiesAtOnceOneRefusesAndKillNineLeavesNoStaleLock) {
  const fs::path dir = scratch("two_at_once");
  const V config = {"--fitness.coverage_steps", "300", "--fitness.charge_steps", "300",
                    "--pso.generations",        "30",  "--study.runs",           "3"};
  const Child a = spawn(V{"study", "--out", dir.string(), "--threads", "1", "--quiet"} + config,
                        scratch_root() / "two_at_once_a.log");
  // Wait until A holds a trial's lock.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::vector<std::string> held;
  while ((held = held_locks(dir)).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(held.empty()) << "the first study never took a lock";

  // B with another config on the same folder: refused, nothing run.
  Result b = run(V{"study", "--out", dir.string(), "--quiet", "--pso.w", "0.5"} + config);
  EXPECT_EQ(b.exit_code, 2) << b.describe();
  EXPECT_NE(b.output.find("different study"), std::string::npos) << b.output;

  ::kill(a.pid, SIGKILL);
  const Result ra = wait_for(a);
  ASSERT_EQ(ra.signal, SIGKILL) << "the first study ended before the kill: " << ra.describe();
  // No stale lock: every lock file can be taken at once.
  EXPECT_TRUE(held_locks(dir).empty());
  for (const auto& path : held) EXPECT_FALSE(lock_held(path)) << path;

  // B with the same config takes over the dead process's trials and finishes the study.
  b = run(V{"study", "--out", dir.string(), "--quiet", "--threads", "2", "--no-report"} + config,
          {}, std::chrono::seconds(300));
  ASSERT_EQ(b.exit_code, 0) << b.describe();
  EXPECT_EQ(complete_trial_dirs(dir).size(), 9u);
  expect_no_temporaries(dir);
}

}  // namespace
