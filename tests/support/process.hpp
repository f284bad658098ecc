#pragma once
// Runs the real mightysim binary as a child process for the end-to-end tests (tests/study,
// tests/reliability): with a timeout (a hang is killed and reported), extra environment
// variables (MIGHTYSIM_FAULT), optional resource limits (RLIMIT_FSIZE), and the child's exit
// status, signal, core-dump flag, peak resident memory (wait4) and wall time. Scratch folders
// live under scratch_root(), removed when the test program ends.
#include <fcntl.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace mightysim::test_support {

namespace fs = std::filesystem;

inline const std::string kBinary = MIGHTYSIM_BINARY;
inline const std::string kSource = MIGHTYSIM_SOURCE_DIR;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch folder of this test process, removed by ScratchCleanup at the end.
inline fs::path scratch_root() {
  return fs::temp_directory_path() / fmt::format("mightysim_test_{}", ::getpid());
}
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
inline const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

inline fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

struct SpawnOptions {
  std::string program;                    // empty: mightysim; else a program found on PATH
  fs::path cwd;                           // empty: the test's
  std::optional<rlim_t> file_size_limit;  // RLIMIT_FSIZE in bytes (ulimit -f)
  std::vector<std::string> env;           // NAME=VALUE added to the environment
};

struct Child {
  pid_t pid = -1;
  fs::path log;
};

// Starts `mightysim ARGS...` (or `PROGRAM ARGS...`) with stdout and stderr into `log`. SIGXFSZ and
// SIGPIPE get their default action in the child, as under a plain shell, so the program has to deal
// with them. The test's own SLURM_* and MIGHTYSIM_FAULT variables are not passed on.
inline Child spawn(const std::vector<std::string>& args, const fs::path& log,
                   const SpawnOptions& options = {}) {
  std::vector<std::string> full = {options.program.empty() ? kBinary : options.program};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text = options.env;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    if (entry.rfind("SLURM_", 0) != 0 && entry.rfind("MIGHTYSIM_FAULT=", 0) != 0)
      env_text.push_back(entry);
  }
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::signal(SIGXFSZ, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(126);
    if (options.file_size_limit) {
      const rlimit limit{*options.file_size_limit, *options.file_size_limit};
      if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    }
    if (options.program.empty())
      ::execve(kBinary.c_str(), argv.data(), envp.data());
    else
      ::execvpe(options.program.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  return {pid, log};
}

struct Result {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;      // the signal that ended it, 0 for a normal exit
  bool core_dumped = false;
  bool timed_out = false;
  long max_rss_kb = 0;
  double wall_seconds = 0;
  std::string output;  // stdout and stderr
  std::string describe() const {
    return fmt::format("exit {} signal {}{}{}, {:.2f} s, {} kB; output:\n{}", exit_code, signal,
                       core_dumped ? " (core dumped)" : "", timed_out ? " (TIMED OUT: a hang)" : "",
                       wall_seconds, max_rss_kb, output);
  }
};

// Waits for the child; after `timeout` it is killed with SIGKILL and reported as a hang.
inline Result wait_for(
    const Child& child, std::chrono::seconds timeout = std::chrono::seconds(120),
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now()) {
  Result r;
  const auto deadline = started + timeout;
  int status = 0;
  rusage usage{};
  while (true) {
    const pid_t done = ::wait4(child.pid, &status, WNOHANG, &usage);
    if (done == child.pid) break;
    if (done < 0) return r;
    if (std::chrono::steady_clock::now() > deadline && !r.timed_out) {
      r.timed_out = true;
      ::kill(child.pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  r.max_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.core_dumped = WCOREDUMP(status);
  }
  r.output = slurp(child.log);
  return r;
}

// A log file of its own for each child.
inline fs::path next_log() {
  static std::atomic<int> counter = 0;
  const fs::path log = scratch_root() / fmt::format("run{}.log", counter++);
  fs::create_directories(log.parent_path());
  return log;
}

inline Child spawn(const std::vector<std::string>& args, const SpawnOptions& options = {}) {
  return spawn(args, next_log(), options);
}

inline Result run(const std::vector<std::string>& args, const SpawnOptions& options = {},
                  std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto started = std::chrono::steady_clock::now();
  return wait_for(spawn(args, next_log(), options), timeout, started);
}

// Waits until `path` exists (an event, polled each millisecond) or `timeout` passes; false then.
inline bool wait_for_file(const fs::path& path,
                          std::chrono::seconds timeout = std::chrono::seconds(300)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::error_code ec;
  while (!fs::exists(path, ec)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// True once no signal sent to the process `pid` as a whole is pending any more: its handler
// has been entered (/proc/PID/status, ShdPnd). False if the process is gone.
inline bool wait_until_signal_delivered(pid_t pid,
                                        std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream status(fmt::format("/proc/{}/status", pid));
    if (!status) return false;
    for (std::string line; std::getline(status, line);)
      if (line.rfind("ShdPnd:", 0) == 0 &&
          line.find_first_not_of("0", line.find_first_not_of(" \t", 7)) == std::string::npos)
        return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

inline std::vector<std::string> operator+(std::vector<std::string> a,
                                          const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Copies a folder of the (possibly read-only) source tree into scratch space.
inline fs::path copy_to_scratch(const fs::path& from, const std::string& name) {
  const fs::path to = scratch(name);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

}  // namespace mightysim::test_support
