// `mightysim slurm` without a cluster: its arguments, the scripts it writes, and those scripts
// run by bash as Slurm would run them (SLURM_ARRAY_TASK_ID set), including their refusals.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <fstream>

#include "mightysim/core/sha256.hpp"
#include "mightysim/experiment/slurm.hpp"
#include "support.hpp"

namespace mightysim::slurm_test {
namespace {

using V = std::vector<std::string>;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// configs/quick.ini cut down to milliseconds a trial: still 3 conditions x 3 runs.
std::string tiny_config(int seed = 1) {
  std::string text = quick_config(2, "tiny");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("coverage_steps = 500", "coverage_steps = 100");
  replace("charge_steps = 500", "charge_steps = 100");
  replace("seed = 1\n", fmt::format("seed = {}\n", seed));
  return text;
}

struct Study {
  fs::path root, config, out;
};

Study tiny_study(const std::string& name, int seed = 1) {
  Study s;
  s.root = scratch(name);
  s.config = s.root / "study.ini";
  write_text(s.config, tiny_config(seed));
  s.out = s.root / "results";
  return s;
}

// One process, no Slurm: what every layout must reproduce.
const fs::path& reference() {
  static const fs::path dir = [] {
    const Study s = tiny_study("reference");
    const Result r = run_program({"mightysim", "study", "--config", s.config.string(), "--out",
                                  s.out.string(), "--quiet", "--no-report"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return s.out;
  }();
  return dir;
}

Result run_task(const fs::path& script, const std::string& task, const V& env = {}) {
  V full = {"SLURM_ARRAY_TASK_ID=" + task};
  full.insert(full.end(), env.begin(), env.end());
  return run_program({"bash", script.string()}, full);
}

std::string sha256sum_of(const fs::path& file) {
  const Result r = run_program({"sha256sum", file.string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output.substr(0, r.output.find(' '));
}

TEST(SlurmCommand, WritesBothScriptsWithAbsolutePathsTheOptionsAndTheBinaryHash) {
  const Study s = tiny_study("write");
  const Result r =
      run_program({"mightysim", "slurm", "--config", s.config.string(), "--out", s.out.string(),
                   "--shards", "3", "--cpus-per-task", "2", "--time", "00:10:00", "--mem", "1G",
                   "--partition", "batch", "--account", "lab"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path study_script = s.out / "slurm" / "study.sbatch";
  const fs::path report_script = s.out / "slurm" / "report.sbatch";
  const std::string study = slurp(study_script), report = slurp(report_script);
  for (const std::string line :
       {"#SBATCH --array=1-3", "#SBATCH --cpus-per-task=2", "#SBATCH --time=00:10:00",
        "#SBATCH --mem=1G", "#SBATCH --partition=batch", "#SBATCH --account=lab",
        "#SBATCH --job-name=mightysim-tiny"})
    EXPECT_TRUE(contains(study, "\n" + line + "\n")) << line << "\n" << study;
  EXPECT_TRUE(contains(study, fmt::format("\n#SBATCH --output={}/study-%A_%a.out\n",
                                          (s.out / "slurm" / "logs").string())));
  EXPECT_TRUE(fs::is_directory(s.out / "slurm" / "logs"));
  EXPECT_TRUE(contains(study, "\nmightysim=" + fs::canonical(kBinary).string() + "\n")) << study;
  EXPECT_TRUE(contains(study, "\nconfig=" + fs::canonical(s.config).string() + "\n")) << study;
  EXPECT_TRUE(contains(study, "--threads 2 --no-report")) << study;
  // The recorded hash is what coreutils' sha256sum (an independent implementation) prints.
  const std::string hash = sha256sum_of(kBinary);
  ASSERT_EQ(hash.size(), 64u);
  EXPECT_EQ(script_variable(study, "mightysim_sha256"), hash);
  EXPECT_EQ(script_variable(report, "mightysim_sha256"), hash);

  EXPECT_TRUE(contains(report, "\n#SBATCH --cpus-per-task=1\n")) << report;
  EXPECT_TRUE(contains(report, "\n#SBATCH --kill-on-invalid-dep=yes\n")) << report;
  EXPECT_TRUE(contains(report, "\n#SBATCH --partition=batch\n")) << report;
  EXPECT_TRUE(contains(report, "\n\"$mightysim\" report \"$results\" || status=$?\n")) << report;
  EXPECT_FALSE(contains(report, "merge")) << report;

  EXPECT_TRUE(contains(r.output, "jid=$(sbatch --parsable " + study_script.string() + ")\n"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "sbatch --dependency=afterok:$jid " + report_script.string()))
      << r.output;
  EXPECT_FALSE(fs::exists(s.out / "manifest.json")) << "writing the scripts ran the study";
}

// The scripts run by bash one task after the other: the files of one process, in both layouts.
TEST(SlurmCommand, ScriptsRunByBashGiveTheFilesOfOneProcess) {
  for (const std::string layout : {"shared", "separate"}) {
    SCOPED_TRACE(layout);
    const Study s = tiny_study("bash_" + layout);
    Result r = run_program({"mightysim", "slurm", "--config", s.config.string(), "--out",
                            s.out.string(), "--shards", "3", "--layout", layout});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const fs::path slurm = s.out / "slurm";
    for (const std::string task : {"1", "2", "3"}) {
      r = run_task(slurm / "study.sbatch", task,
                   {"SLURM_ARRAY_JOB_ID=77", "SLURM_JOB_ID=8" + task});
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    // Task 1 again: the folder holds the study now, so it resumes and runs nothing.
    r = run_task(slurm / "study.sbatch", "1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(fs::exists(s.out / "report"));
    r = run_program({"bash", (slurm / "report.sbatch").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(s.out / "report" / "report.md"));
    expect_same_tree(reference(), s.out);

    const fs::path shard1 = layout == "shared" ? s.out : slurm / "shards" / "1";
    const auto lines = provenance(layout == "shared" ? s.out : shard1);
    ASSERT_GE(lines.size(), 2u);
    EXPECT_EQ(lines.front().at("command"), "study");
    EXPECT_EQ(lines.front().at("shard"), "1/3");
    EXPECT_EQ(lines.front().at("slurm_job"), "77_1");
    EXPECT_EQ(lines.back().at("command"), "resume");
    EXPECT_EQ(lines.back().at("trials_run"), 0);
    if (layout == "separate") {
      for (int i = 1; i <= 3; ++i)
        EXPECT_TRUE(fs::exists(slurm / "shards" / std::to_string(i) / "manifest.json")) << i;
    }
    // Every trial completed by exactly one invocation (the merge copies, it completes nothing).
    const auto counts = completed_trial_counts(provenance(s.out));
    EXPECT_EQ(counts.size(), 9u);
    for (const auto& [trial, n] : counts) EXPECT_EQ(n, 1) << trial;
  }
}

TEST(SlurmCommand, TaskWithAnotherBinaryRefusesToStart) {
  const Study s = tiny_study("other_binary");
  // A copy of the binary writes the scripts; then the copy changes (a rebuild).
  const fs::path copy = s.root / "bin" / "mightysim";
  fs::create_directories(copy.parent_path());
  fs::copy_file(kBinary, copy);
  Result r = run_program({copy.string(), "slurm", "--config", s.config.string(), "--out",
                          s.out.string(), "--shards", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string written_for = sha256sum_of(copy);
  EXPECT_TRUE(contains(slurp(s.out / "slurm" / "study.sbatch"), "\nmightysim=" + copy.string()));
  {
    std::ofstream out(copy, std::ios::binary | std::ios::app);
    out << '\n';
  }
  const std::string now = sha256sum_of(copy);
  ASSERT_NE(now, written_for);
  r = run_task(s.out / "slurm" / "study.sbatch", "2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "mightysim slurm task 2: error:")) << r.output;
  EXPECT_TRUE(contains(r.output, copy.string() + " has SHA-256 " + now)) << r.output;
  EXPECT_TRUE(contains(r.output, "not the build this script was written for (" + written_for))
      << r.output;
  r = run_program({"bash", (s.out / "slurm" / "report.sbatch").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "mightysim slurm report: error:")) << r.output;
  // A missing binary is refused the same way.
  fs::remove(copy);
  r = run_task(s.out / "slurm" / "study.sbatch", "1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "has SHA-256 unreadable")) << r.output;
  EXPECT_FALSE(fs::exists(s.out / "manifest.json")) << "a refused task wrote the study";
}

TEST(SlurmCommand, TaskOutsideTheArrayIsRefused) {
  const Study s = tiny_study("outside");
  ASSERT_EQ(run_program({"mightysim", "slurm", "--config", s.config.string(), "--out",
                         s.out.string(), "--shards", "3"})
                .exit_code,
            0);
  for (const std::string task : {"0", "4", "x", ""}) {
    const Result r = run_task(s.out / "slurm" / "study.sbatch", task);
    EXPECT_EQ(r.exit_code, 2) << task << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "SLURM_ARRAY_TASK_ID='" + task + "' is not a shard in 1..3"))
        << r.output;
  }
  EXPECT_FALSE(fs::exists(s.out / "manifest.json"));
}

TEST(SlurmCommand, BadArgumentsExit2NamingTheArgumentAndWriteNothing) {
  const Study s = tiny_study("bad_arguments");
  const V base = {"--config", s.config.string(), "--out", s.out.string()};
  const auto with = [&](const V& extra) {
    V args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const std::vector<std::pair<V, std::vector<std::string>>> cases = {
      {{"--out", s.out.string(), "--shards", "3"}, {"--config is required"}},
      {{"--config", s.config.string(), "--shards", "3"}, {"--out is required"}},
      {base, {"--shards is required"}},
      {with({"--shards", "0"}), {"--shards 0", "9 trials", "1 to 9"}},
      {with({"--shards", "10"}), {"--shards 10", "9 trials"}},
      {with({"--shards", "three"}), {"--shards", "three", "not an integer"}},
      {with({"--shards", "3", "--cpus-per-task", "0"}), {"--cpus-per-task 0", "[1, 1024]"}},
      {with({"--shards", "3", "--time", "5h"}), {"--time 5h", "HH:MM:SS"}},
      {with({"--shards", "3", "--time", "1:60:00"}), {"--time 1:60:00"}},
      {with({"--shards", "3", "--mem", "2GB"}), {"--mem 2GB"}},
      {with({"--shards", "3", "--partition", "a b"}), {"--partition 'a b'"}},
      {with({"--shards", "3", "--account", "x;y"}), {"--account 'x;y'"}},
      {with({"--shards", "3", "--layout", "both"}), {"--layout both", "shared or separate"}},
      {with({"--shards", "3", "extra"}), {"unexpected argument 'extra'"}},
      {with({"--shards", "3", "--shards", "3"}), {"shards", "more than once"}},
      {with({"--shards", "3", "--submit", "--submit"}), {"submit", "more than once"}},
      {with({"--shards", "3", "--sub"}), {"--sub"}},
      {with({"--shards", "3", "--bogus", "1"}), {"--bogus"}},
      {{"--config", (s.root / "missing.ini").string(), "--out", s.out.string(), "--shards", "3"},
       {"--config", "missing.ini", "no such file"}},
      {{"--config", s.config.string(), "--out", (s.root / "with space").string(), "--shards", "3"},
       {"--out", "with space", "#SBATCH"}},
  };
  for (const auto& [args, parts] : cases) {
    V full = {"slurm"};
    full.insert(full.end(), args.begin(), args.end());
    const Result r = run_program(V{"mightysim"} + full);
    std::string shown;
    for (const auto& a : args) shown += " " + a;
    EXPECT_EQ(r.exit_code, 2) << shown << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "mightysim slurm: error:")) << shown << "\n" << r.output;
    for (const auto& part : parts)
      EXPECT_TRUE(contains(r.output, part)) << shown << "\n" << r.output;
    EXPECT_FALSE(fs::exists(s.out)) << shown;
    EXPECT_FALSE(fs::exists(s.root / "with space")) << shown;
  }
  // A bad config is refused as by `mightysim study`, naming the file and line.
  write_text(s.config, "[pso]\nw = 2\n");
  const Result r = run_program({"mightysim", "slurm", "--config", s.config.string(), "--out",
                                s.out.string(), "--shards", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "study.ini:2")) << r.output;
  EXPECT_FALSE(fs::exists(s.out));
}

TEST(SlurmCommand, RefusesAFolderHoldingAnotherStudyOrAnotherBuildsTrials) {
  const Study s = tiny_study("refuses");
  const V write = {"slurm",    "--config", s.config.string(), "--out", s.out.string(),
                   "--shards", "3"};
  ASSERT_EQ(run_program(V{"mightysim"} + write).exit_code, 0);
  Result r = run_program({"mightysim", "study", "--config", s.config.string(), "--out",
                          s.out.string(), "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The same study: the scripts are written again.
  r = run_program(V{"mightysim"} + write);
  EXPECT_EQ(r.exit_code, 0) << r.output;

  const fs::path other = s.root / "other.ini";
  write_text(other, tiny_config(2));
  r = run_program(
      {"mightysim", "slurm", "--config", other.string(), "--out", s.out.string(), "--shards", "3"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--out " + s.out.string() + ": holds a different study"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "study.seed")) << r.output;

  // Scripts recording another build's hash, over a folder with trials: results would mix.
  const fs::path script = s.out / "slurm" / "study.sbatch";
  std::string text = slurp(script);
  const std::string hash = *script_variable(text, "mightysim_sha256");
  text.replace(text.find(hash), hash.size(), std::string(64, '0'));
  write_text(script, text);
  r = run_program(V{"mightysim"} + write);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "another mightysim build")) << r.output;
  EXPECT_EQ(slurp(script), text) << "the refused command rewrote the script";
}

TEST(SlurmCommand, RefusesAnotherLayoutOrOtherSeparateShardsOverResults) {
  const Study s = tiny_study("layout");
  const V base = {"mightysim", "slurm", "--config", s.config.string(), "--out", s.out.string()};
  const V shared = base + V{"--shards", "3"};
  ASSERT_EQ(run_program(shared).exit_code, 0);
  // No results yet: the layout may still change.
  ASSERT_EQ(run_program(shared + V{"--layout", "separate"}).exit_code, 0);
  EXPECT_EQ(script_variable(slurp(s.out / "slurm" / "study.sbatch"), "layout"), "separate");
  Result r = run_task(s.out / "slurm" / "study.sbatch", "1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Task 1's folder holds results now.
  r = run_program(shared);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(
      r.output, "--layout shared: " + s.out.string() + " holds results of the separate layout"))
      << r.output;
  r = run_program(base + V{"--layout", "separate", "--shards", "2"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output,
                       "--shards 2: " + s.out.string() + " holds the separate folders of 3 shards"))
      << r.output;
  EXPECT_EQ(script_variable(slurp(s.out / "slurm" / "study.sbatch"), "shards"), "3");
  // The same layout and shards: written again.
  r = run_program(shared + V{"--layout", "separate"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(SlurmCommand, AFailedWriteExits1NamingTheFile) {
  const Study s = tiny_study("failed_write");
  // A directory where the script goes: the rename over it fails.
  fs::create_directories(s.out / "slurm" / "study.sbatch" / "x");
  const Result r = run_program({"mightysim", "slurm", "--config", s.config.string(), "--out",
                                s.out.string(), "--shards", "3"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(
      contains(r.output, "mightysim slurm: error: " + (s.out / "slurm" / "study.sbatch").string()))
      << r.output;
  EXPECT_TRUE(contains(r.output, "nothing was submitted")) << r.output;
}

TEST(SlurmCommand, SubmitWithoutSbatchExits2NamingIt) {
  const Study s = tiny_study("no_sbatch");
  const Result r = run_program({"mightysim", "slurm", "--config", s.config.string(), "--out",
                                s.out.string(), "--shards", "3", "--submit"},
                               {"PATH=" + (s.root / "empty-path").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--submit: cannot run sbatch")) << r.output;
}

TEST(ShellQuote, LeavesSafeWordsAndQuotesTheRest) {
  EXPECT_EQ(shell_quote("/a/b-c_d.e+f,g:h=i@j"), "/a/b-c_d.e+f,g:h=i@j");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  // bash reads the quoted word back as the original.
  const std::string tricky = "a 'b' \"c\" $d `e` \\f\ng";
  const Result r = run_program({"bash", "-c", "printf %s " + shell_quote(tricky)});
  EXPECT_EQ(r.output, tricky);
}

}  // namespace
}  // namespace mightysim::slurm_test
