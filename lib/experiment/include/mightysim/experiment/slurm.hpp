#pragma once
// The job scripts of `mightysim slurm` (docs/cluster.md): a Slurm job array running one shard
// of a study per task, and the job that reports the study once every task succeeded.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace mightysim {

enum class SlurmLayout {
  shared,    // every task writes into the results folder itself
  separate,  // task i writes DIR/slurm/shards/<i>/; the final job merges them into DIR
};

struct SlurmJob {
  std::filesystem::path binary;  // absolute: the mightysim that runs every task
  std::string binary_sha256;     // its hash when the scripts were written
  std::filesystem::path config;  // absolute
  std::filesystem::path out;     // absolute: the results folder
  std::string study_name;
  std::string program_version;
  int trials = 1;  // of the whole study
  int shards = 1;  // = array tasks
  int cpus_per_task = 1;
  // Empty: not given, the cluster's default applies (no #SBATCH line).
  std::string time, mem, partition, account;
  SlurmLayout layout = SlurmLayout::shared;
};

// DIR/slurm, DIR/slurm/logs, and the shard folder of task i in the separate layout.
std::filesystem::path slurm_folder(const std::filesystem::path& out);
std::filesystem::path slurm_logs_folder(const std::filesystem::path& out);
std::filesystem::path slurm_shard_folder(const std::filesystem::path& out, int task);

// Checks every field against what Slurm and the scripts accept; InputError naming the option
// (--shards, --cpus-per-task, --time, --mem, --partition, --account, --out) and the value.
void validate_slurm_job(const SlurmJob& job);

struct SlurmScripts {
  std::string study;   // DIR/slurm/study.sbatch
  std::string report;  // DIR/slurm/report.sbatch
};
SlurmScripts make_slurm_scripts(const SlurmJob& job);

// A variable of the block every script starts with (mightysim, mightysim_sha256, config,
// results, shards, layout) as written, or nullopt when `script` has none.
std::optional<std::string> script_variable(std::string_view script, std::string_view name);

// `text` as one bash word: itself when it holds only safe characters, else single-quoted.
std::string shell_quote(std::string_view text);

}  // namespace mightysim
