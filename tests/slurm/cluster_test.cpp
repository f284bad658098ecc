// `mightysim slurm` against a real Slurm: the private single-node cluster that
// scripts/slurm-local.sh starts (the CTest fixture slurm_cluster, label `slurm`). Every test
// submits the scripts `mightysim slurm` wrote, waits (bounded) on job states and files, never on
// a fixed sleep, and cancels what it submitted when it ends. On a failure it prints the job logs
// and the daemons' logs.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "support.hpp"

namespace mightysim::slurm_test {
namespace {

using V = std::vector<std::string>;
using Clock = std::chrono::steady_clock;

const fs::path kCluster = MIGHTYSIM_SLURM_DIR;
constexpr auto kWait = std::chrono::seconds(120);
// Generations of the test study (configs/quick.ini otherwise): 0.09 s a trial on one core here.
constexpr int kGenerations = 200;
// For the cancellation: 0.66 to 0.92 s a trial (ff to td2), so that when 2 trials are complete
// the other 7 need several seconds more and a scancel surely lands while trials still run.
constexpr int kSlowGenerations = 2000;

// Every child sees the test cluster's slurm.conf: sbatch, scontrol, mightysim slurm --submit.
Result on_cluster(std::vector<std::string> argv) {
  return run_program(std::move(argv), {"SLURM_CONF=" + (kCluster / "slurm.conf").string()});
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Polls `done` every 50 ms for at most kWait.
template <class Predicate>
bool wait_until(Predicate done) {
  const auto deadline = Clock::now() + kWait;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

// One line of `scontrol show job -o ID`: a job, or one task of an array (or its pending rest).
struct JobRecord {
  std::string text;
  std::string state() const { return field(text, "JobState"); }
  std::string task() const { return field(text, "ArrayTaskId"); }
};

std::vector<JobRecord> job_records(const std::string& id) {
  const Result r = on_cluster({"scontrol", "show", "job", "-o", id});
  std::vector<JobRecord> records;
  if (r.exit_code != 0) return records;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("JobId=", 0) == 0) records.push_back({line});
  return records;
}

bool is_final(const std::string& state) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                        "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY"})
    if (state == s) return true;
  return false;
}

bool finished(const std::string& id) {
  const auto records = job_records(id);
  return !records.empty() && std::all_of(records.begin(), records.end(),
                                         [](const auto& r) { return is_final(r.state()); });
}

std::string describe_jobs(const std::vector<std::string>& ids) {
  std::string out = on_cluster({"squeue", "-a"}).output;
  for (const auto& id : ids) out += on_cluster({"scontrol", "show", "job", "-o", id}).output;
  return out;
}

std::string tail(const fs::path& file, std::size_t lines) {
  const std::string text = slurp(file);
  std::size_t at = text.size();
  for (std::size_t n = 0; at > 0 && n <= lines; --at)
    if (text[at - 1] == '\n') ++n;
  return text.substr(at);
}

// The value after "PREFIX" up to the end of its line, in a command's output.
std::string line_value(const std::string& output, const std::string& prefix) {
  const auto at = output.find(prefix);
  if (at == std::string::npos) return "";
  const auto start = at + prefix.size();
  return output.substr(start, output.find('\n', start) - start);
}

class SlurmCluster : public ::testing::Test {
 protected:
  // A study folder of its own and the test study's config.
  void SetUp() override {
    root_ = scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
    config_ = root_ / "study.ini";
    write_text(config_, quick_config(kGenerations, "slurmtest"));
    out_ = root_ / "results";
  }
  void use_generations(int generations) {
    write_text(config_, quick_config(generations, "slurmtest"));
  }

  void TearDown() override {
    if (!jobs_.empty()) {
      V cancel = {"scancel"};
      cancel.insert(cancel.end(), jobs_.begin(), jobs_.end());
      on_cluster(cancel);
      if (!wait_until([&] { return std::all_of(jobs_.begin(), jobs_.end(), finished); }))
        ADD_FAILURE() << "jobs not ended " << kWait.count() << " s after scancel:\n"
                      << describe_jobs(jobs_);
    }
    if (HasFailure()) print_logs();
  }

  void print_logs() const {
    std::string text = "==== Slurm state\n" + describe_jobs(jobs_);
    std::error_code ec;
    if (fs::is_directory(out_ / "slurm" / "logs", ec))
      for (const auto& e : fs::directory_iterator(out_ / "slurm" / "logs", ec))
        text += fmt::format("==== {}\n{}", e.path().string(), slurp(e.path()));
    for (const char* daemon : {"slurmctld.log", "slurmd.log"})
      text += fmt::format("==== {} (last 60 lines)\n{}", (kCluster / "log" / daemon).string(),
                          tail(kCluster / "log" / daemon, 60));
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  }

