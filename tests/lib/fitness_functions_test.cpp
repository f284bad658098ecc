// The registry's functions: bounds and components with scripted controllers (hand-computed in
// the comments), the battery model, and the robust function's noise and determinism.
#include <gtest/gtest.h>

#include <numbers>

#include "mightysim/config/parameters.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/core/rng.hpp"
#include "mightysim/experiment/training.hpp"
#include "mightysim/fitness/fitness.hpp"
#include "test_support.hpp"

namespace mightysim {
namespace {

using testing::constant_wheels;
using testing::run_path;
using testing::scripted_config;

void set(ModelConfig& c, const std::string& key, const std::string& value) {
  find_parameter(key)->set(c, {value});
}

TEST(FitnessRegistry, ListsEveryFunctionWithItsParameters) {
  const std::string list = describe_fitness_functions();
  for (const char* name :
       {"two_phase", "coverage_only", "charge_only", "weighted", "battery", "robust"})
    EXPECT_NE(list.find(std::string("\n") + name + "\n"), std::string::npos) << name;
  EXPECT_NE(list.find("fitness.recover_cells"), std::string::npos);
  EXPECT_NE(list.find("fitness.episodes"), std::string::npos);
  ModelConfig c;
  c.fitness.function = "nope";
  try {
    c.validate();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("known: two_phase, coverage_only"), std::string::npos)
        << e.what();
  }
}

// The registry says which function wraps another (robust), and the kernel's plan carries the
// wrapper's protocol: no code needs a function's name to tell.
TEST(FitnessRegistry, SaysWhichFunctionWrapsABase) {
  for (const auto& f : fitness_functions()) {
    EXPECT_EQ(f.wraps_a_base, f.name == "robust") << f.name;
    ModelConfig c;
    c.fitness.function = f.name;
    const FitnessPlan plan = fitness_plan(c.fitness, c.fitness_context());
    EXPECT_EQ(plan.robust.has_value(), f.wraps_a_base) << f.name;
  }
}

TEST(FitnessFunctions, CoverageOnlyStopsAfterPhaseOne) {
  // From (30, 10) west: 10 coverage moves mark 6 cells (see fitness_test.cpp); no charge phase.
  ModelConfig c = scripted_config(30, 10, std::numbers::pi);
  c.fitness.function = "coverage_only";
  c.fitness.coverage_steps = 10;
  c.fitness.charge_steps = 100;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(path.size(), 10u);
  EXPECT_EQ(r.cells, 6);
  EXPECT_EQ(r.charge, 0);
  EXPECT_EQ(r.fitness, 6);
}

TEST(FitnessFunctions, ChargeOnlyStartsSeekingTheCharger) {
  // From (30, 10) west with the battery input low at once: x = 29 - j reaches 20 at j = 9,
  // bonus 100 - 9 = 91; no cells are counted.
  ModelConfig c = scripted_config(30, 10, std::numbers::pi);
  c.fitness.function = "charge_only";
  c.fitness.charge_steps = 100;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(path.size(), 10u);
  EXPECT_EQ(path[0].phase, Phase::charge);
  EXPECT_EQ(r.charge_bonus, 91);
  EXPECT_EQ(r.cells, 0);
  EXPECT_EQ(r.fitness, 91);
}

TEST(FitnessFunctions, WeightedScalesEachComponent) {
  // The hand case of fitness_test.cpp (6 cells, charge bonus 100) with alpha 2, beta 0.5.
  ModelConfig c = scripted_config(30, 10, std::numbers::pi);
  c.fitness.function = "weighted";
  c.fitness.coverage_steps = 10;
  c.fitness.charge_steps = 100;
  set(c, "fitness.alpha", "2");
  set(c, "fitness.beta", "0.5");
  EpisodeResult r;
  run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(r.coverage, 12);
  EXPECT_EQ(r.charge, 50);
  EXPECT_EQ(r.fitness, 62);
  set(c, "fitness.alpha", "-1");
  EXPECT_THROW(c.validate(), InputError);
}

// fitness_max, each function's bound from its parameters, by hand:
// - two_phase, the paper's text: 400 cells + coverage bonus 5000 (target at step 0) + charge
//   bonus 5000 = 10400 (the paper's "highest possible fitness").
// - the listing's target 100 `exactly`: cells end at 100 when it is hit (+ 5000) or, missed, at
//   most 400 with no bonus: max(100 + 5000, 400) + 5000 = 10100; `at_least` 100: the move that
//   reached it marked at most 4 cells, so at most 103 + 5000 + 5000 = 10103.
// - coverage_only 400 + 5000; charge_only 5000; weighted alpha 2, beta 0.5: 2 * 5400 + 0.5 * 5000.
// - battery: horizon 20000 steps x 0.05 + at most the 400 cells (recover_cells: at most 4 new
//   cells a step, 80000); robust: its base function's bound (components are means).
TEST(FitnessRegistry, FitnessMaxIsEachFunctionsBoundFromItsParameters) {
  const auto max_of = [](const std::vector<std::pair<std::string, std::string>>& keys) {
    ModelConfig c;
    for (const auto& [k, v] : keys) set(c, k, v);
    c.validate();
    return fitness_max(c.fitness, c.fitness_context());
  };
  EXPECT_EQ(max_of({}), 10400.0);
  EXPECT_EQ(max_of({{"fitness.coverage_target", "100"}, {"fitness.coverage_test", "exactly"}}),
            10100.0);
  EXPECT_EQ(max_of({{"fitness.coverage_target", "100"}}), 10103.0);
  EXPECT_EQ(max_of({{"fitness.coverage_target", "399"}}), 10400.0);  // 399 + 3 > 400 cells
  EXPECT_EQ(max_of({{"fitness.charge_steps", "0"}}), 5400.0);
  EXPECT_EQ(max_of({{"fitness.function", "coverage_only"}}), 5400.0);
  EXPECT_EQ(max_of({{"fitness.function", "charge_only"}}), 5000.0);
  EXPECT_EQ(
      max_of({{"fitness.function", "weighted"}, {"fitness.alpha", "2"}, {"fitness.beta", "0.5"}}),
      13300.0);
  EXPECT_EQ(max_of({{"fitness.function", "battery"}}), 400 + 0.05 * 20000);
  EXPECT_EQ(max_of({{"fitness.function", "battery"}, {"fitness.recover_cells", "true"}}),
            80000 + 0.05 * 20000);
  EXPECT_EQ(max_of({{"fitness.function", "robust"}}), 10400.0);
  EXPECT_EQ(max_of({{"fitness.function", "robust"}, {"fitness.base", "charge_only"}}), 5000.0);
  // A smaller world: 10 x 10 cells of 10.
  EXPECT_EQ(
      max_of(
          {{"world.cell", "10"}, {"fitness.coverage_steps", "50"}, {"fitness.charge_steps", "20"}}),
      100.0 + 50 + 20);
}

TEST(Battery, StayingInTheChargerNeverDepletes) {
  // Spinning at the start inside the charger: drain 0.0001, recharge 0.01 per step, so the level
  // stays at 1 and the episode runs to the horizon: 4 cells + 0.05 * 3000 steps.
  ModelConfig c = scripted_config(10, 10, 0);
  c.fitness.function = "battery";
  set(c, "fitness.horizon", "3000");
  EpisodeResult r;
  run_path(c, constant_wheels(1, -1), &r);
  EXPECT_EQ(r.steps_coverage, 3000);
  EXPECT_EQ(r.cells, 4);
  EXPECT_DOUBLE_EQ(r.charge, 150);
  EXPECT_DOUBLE_EQ(r.fitness, 154);
}

TEST(Battery, DrivingAwayDepletesWhenTheLevelReachesZero) {
  // From (50, 50) east at speed 1: 50 moves of 1 unit (drain 0.0001 + 0.0004 each) reach the
  // wall, then 0.0001 per step standing: 1 - 50 * 0.0005 = 0.975 lasts 9750 more steps, so the
  // level reaches 0 at step 9800 (computed below with the same floating-point operations).
  ModelConfig c = scripted_config(50, 50, 0);
  c.fitness.function = "battery";
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  double level = 1;
  int steps = 0;
  while (true) {
    ++steps;
    level -= 0.0001 + 0.0004 * (steps <= 50 ? 1.0 : 0.0);
    if (level <= 0) break;
  }
  EXPECT_NEAR(steps, 9800, 1);
  EXPECT_EQ(r.steps_coverage, steps);
  EXPECT_EQ(static_cast<int>(path.size()), steps);
  EXPECT_EQ(path.back().phase, Phase::charge);  // the level is below 0.5 at the end
  // x = 51..100 marks columns 10..19 of rows 9 and 10 (y = 50 is a grid line): 20 cells.
  EXPECT_EQ(r.cells, 20);
  EXPECT_DOUBLE_EQ(r.fitness, 20 + 0.05 * steps);
}

struct CountingCells {
  int mark(int, double, double) { return 1; }
  void clear(int) { ++clears; }
  int clears = 0;
};

TEST(Battery, RecoveredCellsCountAfreshAfterARechargeToFull) {
  ModelConfig c;
  c.fitness.function = "battery";
  set(c, "fitness.recover_cells", "true");
  set(c, "fitness.drain_per_step", "0.1");
  set(c, "fitness.recharge_per_step", "0.3");
  BatteryTask task(c.fitness);
  task.resize(1);
  task.start(0);
  CountingCells cells;
  MoveInfo away, home;
  home.charged = true;
  // 1 -> 0.9 -> ... -> 0.4 (below 0.5), then in the charger +0.2 net per step back to 1.
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(task.after_move(0, away, cells));
  EXPECT_NEAR(task.battery_input(0), 2 * 0.4 - 1, 1e-12);
  EXPECT_EQ(cells.clears, 0);
  for (int i = 0; i < 3; ++i) task.after_move(0, home, cells);
  EXPECT_EQ(cells.clears, 1);  // full again after the drop: every cell counts afresh
  task.after_move(0, home, cells);
  EXPECT_EQ(cells.clears, 1);  // staying full is no new recovery
  EXPECT_EQ(task.result(0).cells, 10);
  // Without the option, no recovery.
  set(c, "fitness.recover_cells", "false");
  BatteryTask plain(c.fitness);
  plain.resize(1);
  plain.start(0);
  CountingCells other;
  for (int i = 0; i < 6; ++i) plain.after_move(0, away, other);
  for (int i = 0; i < 4; ++i) plain.after_move(0, home, other);
  EXPECT_EQ(other.clears, 0);
}

std::vector<double> random_swarm(const NetworkShape& shape, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> w(static_cast<std::size_t>(n) * shape.weight_count());
  for (double& v : w) v = rng.uniform(-3, 3);
  return w;
}

ModelConfig robust_config() {
  ModelConfig c;
  c.fitness.function = "robust";
  c.fitness.coverage_steps = 300;
  c.fitness.charge_steps = 300;
  set(c, "fitness.episodes", "3");
  return c;
}

TEST(Robust, SameKeySameResultsOtherKeyOthers) {
  const ModelConfig c = robust_config();
  Evaluator e(c);
  const auto swarm = random_swarm(e.shape(), 6, 3);
  std::vector<EpisodeResult> a(6), b(6), other(6);
  const std::vector<std::uint64_t> k1(6, 11), k2(6, 12);
  e.evaluate(swarm, a, k1);
  e.evaluate(swarm, b, k1);
  e.evaluate(swarm, other, k2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
}

TEST(Robust, AllParticlesOfAKeySeeTheSameEpisodes) {
  // Common random numbers: the same network twice in one batch gets the same result, and a
  // network's result does not depend on the other rows.
  const ModelConfig c = robust_config();
  Evaluator e(c);
  auto swarm = random_swarm(e.shape(), 4, 5);
  const std::size_t dim = e.shape().weight_count();
  std::copy_n(swarm.begin(), dim, swarm.begin() + 3 * dim);
  std::vector<EpisodeResult> r(4);
  e.evaluate(swarm, r, std::vector<std::uint64_t>(4, 7));
  EXPECT_EQ(r[0], r[3]);
  EXPECT_EQ(e.evaluate_one(std::span(swarm).subspan(dim, dim), nullptr, 7), r[1]);
}

TEST(Robust, ZeroNoiseAndAFixedStartEqualTheBaseFunction) {
  ModelConfig c = robust_config();
  for (const char* k : {"fitness.sensor_noise", "fitness.whisker_flip", "fitness.motor_noise"})
    set(c, k, "0");
  set(c, "fitness.random_start", "false");
  set(c, "fitness.episodes", "1");
  ModelConfig base = c;
  base.fitness.function = "two_phase";
  Evaluator robust(c), plain(base);
  const auto swarm = random_swarm(robust.shape(), 8, 9);
  std::vector<EpisodeResult> r(8), p(8);
  robust.evaluate(swarm, r, std::vector<std::uint64_t>(8, 1));
  plain.evaluate(swarm, p);
  EXPECT_EQ(r, p);
  // And with noise the results change.
  set(c, "fitness.motor_noise", "0.05");
  Evaluator noisy(c);
  std::vector<EpisodeResult> n(8);
  noisy.evaluate(swarm, n, std::vector<std::uint64_t>(8, 1));
  EXPECT_NE(n, p);
}

TEST(Robust, TrainingIsBitIdenticalForOneSeedAndReplaysItsBest) {
  ModelConfig c = robust_config();
  c.pso.generations = 3;
  const auto csv = [&](std::uint64_t seed) {
    std::string out;
    train(c, seed, [&](const GenerationLog& log) {
      out += generations_csv_line(log);
    });  // replay checked inside
    return out;
  };
  EXPECT_EQ(csv(4), csv(4));
  EXPECT_NE(csv(4), csv(5));
}

TEST(Robust, BadParametersAreRefused) {
  ModelConfig c = robust_config();
  set(c, "fitness.base", "robust");
  EXPECT_THROW(c.validate(), InputError);
  c = robust_config();
  set(c, "fitness.whisker_flip", "1.5");
  EXPECT_THROW(c.validate(), InputError);
  c = robust_config();
  set(c, "fitness.base", "battery");
  set(c, "fitness.horizon", "400");
  EXPECT_NO_THROW(c.validate());
}

// The free share of the start box [2, 18]^2 (area 256), computed by hand for each layout.
TEST(Robust, StartBoxFreeShareAndTheBoxesThatAreRefused) {
  ModelConfig c = robust_config();
  c.world.start = {19, 19, 0};
  EXPECT_DOUBLE_EQ(robust_start_box_free_share(c.fitness, c.fitness_context()), 1.0);
  c.world.obstacles = {{0, 0, 18.5, 18.5}};  // covers the box
  EXPECT_DOUBLE_EQ(robust_start_box_free_share(c.fitness, c.fitness_context()), 0.0);
  EXPECT_THROW(c.validate(), InputError);
  c.world.obstacles = {{0, 0, 17.9, 20}};  // free: 0.1 x 16 = 1.6 of 256
  EXPECT_NEAR(robust_start_box_free_share(c.fitness, c.fitness_context()), 1.6 / 256, 1e-12);
  EXPECT_THROW(c.validate(), InputError);
  c.world.obstacles = {{0, 0, 15.44, 20}};  // free: 2.56 x 16 = 40.96 of 256, 16%
  EXPECT_NEAR(robust_start_box_free_share(c.fitness, c.fitness_context()), 0.16, 1e-12);
  EXPECT_NO_THROW(c.validate());
  // Two overlapping obstacles: [2,10]^2 (64) and [5,12]^2 (49) share [5,10]^2 (25): 88 covered.
  c.world.obstacles = {{0, 0, 10, 10}, {5, 5, 12, 12}};
  EXPECT_NEAR(robust_start_box_free_share(c.fitness, c.fitness_context()), (256.0 - 88.0) / 256,
              1e-12);
  // A point box: free unless an obstacle holds the point; without random starts no check.
  set(c, "fitness.start_low", "11");
  set(c, "fitness.start_high", "11");
  EXPECT_DOUBLE_EQ(robust_start_box_free_share(c.fitness, c.fitness_context()), 0.0);
  EXPECT_THROW(c.validate(), InputError);
  set(c, "fitness.random_start", "false");
  EXPECT_NO_THROW(c.validate());
  set(c, "fitness.start_low", "13");
  set(c, "fitness.start_high", "13");
  EXPECT_DOUBLE_EQ(robust_start_box_free_share(c.fitness, c.fitness_context()), 1.0);
}

}  // namespace
}  // namespace mightysim
