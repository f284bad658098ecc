#include "support.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

extern char** environ;

namespace mightysim::slurm_test {

namespace {

fs::path scratch_root() {
  return fs::temp_directory_path() / fmt::format("mightysim_slurm_tests_{}", ::getpid());
}

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

Result run(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  static int counter = 0;
  fs::create_directories(scratch_root());
  const fs::path log = scratch_root() / fmt::format("run{}.log", counter++);
  std::vector<std::string> args(argv);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::vector<std::string> env_text(env);
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(env.begin(), env.end(), [&](const std::string& x) {
      return x.substr(0, x.find('=')) == name;
    });
    // A test run inside a Slurm job must not hand the job's variables to the tasks it starts.
    const bool slurm_job_variable = name.rfind("SLURM_", 0) == 0 && name != "SLURM_CONF";
    if (!replaced && !slurm_job_variable) env_text.push_back(entry);
  }
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0].c_str(), &actions, nullptr, cargs.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  Result r;
  if (rc != 0) {
    r.output = fmt::format("cannot start {}: {}", args[0], std::strerror(rc));
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.output = slurp(log);
  fs::remove(log);
  return r;
}

Result run_mightysim(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  std::vector<std::string> argv = {kBinary};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, env);
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string quick_config(int generations, const std::string& name) {
  std::string text = slurp(kSource / "configs" / "quick.ini");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "configs/quick.ini has no '" << from << "'";
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("generations = 20\n", fmt::format("generations = {}\n", generations));
  replace("name = quick\n", fmt::format("name = {}\n", name));
  return text;
}

std::map<std::string, std::string> result_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && name != "provenance.jsonl" && name.rfind("report/", 0) != 0 &&
        name.rfind("slurm/", 0) != 0)
      files[name] = slurp(e.path());
  }
  return files;
}

void expect_same_results(const fs::path& expected, const fs::path& found) {
  const auto a = result_files(expected), b = result_files(found);
  std::set<std::string> names;
  for (const auto& [k, v] : a) names.insert(k);
  for (const auto& [k, v] : b) names.insert(k);
  int differences = 0;
  for (const auto& n : names)
    if (!(a.count(n) && b.count(n) && a.at(n) == b.at(n)) && ++differences <= 5)
      ADD_FAILURE() << n << (a.count(n) ? "" : " missing in " + expected.string())
                    << (b.count(n) ? "" : " missing in " + found.string()) << " differs";
  EXPECT_EQ(differences, 0) << expected << " vs " << found;
  // manifest, study.csv, 9 trials x 4 files, 9 x 2 paper files, 9 + 1 lock files
  EXPECT_GT(a.size(), 60u) << expected;
}

std::vector<nlohmann::json> provenance(const fs::path& dir) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(slurp(dir / "provenance.jsonl"));
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

std::map<std::string, int> completed_trial_counts(const std::vector<nlohmann::json>& lines) {
  std::map<std::string, int> counts;
  for (const auto& line : lines)
    for (const auto& [trial, seconds] : line.at("trial_wall_seconds").items()) ++counts[trial];
  return counts;
}

std::vector<std::string> complete_trials(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir / "trials", ec)) return out;
  for (const auto& c : fs::directory_iterator(dir / "trials", ec))
    for (const auto& r : fs::directory_iterator(c.path(), ec))
      if (fs::exists(r.path() / "summary.json", ec))
        out.push_back(c.path().filename().string() + "/" + r.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string field(const std::string& record, const std::string& key) {
  const std::string needle = key + "=";
  std::size_t at = record.find(needle);
  while (at != std::string::npos && at > 0 && record[at - 1] != ' ')
    at = record.find(needle, at + 1);
  if (at == std::string::npos) return "";
  const auto start = at + needle.size();
  return record.substr(start, record.find(' ', start) - start);
}

}  // namespace mightysim::slurm_test
