// The Study section's PSO line (docs/report.md, section 1): the rule, topology, neighbours,
// schedule and box of a real tiny study, read from the manifest's canonical configs.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {

using namespace mightysim::test;

std::string pso_line(const std::string& study) {
  TempDir tmp;
  const fs::path ini = tmp.path() / "pso.ini", res = tmp.path() / "res";
  write_text(ini, study +
                      "[pso]\nparticles = 4\ngenerations = 2\n[fitness]\ncoverage_steps = "
                      "50\ncharge_steps = 50\n");
  const auto run = run_mightysim(
      {"study", "--config", ini.string(), "--out", res.string(), "--threads", "1", "--quiet"});
  EXPECT_EQ(run.status, 0) << run.err;
  const std::string md = read_text(res / "report" / "report.md");
  const auto at = md.find("| PSO parameters | ");
  if (at == std::string::npos) return "(no PSO line) " + md;
  return md.substr(at, md.find('\n', at) - at);
}

TEST(ReportStudy, PsoLineOfTheDefaultNamesRuleTopologyAndBoundary) {
  EXPECT_EQ(pso_line("[study]\nruns = 1\ncondition = ff: network.delay=0\n"),
            "| PSO parameters | variant = inertia, topology = gbest, w = 0.8, c1 = 2, c2 = 2, "
            "initial range = 0.5, vmax = 0 (0 = off), boundary = none |");
}

TEST(ReportStudy, PsoLineShowsNeighboursScheduleAndBoundWhereAConditionUsesThem) {
  EXPECT_EQ(
      pso_line("[study]\nruns = 1\n"
               "condition = a: pso.topology=ring, pso.neighbours=2, pso.w=0.9, pso.w_end=0.4\n"
               "condition = b: pso.variant=constriction, pso.c1=2.05, pso.c2=2.05, "
               "pso.boundary=clamp, pso.bound=1\n"),
      "| PSO parameters | variant = inertia (a), constriction (b), topology = ring (a), gbest "
      "(b), neighbours = 2, w (inertia only) = 0.9 (a), 0.8 (b), w_end = 0.4 (a), 0.8 (b), "
      "c1 = 2 (a), 2.05 (b), c2 = 2 (a), 2.05 (b), initial range = 0.5, vmax = 0 (0 = off), "
      "boundary = none (a), clamp (b), bound = 0 (a), 1 (b) |");
}

}  // namespace
