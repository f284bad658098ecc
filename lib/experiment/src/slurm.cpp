// The job scripts of `mightysim slurm`. What a task does is decided in the script, at run
// time: --resume when the folder already holds the study, a refusal (exit 2) when the binary
// is not the one the script was written for.
#include "mightysim/experiment/slurm.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

#include "mightysim/core/error.hpp"

namespace mightysim {

namespace fs = std::filesystem;

namespace {

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// HH:MM:SS or D-HH:MM:SS, minutes and seconds below 60 (Slurm accepts more forms; these two
// are unambiguous).
bool is_slurm_time(std::string_view s) {
  if (const auto dash = s.find('-'); dash != std::string_view::npos) {
    if (!all_digits(s.substr(0, dash))) return false;
    s.remove_prefix(dash + 1);
  }
  const auto c1 = s.find(':');
  const auto c2 = s.find(':', c1 == std::string_view::npos ? c1 : c1 + 1);
  if (c1 == std::string_view::npos || c2 == std::string_view::npos) return false;
  const std::string_view h = s.substr(0, c1), m = s.substr(c1 + 1, c2 - c1 - 1),
                         sec = s.substr(c2 + 1);
  return all_digits(h) && h.size() <= 4 && all_digits(m) && m.size() == 2 && m[0] < '6' &&
         all_digits(sec) && sec.size() == 2 && sec[0] < '6';
}

bool is_slurm_memory(std::string_view s) {
  if (!s.empty() && std::string_view("KMGT").find(s.back()) != std::string_view::npos)
    s.remove_suffix(1);
  return all_digits(s) && s.size() <= 12 && s[0] != '0';
}

bool is_slurm_name(std::string_view s) {
  return !s.empty() && s.size() <= 64 && std::isalnum(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' ||
                  c == '-';
         });
}

// Characters an #SBATCH line or Slurm's filename patterns would read differently.
bool safe_in_sbatch_line(std::string_view s) {
  return std::none_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f || c == ' ' || c == '%' || c == '\'' || c == '"' || c == '\\' ||
           c == '$' || c == '`';
  });
}

// scancel and the time limit send SIGTERM to every process of a job: mightysim stops cleanly on
// it (finished trials kept, exit 143) while the script, catching it, waits to say so. (A caught
// signal is reset to the default in the child; an ignored one would stay ignored.)
constexpr const char* kTrap =
    "# SIGTERM (scancel, the time limit) reaches mightysim too, which stops cleanly; this shell "
    "waits for it.\n"
    "trap true TERM INT\n"
    "status=0\n";

// A shell function that tells what to do after a failed step: explain WHO STATUS WHAT, WHAT being
// how to run the step again.
constexpr const char* kExplain =
    "explain() {\n"
    "  case $2 in\n"
    "    0) ;;\n"
    "    2) echo \"mightysim slurm $1: refused (exit 2; the message above names the input at "
    "fault); fix it, then run $3\" >&2 ;;\n"
    "    130 | 143) echo \"mightysim slurm $1: stopped by a signal (scancel or the time limit; "
    "exit $2); finished trials are kept; to continue, run $3\" >&2 ;;\n"
    "    *) echo \"mightysim slurm $1: failed (exit $2; message above); finished trials are kept; "
    "once the cause is fixed, run $3\" >&2 ;;\n"
    "  esac\n"
    "}\n";

// The lines every script starts its body with: strict bash, the binary and its check.
std::string binary_check(const SlurmJob& job, const std::string& who) {
  return fmt::format(
      "set -euo pipefail\n"
      "mightysim={binary}\n"
      "mightysim_sha256={hash}\n"
      "config={config}\n"
      "results={out}\n"
      "shards={shards}\n"
      "layout={layout}\n"
      "# Every shard must run the same build: results are bit-identical for one build only.\n"
      "found=$(sha256sum \"$mightysim\" 2>/dev/null) || found=unreadable\n"
      "found=${{found%% *}}\n"
      "if [[ $found != \"$mightysim_sha256\" ]]; then\n"
      "  echo \"mightysim slurm {who}: error: $mightysim has SHA-256 $found, not the build this "
      "script was written for ($mightysim_sha256); run it with that build, or write new scripts "
      "with this one (mightysim slurm) for a new --out folder\" >&2\n"
      "  exit 2\n"
      "fi\n"
      "{explain}",
      fmt::arg("explain", kExplain), fmt::arg("binary", shell_quote(job.binary.string())),
      fmt::arg("hash", job.binary_sha256), fmt::arg("config", shell_quote(job.config.string())),
      fmt::arg("out", shell_quote(job.out.string())), fmt::arg("shards", job.shards),
      fmt::arg("layout", job.layout == SlurmLayout::separate ? "separate" : "shared"),
      fmt::arg("who", who));
}

