#pragma once
// Output of `mightysim stats`: each result as JSON (the documented schema, docs/stats.md),
// flattened CSV, or Markdown tables in the ToolPak layout.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "mightysim/stats/bootstrap.hpp"
#include "mightysim/stats/compare.hpp"
#include "mightysim/stats/paper.hpp"
#include "mightysim/stats/power.hpp"
#include "mightysim/stats/series.hpp"

namespace mightysim::cli::stats_output {

using Json = nlohmann::ordered_json;

enum class Format { Markdown, Csv, Json };

// "md" / "csv" / "json"; throws stats::InputError otherwise.
Format parse_format(const std::string& name);

Json describe_json(const std::vector<std::string>& labels,
                   const std::vector<stats::Descriptive>& results);
std::string describe_markdown(const std::vector<std::string>& labels,
                              const std::vector<stats::Descriptive>& results);
std::string describe_csv(const std::vector<std::string>& labels,
                         const std::vector<stats::Descriptive>& results);

Json compare_json(const std::string& label_a, const std::string& label_b,
                  const stats::CompareResult& r,
                  const std::optional<stats::BootstrapResult>& bootstrap);
std::string compare_markdown(const std::string& label_a, const std::string& label_b,
                             const stats::CompareResult& r,
                             const std::optional<stats::BootstrapResult>& bootstrap);

Json groups_json(const std::vector<std::string>& labels, const stats::GroupsResult& r);
std::string groups_markdown(const std::vector<std::string>& labels, const stats::GroupsResult& r);

Json series_json(const std::string& label, const stats::SeriesResult& r);
std::string series_markdown(const std::string& label, const stats::SeriesResult& r);

Json paper_json(const stats::PaperVerification& v);
std::string paper_markdown(const stats::PaperVerification& v);
std::string paper_csv(const stats::PaperVerification& v);

// `stats power`: the analysis, and the Monte Carlo check with its seed when one was run.
struct PowerSimulationRun {
  stats::PowerSimulation result;
  std::uint64_t seed = 0;
};
Json power_json(const stats::PowerAnalysis& a, const std::optional<PowerSimulationRun>& sim);
std::string power_markdown(const stats::PowerAnalysis& a,
                           const std::optional<PowerSimulationRun>& sim);

// "key,value" lines, keys the JSON paths joined with '.' (array elements by index); null
// values are empty fields.
std::string flatten_csv(const Json& j);

}  // namespace mightysim::cli::stats_output
