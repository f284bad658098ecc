#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mightysim/core/error.hpp"
#include "mightysim/pso/pso.hpp"

namespace mightysim {
namespace {

// Maximising, so the objectives are negated.
double neg_sphere(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v * v;
  return -s;
}

double neg_rastrigin(std::span<const double> x) {
  double s = 10.0 * x.size();
  for (double v : x) s += v * v - 10 * std::cos(2 * std::numbers::pi * v);
  return -s;
}

// Clerc and Kennedy's constriction-equivalent parameters: inside the stability region.
PsoConfig stable(int particles, int generations, double range) {
  PsoConfig c;
  c.particles = particles;
  c.generations = generations;
  c.w = 0.7298;
  c.c1 = c.c2 = 1.49618;
  c.init_range = range;
  return c;
}

TEST(Pso, ConvergesOnTheSphereWithStableParameters) {
  const int dim = 10;
  Pso pso(stable(20, 300, 5.0), dim, 42);
  pso.run(batch_of(neg_sphere, dim), nullptr);
  EXPECT_GT(pso.gbest_fitness(), -1e-6);  // within 300 generations
}

TEST(Pso, FindsTheGlobalOptimumOfRastriginIn2D) {
  const int dim = 2;
  Pso pso(stable(30, 200, 5.12), dim, 7);
  pso.run(batch_of(neg_rastrigin, dim), nullptr);
  EXPECT_GT(pso.gbest_fitness(),
            -1e-6);  // the global optimum 0 at the origin, within 200 generations
  for (double v : pso.gbest_position()) EXPECT_NEAR(v, 0.0, 1e-3);
}

TEST(Pso, TheGbestCurveNeverDecreasesAndGenerationZeroIsRecorded) {
  Pso pso(stable(10, 50, 1.0), 3, 1);
  std::vector<GenerationRecord> records;
  pso.run(batch_of(neg_sphere, 3), [&](const GenerationRecord& r) { records.push_back(r); });
  ASSERT_EQ(records.size(), 51u);  // generations 0..50
  EXPECT_EQ(records[0].generation, 0);
  for (std::size_t g = 1; g < records.size(); ++g) {
    EXPECT_GE(records[g].gbest_fitness, records[g - 1].gbest_fitness);
    EXPECT_GE(records[g].gbest_fitness, records[g].population_best);
  }
}

TEST(Pso, ZeroGenerationsEvaluatesOnlyTheInitialSwarm) {
  PsoConfig c = stable(4, 0, 0.5);
  Pso pso(c, 2, 3);
  int calls = 0;
  pso.run(
      [&](std::span<const double>, std::span<double> f) {
        ++calls;
        for (double& v : f) v = 1;
      },
      nullptr);
  EXPECT_EQ(calls, 1);
  for (double v : pso.velocities()) EXPECT_EQ(v, 0.0);
  for (double v : pso.positions()) {
    EXPECT_GE(v, -0.5);
    EXPECT_LT(v, 0.5);
  }
}

TEST(Pso, PaperParametersFollowTheUpdateEquationsByHand) {
  // Two particles in 1-D with the paper's w = 0.8, c1 = c2 = 2. Fitness = -x^2 at
  // x = (0.5, -0.25)... the initial positions are drawn, so set them through a first
  // evaluation and check one update with chosen random numbers:
  //   v' = 0.8 v + 2 r1 (pbest - x) + 2 r2 (gbest - x),  x' = x + v'.
  PsoConfig c;
  c.particles = 2;
  c.generations = 1;
  Pso pso(c, 1, 11);
  pso.initialise(batch_of(neg_sphere, 1));
  const double x0 = pso.positions()[0], x1 = pso.positions()[1];
  const double g = std::abs(x0) <= std::abs(x1) ? x0 : x1;  // the better particle is the gbest
  EXPECT_EQ(pso.gbest_position()[0], g);
  // r1, r2 per particle: (0.25, 0.5) and (1.0, 0.75). pbest = x at generation 0, so the
  // cognitive term vanishes and v = 2 r2 (g - x).
  pso.move_with(std::vector<double>{0.25, 0.5, 1.0, 0.75});
  EXPECT_DOUBLE_EQ(pso.velocities()[0], 2 * 0.5 * (g - x0));
  EXPECT_DOUBLE_EQ(pso.velocities()[1], 2 * 0.75 * (g - x1));
  EXPECT_DOUBLE_EQ(pso.positions()[0], x0 + 2 * 0.5 * (g - x0));
  // A second update with inertia and a cognitive term, computed from the stored state.
  const double v1 = pso.velocities()[1], p1 = pso.pbest_positions()[1], x1b = pso.positions()[1];
  pso.move_with(std::vector<double>{0.0, 0.0, 0.5, 0.25});
  EXPECT_DOUBLE_EQ(pso.velocities()[1], 0.8 * v1 + 2 * 0.5 * (p1 - x1b) + 2 * 0.25 * (g - x1b));
}

TEST(Pso, VelocityClampLimitsEachComponent) {
  PsoConfig c = stable(5, 0, 10.0);
  c.vmax = 0.01;
  Pso pso(c, 3, 2);
  pso.initialise(batch_of(neg_sphere, 3));
  pso.move_with(std::vector<double>(30, 1.0));
  for (double v : pso.velocities()) EXPECT_LE(std::abs(v), 0.01);
}

TEST(Pso, InvalidParametersThrowNamingTheKey) {
  const auto expect_throw = [](PsoConfig c, const std::string& key) {
    try {
      Pso pso(c, 2, 1);
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  PsoConfig c;
  c.particles = 0;
  expect_throw(c, "pso.particles");
  c = {};
  c.w = 2.0;
  expect_throw(c, "pso.w");
  c = {};
  c.c1 = -1;
  expect_throw(c, "pso.c1");
  c = {};
  c.c2 = std::nan("");
  expect_throw(c, "pso.c2");
  c = {};
  c.vmax = -1;
  expect_throw(c, "pso.vmax");
}

TEST(Pso, SameSeedSameRunOtherSeedOtherRun) {
  const auto run = [](std::uint64_t seed) {
    Pso pso(stable(8, 20, 2.0), 4, seed);
    std::vector<double> curve;
    pso.run(batch_of(neg_rastrigin, 4),
            [&](const GenerationRecord& r) { curve.push_back(r.gbest_fitness); });
    curve.insert(curve.end(), pso.gbest_position().begin(), pso.gbest_position().end());
    return curve;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

}  // namespace
}  // namespace mightysim
