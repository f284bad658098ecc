// Every PSO variant, topology, the inertia schedule and both boxes in one tiny real study
// (docs/pso.md), end to end through the binary: trials complete, the generations.csv
// diagnostics are there, study.csv keeps its columns, the report reads the folder, and the
// files do not depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "results_folder.hpp"

namespace {

using namespace mightysim::test_support;
using V = std::vector<std::string>;

const char* const kConfig = R"([study]
name = pso-variants
runs = 2
seed = 5
condition = inertia_gbest: pso.variant=inertia
condition = inertia_ring: pso.topology=ring
condition = inertia_von_neumann: pso.topology=von_neumann
condition = inertia_random: pso.topology=random, pso.neighbours=3
condition = constriction_gbest: pso.variant=constriction
condition = constriction_ring: pso.variant=constriction, pso.topology=ring, pso.neighbours=4
condition = constriction_von_neumann: pso.variant=constriction, pso.topology=von_neumann
condition = constriction_random: pso.variant=constriction, pso.topology=random
condition = fips_gbest: pso.variant=fips
condition = fips_ring: pso.variant=fips, pso.topology=ring
condition = fips_von_neumann: pso.variant=fips, pso.topology=von_neumann
condition = fips_random: pso.variant=fips, pso.topology=random, pso.neighbours=3
condition = schedule: pso.w=0.9, pso.w_end=0.4
condition = clamp: pso.boundary=clamp, pso.bound=1, pso.vmax=0.5
condition = reflect: pso.boundary=reflect, pso.bound=1, pso.variant=fips, pso.topology=ring

[pso]
particles = 6
generations = 4
c1 = 2.05
c2 = 2.05

[fitness]
coverage_steps = 200
charge_steps = 200
)";
constexpr int kConditions = 15, kRuns = 2, kRows = 5;  // generations 0..4

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) out.push_back(field);
  return out;
}

TEST(StudyCliPso, EveryVariantAndTopologyRunsEndToEnd) {
  const fs::path config = scratch("pso_variants.ini");
  std::ofstream(config) << kConfig;
  const fs::path one = scratch("pso_one_thread"), two = scratch("pso_two_threads");
  const Result r1 = run(
      V{"study", "--config", config.string(), "--out", one.string(), "--threads", "1", "--quiet"});
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  const Result r2 = run(V{"study", "--config", config.string(), "--out", two.string(), "--threads",
                          "2", "--quiet", "--no-report"});
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  expect_same_tree(one, two);
  EXPECT_EQ(complete_trials(one), kConditions * kRuns);

  // The manifest records each condition's variant; the new keys are in config_hash's text.
  const auto manifest = nlohmann::json::parse(slurp(one / "manifest.json"));
  ASSERT_EQ(manifest["conditions"].size(), static_cast<std::size_t>(kConditions));
  EXPECT_EQ(manifest["conditions"][9]["config"]["pso.variant"], "fips");
  EXPECT_EQ(manifest["conditions"][9]["config"]["pso.topology"], "ring");
  EXPECT_EQ(manifest["conditions"][12]["config"]["pso.w_end"], "0.40000000000000002");
  EXPECT_EQ(manifest["conditions"][0]["config"]["pso.w_end"], "0.80000000000000004");  // = w

  // generations.csv: the two diagnostics last, finite, velocity 0 at generation 0.
  for (const fs::path& trial : complete_trial_dirs(one)) {
    std::istringstream csv(slurp(trial / "generations.csv"));
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line,
              "generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,"
              "population_best,swarm_diversity,mean_velocity_norm")
        << trial;
    int rows = 0;
    double moved = 0;
    while (std::getline(csv, line)) {
      const auto f = split_commas(line);
      ASSERT_EQ(f.size(), 8u) << trial << ": " << line;
      const double diversity = std::stod(f[6]), speed = std::stod(f[7]);
      EXPECT_TRUE(std::isfinite(diversity) && diversity > 0) << trial << ": " << line;
      EXPECT_TRUE(std::isfinite(speed) && speed >= 0) << trial << ": " << line;
      if (rows == 0) {
        EXPECT_EQ(speed, 0.0) << trial;
      }
      moved += speed;
      ++rows;
    }
    EXPECT_EQ(rows, kRows) << trial;
    EXPECT_GT(moved, 0) << trial << ": the swarm never moved";
  }
  // study.csv keeps its eight columns: condition, run and the six fitness columns.
  std::istringstream study(slurp(one / "study.csv"));
  std::string line;
  std::getline(study, line);
  EXPECT_EQ(line,
            "condition,run,generation,gbest_fitness,gbest_coverage,gbest_charge,population_mean,"
            "population_best");
  int rows = 0;
  while (std::getline(study, line)) {
    EXPECT_EQ(split_commas(line).size(), 8u) << line;
    ++rows;
  }
  EXPECT_EQ(rows, kConditions * kRuns * kRows);
  // The report read every trial (the reader takes generations.csv's columns by name).
  const std::string report = slurp(one / "report" / "report.md");
  EXPECT_NE(report.find("| fips\\_von\\_neumann |"), std::string::npos);  // Table 1's row
  const std::string trials = std::to_string(kConditions * kRuns);
  EXPECT_NE(report.find("| Trials complete | " + trials + " of " + trials + " |"),
            std::string::npos);
  EXPECT_EQ(report.find("Incomplete results"), std::string::npos);
}

}  // namespace

// The shipped design studies (docs/pso.md, docs/reproduction.md "Ablation") must keep parsing and
// running as the option set grows: each runs end to end at the smallest scale, with every
// condition of its design (sizes counted by hand from the files' comments).
TEST(StudyCliPso, ShippedDesignStudiesRunAtTheSmallestScale) {
  const std::pair<const char*, int> studies[] = {
      {"ablation.ini", 24},         // 3 architectures x 2 states x 2 stops x 2 values of c
      {"pso-variants.ini", 36},     // 3 architectures x 3 update rules x 4 topologies
      {"listing-options.ini", 14},  // the listing profile and 13 leave-one-out conditions
      {"pso-confirm.ini", 6},       // 3 architectures x 2 (rule, topology) pairs
  };
  for (const auto& [name, conditions] : studies) {
    const fs::path out = scratch(std::string("shipped_") + name);
    const Result r =
        run(V{"study", "--config", kSource + "/configs/" + name, "--out", out.string(),
              "--study.runs", "1", "--pso.generations", "1", "--fitness.coverage_steps", "50",
              "--fitness.charge_steps", "50", "--threads", "2", "--quiet", "--no-report"});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.output;
    const auto manifest = nlohmann::json::parse(slurp(out / "manifest.json"));
    EXPECT_EQ(manifest["conditions"].size(), static_cast<std::size_t>(conditions)) << name;
    EXPECT_EQ(complete_trials(out), conditions) << name;
  }
}
