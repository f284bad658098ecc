// `mightysim slurm`: writes (and with --submit, submits) the Slurm job scripts of a study
// (lib/src/slurm.cpp, docs/cluster.md).
#include <fcntl.h>
#include <fmt/core.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "cli_common.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/core/io.hpp"
#include "mightysim/core/sha256.hpp"
#include "mightysim/experiment/slurm.hpp"
#include "mightysim/experiment/study.hpp"

extern char** environ;

namespace mightysim::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: mightysim slurm --config FILE --out DIR --shards N [--cpus-per-task C] "
    "[--time HH:MM:SS]\n"
    "                       [--mem M] [--partition P] [--account A] [--layout shared|separate] "
    "[--submit]\n\n"
    "Writes DIR/slurm/study.sbatch, a job array of N tasks (task i runs shard i/N of the study "
    "with\n"
    "C threads), and DIR/slurm/report.sbatch, the report once every task succeeded; prints the "
    "two\n"
    "sbatch commands, or with --submit runs them and prints the job ids. The scripts hold the "
    "absolute\n"
    "paths of this mightysim and of FILE and this binary's SHA-256: a task run with another "
    "binary\n"
    "refuses to start (exit 2). Logs go to DIR/slurm/logs/. docs/cluster.md describes the "
    "workflow.\n";

// The study the config file describes, validated as `mightysim study` would.
Manifest manifest_of_config(const std::string& path) {
  po::options_description file_options;
  add_parameter_options(file_options, model_parameters());
  add_study_options(file_options);
  po::variables_map vm;
  OptionSources sources;
  parse_config_file(path, file_options, vm, sources);
  return make_manifest(build_study_settings(option_values(vm), sources),
                       build_model_config(option_values(vm), sources), MIGHTYSIM_VERSION);
}

// A folder the tasks will write (DIR, or a shard folder) must be new or hold this same study.
void check_folder_holds(const fs::path& dir, const Manifest& manifest) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(fmt::format("--out {}: exists and is not a directory", dir.string()));
  try {
    check_folder_study(dir, manifest);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--out {}; its tasks would be refused", e.what()));
  }
}

// True when the tasks of earlier scripts wrote a study into DIR or a shard folder.
bool holds_results(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out / "manifest.json", ec)) return true;
  for (auto it = fs::directory_iterator(slurm_folder(out) / "shards", ec);
       !ec && it != fs::directory_iterator(); it.increment(ec))
    if (fs::exists(it->path() / "manifest.json", ec)) return true;
  return false;
}

// Scripts written earlier for a folder that holds their results may only be written again for
// the same build and layout (and, with separate folders, the same shards): anything else would
// mix builds in one study or leave trials in shard folders that the merge does not expect.
void check_earlier_scripts(const SlurmJob& job, const std::string& script, const fs::path& path) {
  const auto hash = script_variable(script, "mightysim_sha256");
  if (hash && *hash != job.binary_sha256)
    throw InputError(fmt::format(
        "--out {}: its trials were run by another mightysim build (SHA-256 {} in {}; this one "
        "is {}); every shard must run the same build: use that build, or a new --out",
        job.out.string(), *hash, path.string(), job.binary_sha256));
  const std::string layout = job.layout == SlurmLayout::separate ? "separate" : "shared";
  const auto earlier_layout = script_variable(script, "layout");
  if (earlier_layout && *earlier_layout != layout)
    throw InputError(fmt::format(
        "--layout {}: {} holds results of the {} layout ({}); keep --layout {}, or use a new "
        "--out",
        layout, job.out.string(), *earlier_layout, path.string(), *earlier_layout));
  const auto earlier_shards = script_variable(script, "shards");
  if (layout == "separate" && earlier_shards && *earlier_shards != std::to_string(job.shards))
    throw InputError(fmt::format(
        "--shards {}: {} holds the separate folders of {} shards ({}); keep --shards {}, or use "
        "a new --out",
        job.shards, job.out.string(), *earlier_shards, path.string(), *earlier_shards));
}