std::string resource_lines(const SlurmJob& job, int cpus) {
  std::string out = fmt::format("#SBATCH --cpus-per-task={}\n", cpus);
  if (!job.time.empty()) out += fmt::format("#SBATCH --time={}\n", job.time);
  if (!job.mem.empty()) out += fmt::format("#SBATCH --mem={}\n", job.mem);
  if (!job.partition.empty()) out += fmt::format("#SBATCH --partition={}\n", job.partition);
  if (!job.account.empty()) out += fmt::format("#SBATCH --account={}\n", job.account);
  return out;
}

}  // namespace

fs::path slurm_folder(const fs::path& out) {
  return out / "slurm";
}
fs::path slurm_logs_folder(const fs::path& out) {
  return slurm_folder(out) / "logs";
}
fs::path slurm_shard_folder(const fs::path& out, int task) {
  return slurm_folder(out) / "shards" / std::to_string(task);
}

void validate_slurm_job(const SlurmJob& job) {
  if (job.shards < 1 || job.shards > job.trials)
    throw InputError(
        fmt::format("--shards {}: the study has {} trials; give 1 to {} (one array task per shard)",
                    job.shards, job.trials, job.trials));
  if (job.cpus_per_task < 1 || job.cpus_per_task > 1024)
    throw InputError(fmt::format("--cpus-per-task {}: must be in [1, 1024]", job.cpus_per_task));
  if (!job.time.empty() && !is_slurm_time(job.time))
    throw InputError(
        fmt::format("--time {}: expected HH:MM:SS or D-HH:MM:SS (for example 02:00:00)", job.time));
  if (!job.mem.empty() && !is_slurm_memory(job.mem))
    throw InputError(fmt::format(
        "--mem {}: expected megabytes, or a number with a K, M, G or T suffix (for example 4G)",
        job.mem));
  if (!job.partition.empty() && !is_slurm_name(job.partition))
    throw InputError(
        fmt::format("--partition '{}': expected up to 64 letters, digits, _ . + -", job.partition));
  if (!job.account.empty() && !is_slurm_name(job.account))
    throw InputError(
        fmt::format("--account '{}': expected up to 64 letters, digits, _ . + -", job.account));
  if (!safe_in_sbatch_line(job.out.string()))
    throw InputError(fmt::format(
        "--out '{}': the folder's path goes into #SBATCH --output lines; use one without spaces, "
        "quotes, %, $, ` or \\",
        job.out.string()));
}

