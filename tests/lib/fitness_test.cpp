// The two-phase fitness of the paper's text, with scripted controllers whose fitness is
// computed by hand in the comments.
#include <gtest/gtest.h>

#include <numbers>

#include "mightysim/core/rng.hpp"
#include "test_support.hpp"

namespace mightysim {
namespace {

using testing::constant_wheels;
using testing::run_path;
using testing::scripted_config;

TEST(TwoPhaseFitness, ASpinnerAtTheStartScores5004) {
  // (10, 10) is the corner of 4 cells and lies inside the charger: 4 cells in 5000 coverage
  // steps, then in the charger after charger step 0: bonus 5000 - 0.
  ModelConfig c = scripted_config(10, 10, 0);
  EpisodeResult r;
  run_path(c, constant_wheels(1, -1), &r);
  EXPECT_EQ(r.cells, 4);
  EXPECT_EQ(r.coverage_bonus, 0);
  EXPECT_EQ(r.steps_coverage, 5000);
  EXPECT_EQ(r.charge_bonus, 5000);
  EXPECT_EQ(r.steps_charge, 1);
  EXPECT_EQ(r.coverage, 4);
  EXPECT_EQ(r.charge, 5000);
  EXPECT_EQ(r.fitness, 5004);
}

TEST(TwoPhaseFitness, DrivingStraightIntoTheChargerEarnsTheChargeBonus) {
  // From (30, 10) heading west at 1 per step. Coverage, 10 steps: x = 29 .. 20 on the grid line
  // y = 10 marks columns 3, 4, 5 of rows 1 and 2: 6 cells, no bonus. Charger step 0 reaches
  // x = 19 inside [0, 20]^2: charge bonus 100 - 0. Fitness 6 + 100.
  ModelConfig c = scripted_config(30, 10, std::numbers::pi);
  c.fitness.coverage_steps = 10;
  c.fitness.charge_steps = 100;
  EpisodeResult r;
  run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(r.cells, 6);
  EXPECT_EQ(r.steps_coverage, 10);
  EXPECT_EQ(r.charge_bonus, 100);
  EXPECT_EQ(r.steps_charge, 1);
  EXPECT_EQ(r.fitness, 106);
}

TEST(TwoPhaseFitness, ReachingTheCoverageTargetEndsPhaseOneWithItsBonus) {
  // Target 4 cells: x = 29 (step 0) marks 2 cells of column 5, x = 25 (step 4) adds column 4:
  // 4 cells at step 4, bonus 10 - 4 = 6. The charger phase continues from x = 25: x = 24 - j
  // reaches 20 at charger step j = 4: bonus 100 - 4 = 96. Fitness 4 + 6 + 96.
  ModelConfig c = scripted_config(30, 10, std::numbers::pi);
  c.fitness.coverage_steps = 10;
  c.fitness.charge_steps = 100;
  c.fitness.coverage_target = 4;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(r.cells, 4);
  EXPECT_EQ(r.coverage_bonus, 6);
  EXPECT_EQ(r.steps_coverage, 5);
  EXPECT_EQ(r.charge_bonus, 96);
  EXPECT_EQ(r.steps_charge, 5);
  EXPECT_EQ(r.coverage, 10);
  EXPECT_EQ(r.charge, 96);
  EXPECT_EQ(r.fitness, 106);
  ASSERT_EQ(path.size(), 10u);
  EXPECT_EQ(path[4].phase, Phase::coverage);
  EXPECT_EQ(path[5].phase, Phase::charge);
  EXPECT_EQ(path.back().x, 20.0);
}

TEST(TwoPhaseFitness, TheTargetTestIsGreaterOrEqual) {
  // At a corner the first step marks 4 cells at once; a target of 3 still completes (>=).
  ModelConfig c = scripted_config(10, 10, 0);
  c.fitness.coverage_steps = 50;
  c.fitness.charge_steps = 10;
  c.fitness.coverage_target = 3;
  EpisodeResult r;
  run_path(c, constant_wheels(1, -1), &r);
  EXPECT_EQ(r.cells, 4);
  EXPECT_EQ(r.coverage_bonus, 50);
  EXPECT_EQ(r.fitness, 4 + 50 + 10);
}

TEST(TwoPhaseFitness, FitnessStaysWithinItsBounds) {
  // Any controller: 0 <= fitness <= cells + coverage_steps + charge_steps, and the parts add up.
  ModelConfig c;
  c.fitness.coverage_steps = 300;
  c.fitness.charge_steps = 300;
  Evaluator evaluator(c);
  Rng rng(5);
  std::vector<double> positions(20 * evaluator.shape().weight_count());
  for (double& w : positions) w = rng.uniform(-3, 3);
  std::vector<EpisodeResult> results(20);
  evaluator.evaluate(positions, results);
  for (const auto& r : results) {
    EXPECT_GE(r.fitness, 0);
    EXPECT_LE(r.fitness, 400 + 300 + 300);
    EXPECT_EQ(r.fitness, r.coverage + r.charge);
    EXPECT_EQ(r.coverage, r.cells + r.coverage_bonus);
    EXPECT_LE(r.steps_coverage, 300);
    EXPECT_LE(r.steps_charge, 300);
  }
}

}  // namespace
}  // namespace mightysim