  // `mightysim slurm` on the test study; its output.
  std::string write_scripts(const V& extra) {
    V args = {"slurm", "--config", config_.string(), "--out", out_.string(), "--shards", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = on_cluster(V{"mightysim"} + args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
  }

  // --submit: the two job ids it prints.
  std::pair<std::string, std::string> write_and_submit(const V& extra = {}) {
    V args = extra;
    args.push_back("--submit");
    const std::string output = write_scripts(args);
    const std::string study = line_value(output, "study job: ");
    const std::string report = line_value(output, "report job: ");
    EXPECT_FALSE(study.empty() || report.empty()) << output;
    track(study);
    track(report);
    return {study, report};
  }

  // The scripts' own sbatch commands, as a user resubmits them: sbatch --parsable study.sbatch,
  // then the report with --dependency=afterok on it.
  std::pair<std::string, std::string> resubmit() {
    const fs::path slurm = out_ / "slurm";
    const Result study = on_cluster({"sbatch", "--parsable", (slurm / "study.sbatch").string()});
    EXPECT_EQ(study.exit_code, 0) << study.output;
    const std::string id = study.output.substr(0, study.output.find_first_of(";\n"));
    track(id);
    const Result report = on_cluster(
        {"sbatch", "--parsable", "--dependency=afterok:" + id, (slurm / "report.sbatch").string()});
    EXPECT_EQ(report.exit_code, 0) << report.output;
    const std::string report_id = report.output.substr(0, report.output.find_first_of(";\n"));
    track(report_id);
    return {id, report_id};
  }

  // A job to cancel when the test ends; anything but a job id is a failure.
  void track(const std::string& id) {
    if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos)
      jobs_.push_back(id);
    else
      ADD_FAILURE() << "not a job id: '" << id << "'";
  }

  void wait_finished(const std::vector<std::string>& ids) {
    ASSERT_TRUE(wait_until([&] { return std::all_of(ids.begin(), ids.end(), finished); }))
        << "jobs not finished after " << kWait.count() << " s:\n"
        << describe_jobs(ids);
  }

  // Every record of the job (each array task) in `state` with `exit_code`.
  void expect_all(const std::string& id, const std::string& state, const std::string& exit_code,
                  std::size_t records) {
    const auto found = job_records(id);
    EXPECT_EQ(found.size(), records) << describe_jobs({id});
    for (const auto& r : found) {
      EXPECT_EQ(r.state(), state) << r.text;
      EXPECT_EQ(field(r.text, "ExitCode"), exit_code) << r.text;
    }
  }

  fs::path root_, config_, out_;
  std::vector<std::string> jobs_;
};

// One process on the same config: the files every layout must reproduce (made once).
const fs::path& reference(int generations = kGenerations) {
  static std::map<int, fs::path> made;
  if (!made.count(generations)) {
    const fs::path root = scratch(fmt::format("reference{}", generations));
    write_text(root / "study.ini", quick_config(generations, "slurmtest"));
    const Result r =
        on_cluster({"mightysim", "study", "--config", (root / "study.ini").string(), "--out",
                    (root / "results").string(), "--threads", "2", "--quiet", "--no-report"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    made[generations] = root / "results";
  }
  return made[generations];
}

// The array on one shared folder, submitted with the two commands `mightysim slurm` prints.
TEST_F(SlurmCluster, SharedFolderArrayAndReportGiveTheFilesOfOneProcess) {
  const std::string output = write_scripts({});
  const std::string commands = output.substr(output.find("submit with:\n") + 13);
  const Result submitted =
      on_cluster({"bash", "-c",
                  "set -e\n" + commands.substr(0, commands.find('\n')) +
                      "\necho \"study job: $jid\"\n" + commands.substr(commands.find('\n') + 1)});
  ASSERT_EQ(submitted.exit_code, 0) << commands << submitted.output;
  const std::string study = line_value(submitted.output, "study job: ");
  const std::string report = line_value(submitted.output, "Submitted batch job ");
  track(study);
  track(report);
  ASSERT_FALSE(study.empty() || report.empty()) << submitted.output;

  wait_finished({study, report});
  expect_all(study, "COMPLETED", "0:0", 3);
  expect_all(report, "COMPLETED", "0:0", 1);
  expect_same_tree(reference(), out_);
  EXPECT_TRUE(fs::exists(out_ / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(out_ / "slurm" / "logs" / fmt::format("report-{}.out", report)));

  // Three shard invocations, one per task, which together completed each trial once.
  const auto lines = provenance(out_);
  ASSERT_EQ(lines.size(), 3u);
  std::set<std::string> shards, slurm_jobs;
  for (const auto& line : lines) {
    EXPECT_EQ(line.at("status"), "complete") << line;
    shards.insert(line.at("shard").get<std::string>());
    slurm_jobs.insert(line.at("slurm_job").get<std::string>());
  }
  EXPECT_EQ(shards, (std::set<std::string>{"1/3", "2/3", "3/3"}));
  EXPECT_EQ(slurm_jobs, (std::set<std::string>{study + "_1", study + "_2", study + "_3"}));
  const auto counts = completed_trial_counts(lines);
  EXPECT_EQ(counts.size(), 9u);
  for (const auto& [trial, n] : counts) EXPECT_EQ(n, 1) << trial;
}

// Separate folders: task i writes slurm/shards/<i>/, the final job merges them, then reports.
TEST_F(SlurmCluster, SeparateFoldersMergedByTheFinalJobGiveTheFilesOfOneProcess) {
  const auto [study, report] = write_and_submit({"--layout", "separate"});
  ASSERT_FALSE(HasFailure());
  wait_finished({study, report});
  expect_all(study, "COMPLETED", "0:0", 3);
  expect_all(report, "COMPLETED", "0:0", 1);
  for (int i = 1; i <= 3; ++i) {
    const fs::path shard = out_ / "slurm" / "shards" / std::to_string(i);
    EXPECT_EQ(complete_trials(shard), 3) << shard;
    const auto lines = provenance(shard);
    ASSERT_EQ(lines.size(), 1u) << shard;
    EXPECT_EQ(lines[0].at("shard"), fmt::format("{}/3", i));
  }
  expect_same_tree(reference(), out_);
  EXPECT_TRUE(fs::exists(out_ / "report" / "report.md"));
  const auto lines = provenance(out_);
  ASSERT_EQ(lines.size(), 4u);  // the shards' lines, then the merge's
  EXPECT_EQ(lines.back().at("command"), "merge");
  EXPECT_EQ(lines.back().at("slurm_job"), report);
  const auto counts = completed_trial_counts(lines);
  EXPECT_EQ(counts.size(), 9u);
  for (const auto& [trial, n] : counts) EXPECT_EQ(n, 1) << trial;
}

struct FileIdentity {
  ino_t inode = 0;
  fs::file_time_type written;
  bool operator==(const FileIdentity&) const = default;
};

FileIdentity identity(const fs::path& file) {
  struct stat st {};
  EXPECT_EQ(::stat(file.c_str(), &st), 0) << file;
  return {st.st_ino, fs::last_write_time(file)};
}

// scancel once 2 trials are complete, then the same scripts again: they resume, run only what
// is missing, and the folder ends as one process would have written it.
TEST_F(SlurmCluster, CancelledArrayResubmittedCompletesEachTrialOnce) {
  use_generations(kSlowGenerations);
  const auto [study, report] = write_and_submit();
  ASSERT_FALSE(HasFailure());
  ASSERT_TRUE(wait_until([&] { return complete_trials(out_) >= 2; }))
      << "2 trials not complete after " << kWait.count() << " s";
  const Result cancel = on_cluster({"scancel", study});
  ASSERT_EQ(cancel.exit_code, 0) << cancel.output;
  wait_finished({study, report});
  expect_all(report, "CANCELLED", "0:0", 1);  // its dependency can never be met
  EXPECT_FALSE(fs::exists(out_ / "report"));
  for (const auto& r : job_records(study)) EXPECT_EQ(r.state(), "CANCELLED") << r.text;

  const std::vector<std::string> before = complete_trial_keys(out_);
  ASSERT_LT(before.size(), 9u) << "every trial finished before the cancellation";
  std::map<std::string, FileIdentity> summaries;
  for (const auto& t : before) summaries[t] = identity(out_ / "trials" / t / "summary.json");
  const auto interrupted = provenance(out_);
  EXPECT_TRUE(std::any_of(interrupted.begin(), interrupted.end(),
                          [](const auto& l) { return l.at("status") == "interrupted"; }));
  // The log of a task stopped while running says so, and how to continue.
  int stopped = 0;
  for (int task = 1; task <= 3; ++task) {
    const fs::path log = out_ / "slurm" / "logs" / fmt::format("study-{}_{}.out", study, task);
    stopped += contains(slurp(log), fmt::format("mightysim slurm task {}: stopped by a signal "
                                                "(scancel or the time limit; exit 143)",
                                                task));
  }
  EXPECT_GE(stopped, 1);

  const auto [study2, report2] = resubmit();
  ASSERT_FALSE(HasFailure());
  wait_finished({study2, report2});
  expect_all(study2, "COMPLETED", "0:0", 3);
  expect_all(report2, "COMPLETED", "0:0", 1);
  expect_same_tree(reference(kSlowGenerations), out_);
  EXPECT_TRUE(fs::exists(out_ / "report" / "report.md"));
  // No trial complete before the resubmission was run (or even rewritten) again.
  for (const auto& [trial, id] : summaries)
    EXPECT_TRUE(identity(out_ / "trials" / trial / "summary.json") == id) << trial;
  const auto lines = provenance(out_);
  const auto counts = completed_trial_counts(lines);
  EXPECT_EQ(counts.size(), 9u);
  for (const auto& [trial, n] : counts) EXPECT_EQ(n, 1) << trial << " completed " << n << " times";
  int resumed = 0;
  for (const auto& line : lines)
    if (line.at("slurm_job").get<std::string>().rfind(study2 + "_", 0) == 0) {
      EXPECT_EQ(line.at("command"), "resume") << line;
      ++resumed;
    }
  EXPECT_EQ(resumed, 3);
}

// The config file changed after the folder's first run: every task refuses (exit 2) before
// running anything, the report job never runs, and scontrol shows why.
TEST_F(SlurmCluster, ConfigDifferentFromTheManifestFailsTheTasksAndSkipsTheReport) {
  // A tiny variant of the quick study (3 conditions x 3 runs, milliseconds a trial).
  std::string text = quick_config(2, "slurmtest");
  text.replace(text.find("coverage_steps = 500"), 20, "coverage_steps = 100");
  text.replace(text.find("charge_steps = 500"), 18, "charge_steps = 100");
  write_text(config_, text);
  write_scripts({});
  Result r = on_cluster({"mightysim", "study", "--config", config_.string(), "--out", out_.string(),
                         "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string manifest = slurp(out_ / "manifest.json");
  text.replace(text.find("seed = 1\n"), 9, "seed = 2\n");
  write_text(config_, text);
  // Writing the scripts again is refused at once, and submits nothing...
  r = on_cluster({"mightysim", "slurm", "--config", config_.string(), "--out", out_.string(),
                  "--shards", "3", "--submit"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "holds a different study")) << r.output;
  EXPECT_FALSE(contains(r.output, "study job:")) << r.output;

  // ...and the scripts written before fail on the cluster.
  const auto [study, report] = resubmit();
  ASSERT_FALSE(HasFailure());
  wait_finished({study, report});
  expect_all(study, "FAILED", "2:0", 3);
  const auto report_records = job_records(report);
  ASSERT_EQ(report_records.size(), 1u);
  EXPECT_EQ(report_records[0].state(), "CANCELLED") << report_records[0].text;
  EXPECT_EQ(field(report_records[0].text, "Reason"), "DependencyNeverSatisfied")
      << report_records[0].text;
  EXPECT_EQ(field(report_records[0].text, "RunTime"), "00:00:00") << report_records[0].text;
  EXPECT_FALSE(fs::exists(out_ / "slurm" / "logs" / fmt::format("report-{}.out", report)));
  EXPECT_FALSE(fs::exists(out_ / "report"));
  for (int task = 1; task <= 3; ++task) {
    const fs::path log = out_ / "slurm" / "logs" / fmt::format("study-{}_{}.out", study, task);
    const std::string text = slurp(log);
    EXPECT_TRUE(contains(text, "mightysim study: error:")) << log << "\n" << text;
    EXPECT_TRUE(contains(text, "differs from the folder's manifest")) << log << "\n" << text;
    EXPECT_TRUE(contains(text, "study.seed")) << log << "\n" << text;
    EXPECT_TRUE(contains(text, fmt::format("mightysim slurm task {}: refused (exit 2", task)))
        << log << "\n"
        << text;
    EXPECT_TRUE(contains(text, fmt::format("sbatch --array={} {}", task,
                                           (out_ / "slurm" / "study.sbatch").string())))
        << log << "\n"
        << text;
  }
  EXPECT_EQ(slurp(out_ / "manifest.json"), manifest);
  EXPECT_EQ(provenance(out_).size(), 1u) << "a refused task recorded an invocation";
}

}  // namespace
}  // namespace mightysim::slurm_test