SlurmScripts make_slurm_scripts(const SlurmJob& job) {
  const bool separate = job.layout == SlurmLayout::separate;
  const std::string logs = slurm_logs_folder(job.out).string();
  const std::string study_script = (slurm_folder(job.out) / "study.sbatch").string();
  const std::string report_script = (slurm_folder(job.out) / "report.sbatch").string();
  const std::string header = fmt::format(
      "#!/bin/bash\n"
      "# Written by `mightysim slurm` (mightysim {version}) for the study '{name}' "
      "({trials} trials, {shards} shards, {layout} layout); docs/cluster.md. Submit with:\n"
      "#   jid=$(sbatch --parsable {study})\n"
      "#   sbatch --dependency=afterok:$jid {report}\n",
      fmt::arg("version", job.program_version), fmt::arg("name", job.study_name),
      fmt::arg("trials", job.trials), fmt::arg("shards", job.shards),
      fmt::arg("layout", separate ? "separate" : "shared"),
      fmt::arg("study", shell_quote(study_script)), fmt::arg("report", shell_quote(report_script)));

  SlurmScripts scripts;
  scripts.study = header;
  scripts.study += fmt::format(
      "# Task i of the array runs shard i/{shards} of the trials{where}.\n"
      "#SBATCH --job-name=mightysim-{name}\n"
      "#SBATCH --array=1-{shards}\n"
      "{resources}"
      "#SBATCH --output={logs}/study-%A_%a.out\n",
      fmt::arg("shards", job.shards), fmt::arg("name", job.study_name),
      fmt::arg("where", separate ? " into its own folder slurm/shards/<i>" : ""),
      fmt::arg("resources", resource_lines(job, job.cpus_per_task)), fmt::arg("logs", logs));
  scripts.study += binary_check(job, "task ${SLURM_ARRAY_TASK_ID:-?}");
  scripts.study += fmt::format(
      "task=${{SLURM_ARRAY_TASK_ID:-}}\n"
      "if ! [[ $task =~ ^[0-9]+$ ]] || ((task < 1 || task > shards)); then\n"
      "  echo \"mightysim slurm task: error: SLURM_ARRAY_TASK_ID='$task' is not a shard in "
      "1..$shards; submit this script with sbatch (its --array=1-$shards, or some of those "
      "tasks)\" >&2\n"
      "  exit 2\n"
      "fi\n"
      "{folder}"
      "# The folder decides: resume the study it holds (the config must still be the "
      "manifest's), or start it.\n"
      "if [[ -f $folder/manifest.json ]]; then start=(--resume \"$folder\"); else start=(--out "
      "\"$folder\"); fi\n"
      "echo \"mightysim slurm task $task of $shards on ${{HOSTNAME:-?}}: mightysim study "
      "${{start[*]}}\"\n"
      "{trap}"
      "\"$mightysim\" study \"${{start[@]}}\" --config \"$config\" --shard \"$task/$shards\" "
      "--threads {threads} --no-report || status=$?\n"
      "explain \"task $task\" \"$status\" \"the task again: sbatch --array=$task {study}, and "
      "the report after it: sbatch --dependency=afterok:<its job id> {report}\"\n"
      "exit \"$status\"\n",
      fmt::arg("folder", separate ? "folder=$results/slurm/shards/$task\n" : "folder=$results\n"),
      fmt::arg("threads", job.cpus_per_task), fmt::arg("trap", kTrap),
      fmt::arg("study", shell_quote(study_script)), fmt::arg("report", shell_quote(report_script)));

  scripts.report = header;
  scripts.report += fmt::format(
      "# The study's report{merge}, once every task of the array succeeded (afterok); when one "
      "failed, Slurm cancels this job (its dependency can never be met).\n"
      "#SBATCH --job-name=mightysim-{name}-report\n"
      "{resources}"
      "#SBATCH --output={logs}/report-%j.out\n"
      "#SBATCH --kill-on-invalid-dep=yes\n",
      fmt::arg("merge",
               separate ? ", after merging the shards' folders into the results folder" : ""),
      fmt::arg("name", job.study_name), fmt::arg("resources", resource_lines(job, 1)),
      fmt::arg("logs", logs));
  scripts.report += binary_check(job, "report");
  scripts.report += kTrap;
  if (separate)
    scripts.report +=
        "if [[ ! -f $results/manifest.json ]]; then\n"
        "  shard_folders=()\n"
        "  for ((i = 1; i <= shards; ++i)); do shard_folders+=(\"$results/slurm/shards/$i\"); "
        "done\n"
        "  \"$mightysim\" merge \"${shard_folders[@]}\" --out \"$results\" || status=$?\n"
        "fi\n"
        "if ((status == 0)); then \"$mightysim\" report \"$results\" || status=$?; fi\n";
  else
    scripts.report += "\"$mightysim\" report \"$results\" || status=$?\n";
  scripts.report += fmt::format("explain report \"$status\" \"it again: sbatch {}\"\n",
                                shell_quote(report_script));
  scripts.report += "exit \"$status\"\n";
  return scripts;
}

std::optional<std::string> script_variable(std::string_view script, std::string_view name) {
  const std::string key = fmt::format("\n{}=", name);
  const auto at = script.find(key);
  if (at == std::string_view::npos) return std::nullopt;
  const auto start = at + key.size();
  const auto end = script.find('\n', start);
  return std::string(script.substr(start, end == std::string_view::npos ? end : end - start));
}

std::string shell_quote(std::string_view text) {
  const bool safe = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("/._-+,:=@").find(c) != std::string_view::npos;
  });
  if (safe) return std::string(text);
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace mightysim
