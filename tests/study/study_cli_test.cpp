// End-to-end tests of `mightysim study` and `mightysim merge`, run as separate processes.
#include <fcntl.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

using V = std::vector<std::string>;
const std::string kBinary = MIGHTYSIM_BINARY;
const std::string kSource = MIGHTYSIM_SOURCE_DIR;
// Tiny budgets: a trial takes milliseconds.
const std::vector<std::string> kTiny = {
    "--fitness.coverage_steps", "200", "--fitness.charge_steps", "200",
    "--pso.generations",        "5",   "--study.runs",           "3"};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("mightysim_study_cli_{}", ::getpid()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

pid_t spawn(const std::vector<std::string>& args, const fs::path& log,
            const std::vector<std::string>& env = {}) {
  std::vector<std::string> full = {kBinary};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text(env);
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("SLURM_", 0) != 0) env_text.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, kBinary.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "cannot start " << kBinary;
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

Result run(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  static int counter = 0;
  const fs::path log = fs::temp_directory_path() /
                       fmt::format("mightysim_study_cli_{}_{}.log", ::getpid(), counter++);
  Result r;
  r.status = wait_for(spawn(args, log, env));
  r.output = slurp(log);
  fs::remove(log);
  return r;
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Every file of a results folder but provenance.jsonl and the report (whose provenance lines
// differ by design; the report tests compare reports), by relative path.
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
  for (const auto& n : names) {
    const bool same = a.count(n) && b.count(n) && a.at(n) == b.at(n);
    if (!same && ++differences <= 5)
      ADD_FAILURE() << n << (a.count(n) ? "" : " missing in " + expected.string())
                    << (b.count(n) ? "" : " missing in " + found.string()) << " differs";
  }
  EXPECT_EQ(differences, 0) << expected << " vs " << found;
  EXPECT_GT(a.size(), 30u);
}

int complete_trials(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  if (!fs::exists(dir / "trials", ec)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "trials", ec))
    if (e.path().filename() == "summary.json") ++n;
  return n;
}

std::vector<nlohmann::json> provenance(const fs::path& dir) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(slurp(dir / "provenance.jsonl"));
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// Removes the scratch folders when the suite ends.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / fmt::format("mightysim_study_cli_{}", ::getpid()),
                   ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// The reference: one uninterrupted single-threaded run of the tiny study.
const fs::path& reference() {
  static const fs::path dir = [] {
    const fs::path d = scratch("reference");
    const Result r = run(V{"study", "--out", d.string(), "--threads", "1", "--quiet"} + kTiny);
    EXPECT_EQ(r.status, 0) << r.output;
    return d;
  }();
  return dir;
}

// ---- bad input: exit 2, a message naming file/key/value, nothing written ----

void expect_refused(const std::string& ini, const std::vector<std::string>& expected_parts,
                    const std::vector<std::string>& extra = {}) {
  const fs::path dir = scratch("refused");
  const fs::path config = dir.string() + ".ini";
  std::ofstream(config) << ini;
  const Result r =
      run(V{"study", "--config", config.string(), "--out", dir.string(), "--quiet"} + extra);
  EXPECT_EQ(r.status, 2) << ini << "\n" << r.output;
  EXPECT_NE(r.output.find("mightysim study: error:"), std::string::npos) << r.output;
  for (const auto& part : expected_parts)
    EXPECT_NE(r.output.find(part), std::string::npos) << ini << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir)) << "a refused study wrote " << dir;
}

