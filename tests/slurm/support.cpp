#include "support.hpp"

#include <algorithm>
#include <sstream>

namespace mightysim::slurm_test {

Result run_program(std::vector<std::string> argv, const std::vector<std::string>& env) {
  SpawnOptions options;
  if (argv.front() != "mightysim") options.program = argv.front();
  options.env = env;
  argv.erase(argv.begin());
  return run(argv, options);
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string quick_config(int generations, const std::string& name) {
  std::string text = slurp(fs::path(kSource) / "configs" / "quick.ini");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "configs/quick.ini has no '" << from << "'";
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("generations = 20\n", fmt::format("generations = {}\n", generations));
  replace("name = quick\n", fmt::format("name = {}\n", name));
  return text;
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

std::vector<std::string> complete_trial_keys(const fs::path& dir) {
  std::vector<std::string> keys;
  for (const fs::path& trial : complete_trial_dirs(dir))
    keys.push_back(trial.parent_path().filename().string() + "/" + trial.filename().string());
  std::sort(keys.begin(), keys.end());
  return keys;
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