// Runs `sbatch --parsable ARGS...` and returns the job id it prints. Its stderr goes to ours.
std::string submit(const std::vector<std::string>& args) {
  std::vector<std::string> full = {"sbatch", "--parsable"};
  full.insert(full.end(), args.begin(), args.end());
  std::string command;
  for (const auto& a : full) command += (command.empty() ? "" : " ") + shell_quote(a);
  std::vector<char*> argv;
  for (auto& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, "sbatch", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    throw InputError(fmt::format(
        "--submit: cannot run sbatch: {}; is Slurm's client installed and on PATH? Without "
        "--submit the commands are printed instead",
        std::strerror(rc)));
  }
  std::string output;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(fmt::format("--submit: {} failed (exit status {}); its message is above",
                                 command, WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  const std::string id = output.substr(0, output.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(fmt::format("--submit: {} printed '{}', not a job id", command, output));
  return id;
}

}  // namespace

int run_slurm(const Args& args) {
  po::options_description own("slurm options");
  own.add_options()("help,h", "show this help")("config", po::value<std::string>(),
                                                "the study's INI file (as for mightysim study)")(
      "out", po::value<std::string>(), "the results folder the tasks write")(
      "shards", po::value<std::string>(), "array tasks, one shard of the trials each")(
      "cpus-per-task", po::value<std::string>(), "CPUs of a task = its --threads (default 1)")(
      "time", po::value<std::string>(), "time limit of a task, HH:MM:SS or D-HH:MM:SS")(
      "mem", po::value<std::string>(), "memory of a task, as Slurm's --mem (e.g. 2G)")(
      "partition", po::value<std::string>(), "Slurm partition")("account", po::value<std::string>(),
                                                                "Slurm account")(
      "layout", po::value<std::string>(),
      "shared (default): every task writes DIR; separate: task i writes DIR/slurm/shards/<i>/ "
      "and the last job merges them into DIR")("submit", "submit both jobs with sbatch");
  po::variables_map vm;
  po::store(parse_arguments(args, own), vm);
  if (vm.count("help")) {
    std::ostringstream options;
    options << own;
    fmt::print("{}\n{}", kUsage, options.str());
    return 0;
  }
  for (const char* required : {"config", "out", "shards"})
    if (!vm.count(required))
      throw InputError(fmt::format("--{} is required\n{}", required, kUsage));
  const auto text = [&](const char* key) {
    return vm.count(key) ? vm[key].as<std::string>() : std::string();
  };

  const std::string config_arg = text("config");
  std::error_code ec;
  if (!fs::is_regular_file(config_arg, ec))
    throw InputError(fmt::format("--config {}: no such file", config_arg));
  const Manifest manifest = manifest_of_config(config_arg);

  SlurmJob job;
  job.config = fs::canonical(config_arg);
  job.out = fs::absolute(text("out")).lexically_normal();
  if (job.out.has_parent_path() && !job.out.has_filename()) job.out = job.out.parent_path();
  job.binary = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error(fmt::format("cannot read /proc/self/exe: {}", ec.message()));
  job.study_name = manifest.study_name;
  job.program_version = MIGHTYSIM_VERSION;
  job.trials = static_cast<int>(manifest.trials.size());
  job.shards = parse_count("--shards", text("shards"));
  if (vm.count("cpus-per-task"))
    job.cpus_per_task = parse_count("--cpus-per-task", text("cpus-per-task"));
  job.time = text("time");
  job.mem = text("mem");
  job.partition = text("partition");
  job.account = text("account");
  if (vm.count("layout")) {
    const std::string layout = text("layout");
    if (layout == "separate")
      job.layout = SlurmLayout::separate;
    else if (layout != "shared")
      throw InputError(fmt::format("--layout {}: expected shared or separate", layout));
  }
  validate_slurm_job(job);
  // Hashed once the arguments are known to be good: bad ones fail at once, not after reading the
  // whole binary.
  job.binary_sha256 = sha256_file_hex(job.binary);

  check_folder_holds(job.out, manifest);
  if (job.layout == SlurmLayout::separate)
    for (int i = 1; i <= job.shards; ++i)
      check_folder_holds(slurm_shard_folder(job.out, i), manifest);
  const fs::path study_path = slurm_folder(job.out) / "study.sbatch";
  const fs::path report_path = slurm_folder(job.out) / "report.sbatch";
  if (fs::exists(study_path, ec) && holds_results(job.out))
    check_earlier_scripts(job, read_file(study_path), study_path);
  const SlurmScripts scripts = make_slurm_scripts(job);
  prepare_output_directory(slurm_logs_folder(job.out));
  try {
    write_file_atomically(study_path, scripts.study);
    write_file_atomically(report_path, scripts.report);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // A failed write (disk full, quota, permissions) is exit 1, not bad input.
    fmt::print(stderr, "mightysim slurm: error: {}; nothing was submitted\n", e.what());
    return 1;
  }
  const int per_task = (job.trials + job.shards - 1) / job.shards;
  fmt::print("wrote {} (array of {} tasks: {} trials, up to {} per task, {} CPU{} each)\n",
             study_path.string(), job.shards, job.trials, per_task, job.cpus_per_task,
             job.cpus_per_task == 1 ? "" : "s");
  fmt::print(
      "wrote {} ({}the report, once every task succeeded)\n", report_path.string(),
      job.layout == SlurmLayout::separate ? "the merge into " + job.out.string() + ", then " : "");
  fmt::print("logs: {}/\n", slurm_logs_folder(job.out).string());
  if (!vm.count("submit")) {
    fmt::print(
        "submit with:\n  jid=$(sbatch --parsable {})\n  sbatch --dependency=afterok:$jid {}\n",
        shell_quote(study_path.string()), shell_quote(report_path.string()));
    return 0;
  }
  std::fflush(stdout);
  const std::string study_job = submit({study_path.string()});
  fmt::print("study job: {}\n", study_job);
  std::fflush(stdout);
  try {
    const std::string report_job =
        submit({fmt::format("--dependency=afterok:{}", study_job), report_path.string()});
    fmt::print("report job: {}\n", report_job);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}; the study job {} is submitted: submit the report yourself with sbatch "
                    "--dependency=afterok:{} {}",
                    e.what(), study_job, study_job, shell_quote(report_path.string())));
  }
  return 0;
}

}  // namespace mightysim::cli