TEST(StudyCli, BadConfigsExit2AndWriteNothing) {
  expect_refused("[pso]\nfoo = 1\n", {"refused.ini:2", "pso.foo"});
  expect_refused("[pso]\nw = abc\n", {"refused.ini:2", "pso.w", "abc"});
  expect_refused("[pso]\nw = 2\n", {"refused.ini:2", "pso.w", "2"});
  expect_refused("[pso]\nc1 = -1\n", {"refused.ini:2", "pso.c1"});
  expect_refused("[pso]\nparticles = 0\n", {"refused.ini:2", "pso.particles"});
  expect_refused("[network]\nhidden = 0\n", {"refused.ini:2", "network.hidden"});
  expect_refused("[world]\nwidth = -1\n", {"refused.ini:2", "world.width", "-1"});
  expect_refused("[world]\ncharger = 90 90 120 120\n", {"refused.ini:2", "world.charger", "120"});
  expect_refused("[world]\nstart = 150 10 0\n", {"refused.ini:2", "world.start", "150"});
  expect_refused("[world]\nobstacle = 200 200 300 300\n",
                 {"refused.ini:2", "world.obstacle", "300"});
  expect_refused("", {"refused.ini", "empty"});
  expect_refused("[study]\ncondition = a network.delay=1\n",
                 {"refused.ini:2", "study.condition", "':'"});
  expect_refused("[study]\ncondition = a: network.delay=1\ncondition = a: network.delay=2\n",
                 {"refused.ini:3", "duplicate condition name 'a'"});
  expect_refused("[study]\ncondition = a: pso.nope=1\n",
                 {"refused.ini:2", "unknown key 'pso.nope'"});
  expect_refused("[study]\ncondition = a: network.hidden=0\n",
                 {"refused.ini:2", "condition 'a'", "network.hidden"});
  expect_refused("[study]\nruns = 0\n", {"refused.ini:2", "study.runs"});
  expect_refused("[pso]\nw = 0.5\n", {"command line", "pso.c2"}, {"--pso.c2", "-2"});
  expect_refused("[pso]\nw = 0.5\n", {"--shard"}, {"--shard", "4/3"});
  expect_refused("[pso]\nw = 0.5\n", {"--threads"}, {"--threads", "0"});

  const fs::path dir = scratch("missing");
  const Result r = run(V{"study", "--config", "/nonexistent/x.ini", "--out", dir.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent/x.ini"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(StudyCli, HelpListsEveryOptionWithDefaultAndRange) {
  const Result r = run(V{"study", "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* part :
       {"--study.runs", "--study.condition", "--study.seed", "--pso.w", "--world.obstacle",
        "--fitness.coverage_steps", "--threads", "--shard", "--resume", "--no-report", "[0, 2)"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part;
}

// ---- determinism ----

TEST(StudyCliLong, TwoThreadsGiveTheSameFilesAsOne) {
  const fs::path dir = scratch("two_threads");
  const Result r = run(V{"study", "--out", dir.string(), "--threads", "2", "--no-report"} + kTiny);
  ASSERT_EQ(r.status, 0) << r.output;
  expect_same_tree(reference(), dir);
  const auto p = provenance(dir);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0]["threads"], 2);
  EXPECT_EQ(p[0]["trials_run"], 9);
  // study.csv: condition, run, generation rows in manifest order.
  std::istringstream csv(slurp(dir / "study.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "condition,run,generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,"
            "population_best");
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("ff,0,0,", 0), 0u) << line;
  int rows = 1;
  std::string last;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, 9 * 6);
  EXPECT_EQ(last.rfind("td2,2,5,", 0), 0u) << last;
}

TEST(StudyCliLong, ShardsAsSeparateProcessesMatchOneRun) {
  // Into one shared folder, all at once.
  const fs::path shared = scratch("shards_shared");
  std::vector<pid_t> pids;
  for (int i = 1; i <= 3; ++i)
    pids.push_back(spawn(
        V{"study", "--out", shared.string(), "--shard", fmt::format("{}/3", i), "--threads", "1"} +
            kTiny,
        shared.string() + fmt::format(".{}.log", i)));
  for (const pid_t pid : pids) EXPECT_EQ(wait_for(pid), 0);
  expect_same_tree(reference(), shared);
  EXPECT_EQ(provenance(shared).size(), 3u);

  // Into separate folders (shard 2 from the Slurm job-array variables), then merged.
  std::vector<std::string> parts;
  for (int i = 1; i <= 3; ++i) {
    const fs::path part = scratch(fmt::format("shard{}", i));
    parts.push_back(part.string());
    const std::vector<std::string> env =
        i == 2 ? std::vector<std::string>{"SLURM_ARRAY_TASK_ID=11", "SLURM_ARRAY_TASK_MIN=10",
                                          "SLURM_ARRAY_TASK_COUNT=3"}
               : std::vector<std::string>{};
    const std::vector<std::string> shard =
        i == 2 ? std::vector<std::string>{}
               : std::vector<std::string>{"--shard", fmt::format("{}/3", i)};
    const Result r = run(V{"study", "--out", part.string(), "--quiet"} + shard + kTiny, env);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(complete_trials(part), 3);
    EXPECT_EQ(provenance(part)[0]["shard"], fmt::format("{}/3", i));
  }
  const fs::path merged = scratch("merged");
  const Result m = run(V{"merge", parts[0], parts[1], parts[2], "--out", merged.string()});
  ASSERT_EQ(m.status, 0) << m.output;
  expect_same_tree(reference(), merged);
  const auto p = provenance(merged);
  ASSERT_EQ(p.size(), 4u);  // the three shards' lines, then the merge
  EXPECT_EQ(p.back()["command"], "merge");

  // Refusals: a trial twice, trials missing, another study, an existing --out.
  const auto refused = [](const std::vector<std::string>& args, const std::string& part) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
  };
  refused(V{"merge", parts[0], parts[1], parts[2], parts[0], "--out", scratch("m1").string()},
          "more than one input");
  refused(V{"merge", parts[0], parts[1], "--out", scratch("m2").string()}, "complete in no input");
  const fs::path other = scratch("other_study");
  ASSERT_EQ(
      run(V{"study", "--out", other.string(), "--quiet", "--shard", "1/3", "--study.seed", "2"} +
          kTiny)
          .status,
      0);
  refused(V{"merge", other.string(), parts[1], parts[2], "--out", scratch("m3").string()},
          "config_hash");
  refused(V{"merge", parts[0], parts[1], parts[2], "--out", merged.string()},
          "already holds a study");
  EXPECT_FALSE(fs::exists(scratch("m1")));
}

// ---- nothing lost ----

TEST(StudyCliLong, KillNineThenResumeGivesIdenticalFiles) {
  // Longer trials than the reference so that the kills land mid-study.
  const std::vector<std::string> slower = {
      "--fitness.coverage_steps", "300", "--fitness.charge_steps", "300",
      "--pso.generations",        "40",  "--study.runs",           "3"};
  const fs::path expected = scratch("kill_reference");
  ASSERT_EQ(
      run(V{"study", "--out", expected.string(), "--quiet", "--threads", "2"} + slower).status, 0);

  const fs::path dir = scratch("killed");
  const fs::path log = dir.string() + ".log";
  // First kill once two trials are complete, then kill each resume at a different moment.
  pid_t pid = spawn(V{"study", "--out", dir.string(), "--threads", "2"} + slower, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (complete_trials(dir) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  const int after_first_kill = complete_trials(dir);
  EXPECT_LT(after_first_kill, 9) << "the study finished before the kill; make the trials longer";
  for (const int delay_ms : {15, 40}) {
    pid = spawn(V{"study", "--resume", dir.string(), "--threads", "2"}, log);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    wait_for(pid);
  }
  // A clean stop with SIGINT keeps the finished trials and says how to continue.
  pid = spawn(V{"study", "--resume", dir.string(), "--threads", "1"}, log);
  const int before = complete_trials(dir);
  while (complete_trials(dir) == before && complete_trials(dir) < 9 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGINT);
  const int sigint_status = wait_for(pid);
  if (complete_trials(dir) < 9) {
    EXPECT_EQ(sigint_status, 130);
    EXPECT_NE(slurp(log).find("--resume"), std::string::npos) << slurp(log);
    EXPECT_EQ(provenance(dir).back()["status"], "interrupted");
  }
  const Result r = run(V{"study", "--resume", dir.string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.output;
  expect_same_tree(expected, dir);
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  // A resume of a complete study runs nothing.
  const Result again = run(V{"study", "--resume", dir.string()});
  EXPECT_EQ(again.status, 0);
  EXPECT_EQ(provenance(dir).back()["trials_run"], 0);
}

TEST(StudyCliLong, ResumeRefusesAnotherConfigOrVersion) {
  const fs::path dir = scratch("resume_refusals");
  ASSERT_EQ(run(V{"study", "--out", dir.string(), "--quiet"} + kTiny).status, 0);
  Result r = run(V{"study", "--resume", dir.string(), "--pso.generations", "6"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("pso.generations"), std::string::npos) << r.output;
  r = run(V{"study", "--resume", dir.string(), "--quiet"} + kTiny);  // the same values: accepted
  EXPECT_EQ(r.status, 0) << r.output;
  // --out on a folder holding another study.
  r = run(V{"study", "--out", dir.string(), "--pso.w", "0.5"} + kTiny);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("different study"), std::string::npos) << r.output;
  // Not a results folder.
  r = run(V{"study", "--resume", scratch("nothing").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("manifest.json"), std::string::npos) << r.output;
  // Another program version.
  std::string manifest = slurp(dir / "manifest.json");
  const std::string version = "\"program_version\": \"";
  const auto at = manifest.find(version) + version.size();
  manifest.replace(at, manifest.find('"', at) - at, "0.0.0-old");
  std::ofstream(dir / "manifest.json") << manifest;
  r = run(V{"study", "--resume", dir.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("0.0.0-old"), std::string::npos) << r.output;
}

TEST(StudyCliLong, TwoProcessesOnOneFolderNeverRunATrialTwice) {
  const std::vector<std::string> slower = {
      "--fitness.coverage_steps", "300", "--fitness.charge_steps", "300",
      "--pso.generations",        "20",  "--study.runs",           "3"};
  const fs::path expected = scratch("concurrent_reference");
  ASSERT_EQ(run(V{"study", "--out", expected.string(), "--quiet"} + slower).status, 0);
  const fs::path dir = scratch("concurrent");
  const pid_t a =
      spawn(V{"study", "--out", dir.string(), "--threads", "1"} + slower, dir.string() + ".a.log");
  const pid_t b =
      spawn(V{"study", "--out", dir.string(), "--threads", "1"} + slower, dir.string() + ".b.log");
  EXPECT_EQ(wait_for(a), 0) << slurp(dir.string() + ".a.log");
  EXPECT_EQ(wait_for(b), 0) << slurp(dir.string() + ".b.log");
  std::set<std::string> seen;
  int runs = 0;
  for (const auto& line : provenance(dir))
    for (const auto& [trial, seconds] : line["trial_wall_seconds"].items()) {
      EXPECT_TRUE(seen.insert(trial).second) << trial << " ran twice";
      ++runs;
    }
  EXPECT_EQ(runs, 9);
  expect_same_tree(expected, dir);
}

TEST(StudyCliLong, QuickIniEndToEnd) {
  const fs::path dir = scratch("quick");
  const Result r = run(V{"study", "--config", kSource + "/configs/quick.ini", "--out", dir.string(),
                         "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.output;
  const auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  EXPECT_EQ(manifest["study"]["name"], "quick");
  EXPECT_EQ(manifest["conditions"].size(), 3u);
  const int runs = manifest["study"]["runs"];
  const int generations = std::stoi(manifest["base_config"]["pso.generations"].get<std::string>());
  EXPECT_EQ(complete_trials(dir), 3 * runs);
  for (int d = 0; d < 3; ++d) {
    const std::string c = d == 0 ? "ff" : fmt::format("td{}", d);
    for (int k = 0; k < runs; ++k) {
      const std::string fitness = slurp(dir / "paper" / c / fmt::format("run{}d{}.txt", k, d));
      EXPECT_EQ(std::count(fitness.begin(), fitness.end(), '\n'), generations + 1);
      EXPECT_TRUE(fs::exists(dir / "paper" / c / fmt::format("r{}besthist{}.txt", k, d)));
      const auto summary = nlohmann::json::parse(
          slurp(dir / "trials" / c / fmt::format("run{}", k) / "summary.json"));
      EXPECT_EQ(summary["seed"], manifest["trials"][d * runs + k]["seed"]);
    }
  }
  const std::string csv = slurp(dir / "study.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * runs * (generations + 1));
}

}  // namespace
