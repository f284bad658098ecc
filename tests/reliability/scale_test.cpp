// Scale: a study of 1000 runs per condition (20 generations, 200-step budgets) and one of 10000
// generations keep their memory bounded, and a report over such a folder finishes in reasonable
// time. The figures (peak RSS from wait4, wall times) are printed and recorded as test
// properties; docs/performance.md "Reliability and scale" quotes them. Label `long`.
#include <gtest/gtest.h>

#include "process.hpp"

namespace {

using namespace mightysim::test_support;
using V = std::vector<std::string>;

const V kBudgets = {"--fitness.coverage_steps", "200", "--fitness.charge_steps", "200"};

Result study(const std::string& name, const V& extra) {
  const fs::path dir = scratch(name);
  Result r = run(V{"study", "--out", dir.string(), "--quiet", "--no-report", "--threads", "2"} +
                     kBudgets + extra,
                 {}, std::chrono::seconds(900));
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  return r;
}

Result report(const std::string& name) {
  Result r = run(V{"report", (scratch_root() / name).string()}, {}, std::chrono::seconds(300));
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  return r;
}

void record(const std::string& what, const Result& r) {
  ::testing::Test::RecordProperty(what + "_max_rss_kb", std::to_string(r.max_rss_kb));
  ::testing::Test::RecordProperty(what + "_wall_ms",
                                  std::to_string(static_cast<long>(r.wall_seconds * 1000)));
  std::printf("%-28s %8.2f s wall %8ld kB max RSS\n", what.c_str(), r.wall_seconds, r.max_rss_kb);
}

TEST(ScaleLong, ThousandRunsKeepMemoryBoundedAndReportInReasonableTime) {
  const Result small = study("runs10", {"--study.runs", "10", "--pso.generations", "20"});
  const Result big = study("runs1000", {"--study.runs", "1000", "--pso.generations", "20"});
  record("study 3x10 runs", small);
  record("study 3x1000 runs", big);
  // Bounded: 100 times the trials may not cost more than a few MB beyond the small study.
  EXPECT_LT(big.max_rss_kb, small.max_rss_kb + 32 * 1024);
  const Result rep = report("runs1000");
  record("report 3x1000 runs", rep);
  EXPECT_NE(rep.output.find("3000 of 3000 trials complete"), std::string::npos) << rep.output;
  EXPECT_LT(rep.wall_seconds, 120.0);
  EXPECT_LT(rep.max_rss_kb, 256 * 1024);
}

TEST(ScaleLong, TenThousandGenerationsKeepMemoryBoundedAndReportInReasonableTime) {
  const Result small = study("gens100", {"--study.runs", "1", "--pso.generations", "100"});
  const Result big = study("gens10000", {"--study.runs", "1", "--pso.generations", "10000"});
  record("study 3x1 run, 100 gens", small);
  record("study 3x1 run, 10000 gens", big);
  // A trial buffers its generations.csv (about 1 MB here) and nothing else grows.
  EXPECT_LT(big.max_rss_kb, small.max_rss_kb + 32 * 1024);
  const Result rep = report("gens10000");
  record("report 10000 gens", rep);
  EXPECT_LT(rep.wall_seconds, 120.0);
  EXPECT_LT(rep.max_rss_kb, 256 * 1024);
}

}  // namespace
