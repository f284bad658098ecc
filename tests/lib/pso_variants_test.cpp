// The PSO variants of docs/pso.md: one update of each rule and each topology checked by hand
// from known random numbers (move_with) or from a seeded engine replayed here, and
// determinism per seed for every combination.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mightysim/config/parameters.hpp"
#include "mightysim/core/error.hpp"
#include "mightysim/experiment/study.hpp"
#include "mightysim/pso/pso.hpp"

namespace mightysim {
namespace {

// The initial swarm as Pso::start draws it: U(-r, r), particle-major.
std::vector<double> drawn_positions(Rng& rng, int particles, int dimension, double range) {
  std::vector<double> x(static_cast<std::size_t>(particles) * dimension);
  for (double& v : x) v = rng.uniform(-range, range);
  return x;
}

// An objective that ignores the positions and hands out the given fitness, particle by particle.
BatchObjective fixed_fitness(std::vector<double> values) {
  return [values](std::span<const double>, std::span<double> fitness) {
    std::copy(values.begin(), values.end(), fitness.begin());
  };
}

void accept_fitness(Pso& pso, std::vector<double> values) {
  pso.accept(values);
}

std::vector<int> as_vector(std::span<const int> s) {
  return {s.begin(), s.end()};
}

PsoConfig small(int particles, int generations = 5) {
  PsoConfig c;
  c.particles = particles;
  c.generations = generations;
  return c;
}

TEST(PsoVariants, ConstrictionFactorOfClercAndKennedy) {
  PsoConfig c;
  c.c1 = c.c2 = 2.05;  // phi = 4.1
  // 2 / |2 - 4.1 - sqrt(4.1^2 - 16.4)|, computed independently (Python float).
  EXPECT_NEAR(c.constriction(), 0.7298437881283576, 1e-15);
  c.c1 = c.c2 = 2.1;  // phi = 4.2
  EXPECT_NEAR(c.constriction(), 0.641742430504416, 1e-15);
}

TEST(PsoVariants, ConstrictionOneUpdateByHand) {
  // Two particles in 1-D, gbest. v' = chi (v + c1 r1 (p - x) + c2 r2 (g - x)), x' = x + v'.
  PsoConfig c = small(2);
  c.variant = PsoVariant::constriction;
  c.c1 = c.c2 = 2.05;
  const double chi = 0.7298437881283576;
  Pso pso(c, 1, 5);
  Rng replay(5);
  const auto x = drawn_positions(replay, 2, 1, 0.5);
  pso.initialise(fixed_fitness({1, 3}));  // particle 1 is the gbest
  ASSERT_EQ(pso.positions()[0], x[0]);
  ASSERT_EQ(pso.gbest_position()[0], x[1]);
  ASSERT_EQ(pso.random_numbers_per_move(), 4u);
  // pbest = x at generation 0: only the social term pulls particle 0; particle 1 stays.
  pso.move_with(std::vector<double>{0.25, 0.5, 0.75, 0.125});
  const double v0 = chi * (0 + 2.05 * 0.25 * (x[0] - x[0]) + 2.05 * 0.5 * (x[1] - x[0]));
  EXPECT_NEAR(v0, 0.7298437881283576 * 1.025 * (x[1] - x[0]), 1e-15);
  EXPECT_DOUBLE_EQ(pso.velocities()[0], v0);
  EXPECT_EQ(pso.velocities()[1], 0.0);
  EXPECT_DOUBLE_EQ(pso.positions()[0], x[0] + v0);
  // Both improve: pbest0 = x0 + v0, the gbest stays at x1 (its fitness 4 > 3, same place).
  accept_fitness(pso, {2, 4});
  const double x0 = pso.positions()[0];
  pso.move_with(std::vector<double>{0.5, 0.5, 0.5, 0.5});
  EXPECT_DOUBLE_EQ(pso.velocities()[0],
                   chi * (v0 + 2.05 * 0.5 * (x0 - x0) + 2.05 * 0.5 * (x[1] - x0)));
}

TEST(PsoVariants, FipsOnARingOneUpdateByHand) {
  // Five particles in 2-D on a ring of radius 1: informants p-1, p+1 (not p). Per dimension,
  // one number per informant: v' = chi (v + sum_n r_n phi (p_n - x) / |N|).
  PsoConfig c = small(5);
  c.variant = PsoVariant::fips;
  c.topology = PsoTopology::ring;
  c.c1 = c.c2 = 2.05;
  const double chi = 0.7298437881283576, phi = 4.1;
  Pso pso(c, 2, 8);
  Rng replay(8);
  const auto x = drawn_positions(replay, 5, 2, 0.5);
  pso.initialise(fixed_fitness({1, 2, 3, 4, 5}));
  EXPECT_EQ(as_vector(pso.informants(0)), (std::vector<int>{4, 1}));
  EXPECT_EQ(as_vector(pso.informants(2)), (std::vector<int>{1, 3}));
  EXPECT_EQ(as_vector(pso.informants(4)), (std::vector<int>{3, 0}));
  ASSERT_EQ(pso.random_numbers_per_move(), 20u);  // 5 particles x 2 dimensions x 2 informants
  std::vector<double> r(20);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = 0.05 * static_cast<double>(i);
  pso.move_with(r);
  // Particle 0: dimension 0 uses r[0] (informant 4) and r[1] (informant 1), dimension 1 r[2], r[3].
  const auto at = [&](int p, int d) { return x[static_cast<std::size_t>(p) * 2 + d]; };
  const double v00 =
      chi * (0 + (r[0] * phi * (at(4, 0) - at(0, 0)) + r[1] * phi * (at(1, 0) - at(0, 0))) / 2);
  const double v01 =
      chi * (0 + (r[2] * phi * (at(4, 1) - at(0, 1)) + r[3] * phi * (at(1, 1) - at(0, 1))) / 2);
  EXPECT_DOUBLE_EQ(pso.velocities()[0], v00);
  EXPECT_DOUBLE_EQ(pso.velocities()[1], v01);
  EXPECT_DOUBLE_EQ(pso.positions()[1], at(0, 1) + v01);
  // Particle 3, dimension 1: r[14], r[15] for informants 2 and 4.
  const double v31 =
      chi * (0 + (r[14] * phi * (at(2, 1) - at(3, 1)) + r[15] * phi * (at(4, 1) - at(3, 1))) / 2);
  EXPECT_DOUBLE_EQ(pso.velocities()[7], v31);
}

TEST(PsoVariants, FipsOnGbestSeesEveryParticleItselfIncluded) {
  PsoConfig c = small(3);
  c.variant = PsoVariant::fips;
  c.c1 = c.c2 = 2.1;  // phi = 4.2
  const double chi = 0.641742430504416, phi = 4.2;
  Pso pso(c, 1, 2);
  Rng replay(2);
  const auto x = drawn_positions(replay, 3, 1, 0.5);
  pso.initialise(fixed_fitness({0, 0, 0}));
  for (int p = 0; p < 3; ++p) EXPECT_EQ(as_vector(pso.informants(p)), (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(pso.random_numbers_per_move(), 9u);
  pso.move_with(std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9});
  const double v1 =
      chi *
      (0 + (0.4 * phi * (x[0] - x[1]) + 0.5 * phi * (x[1] - x[1]) + 0.6 * phi * (x[2] - x[1])) / 3);
  EXPECT_NEAR(pso.velocities()[1], v1, 1e-15);
  EXPECT_DOUBLE_EQ(pso.velocities()[1], v1);
}

TEST(PsoVariants, RingNeighbourhoodBestOneUpdateByHand) {
  // Six particles, pso.neighbours = 4: informants p-2, p-1, p+1, p+2. Inertia rule with the
  // best informant's pbest as the social attractor (gen 0: pbest = x, v = 0).
  PsoConfig c = small(6);
  c.topology = PsoTopology::ring;
  c.neighbours = 4;
  Pso pso(c, 1, 21);
  Rng replay(21);
  const auto x = drawn_positions(replay, 6, 1, 0.5);
  pso.initialise(fixed_fitness({1, 5, 3, 9, 2, 7}));
  EXPECT_EQ(as_vector(pso.informants(0)), (std::vector<int>{4, 5, 1, 2}));
  EXPECT_EQ(as_vector(pso.informants(3)), (std::vector<int>{1, 2, 4, 5}));
  EXPECT_EQ(as_vector(pso.informants(5)), (std::vector<int>{3, 4, 0, 1}));
  pso.move_with(std::vector<double>(12, 0.5));
  // Best informants: 0 -> 5 (fitness 7), 3 -> 5 (7; particle 3's own 9 is not its informant),
  // 5 -> 3 (9), 1 -> 3 (informants 5, 0, 2, 3: 7, 1, 3, 9).
  const auto expected = [&](int p, int best) { return 2 * 0.5 * (x[best] - x[p]); };
  EXPECT_DOUBLE_EQ(pso.velocities()[0], expected(0, 5));
  EXPECT_DOUBLE_EQ(pso.velocities()[3], expected(3, 5));
  EXPECT_DOUBLE_EQ(pso.velocities()[5], expected(5, 3));
  EXPECT_DOUBLE_EQ(pso.velocities()[1], expected(1, 3));
}

TEST(PsoVariants, RingTieGoesToTheFirstInformant) {
  PsoConfig c = small(4);
  c.topology = PsoTopology::ring;
  Pso pso(c, 1, 4);
  Rng replay(4);
  const auto x = drawn_positions(replay, 4, 1, 0.5);
  pso.initialise(fixed_fitness({7, 0, 7, 0}));
  pso.move_with(std::vector<double>(8, 1.0));
  // Particle 1 sees 0 and 2 (both 7): 0; particle 3 sees 2 and 0: 2.
  EXPECT_DOUBLE_EQ(pso.velocities()[1], 2 * 1.0 * (x[0] - x[1]));
  EXPECT_DOUBLE_EQ(pso.velocities()[3], 2 * 1.0 * (x[2] - x[3]));
}

TEST(PsoVariants, VonNeumannLatticeAsPagmoOneUpdateByHand) {
  // 9 particles: a 3 x 3 lattice, p = row * 3 + column; left, right, up, down, wrapped.
  PsoConfig c = small(9);
  c.topology = PsoTopology::von_neumann;
  Pso pso(c, 1, 13);
  Rng replay(13);
  const auto x = drawn_positions(replay, 9, 1, 0.5);
  pso.initialise(fixed_fitness({3, 1, 4, 1.5, 5, 9, 2, 6, 5.5}));
  EXPECT_EQ(as_vector(pso.informants(4)), (std::vector<int>{3, 5, 1, 7}));
  EXPECT_EQ(as_vector(pso.informants(0)), (std::vector<int>{2, 1, 6, 3}));
  EXPECT_EQ(as_vector(pso.informants(8)), (std::vector<int>{7, 6, 5, 2}));
  std::vector<double> r(18, 0.0);
  r[9] = 0.25;  // particle 4's r2
  pso.move_with(r);
  // Particle 4's informants 3, 5, 1, 7 have fitness 1.5, 9, 1, 6: particle 5.
  EXPECT_DOUBLE_EQ(pso.velocities()[4], 2 * 0.25 * (x[5] - x[4]));
  EXPECT_EQ(pso.velocities()[0], 0.0);

  // Thin lattices as pagmo builds them: 6 = 2 x 3 (up and down are the same particle), 7 is
  // prime (1 x 7: up and down are the particle itself).
  PsoConfig c6 = small(6);
  c6.topology = PsoTopology::von_neumann;
  Pso lattice6(c6, 1, 1);
  EXPECT_EQ(as_vector(lattice6.informants(0)), (std::vector<int>{2, 1, 3, 3}));
  EXPECT_EQ(as_vector(lattice6.informants(4)), (std::vector<int>{3, 5, 1, 1}));
  PsoConfig c7 = small(7);
  c7.topology = PsoTopology::von_neumann;
  Pso lattice7(c7, 1, 1);
  EXPECT_EQ(as_vector(lattice7.informants(0)), (std::vector<int>{6, 1, 0, 0}));
}

// The random topology's neighbourhoods from a replayed engine: particle i informs itself and
// K - 1 drawn particles; a particle's informants are listed in ascending order.
std::vector<std::vector<int>> replay_random_neighbourhoods(Rng& replay, int particles, int k) {
  std::vector<std::vector<int>> lists(particles);
  for (int i = 0; i < particles; ++i) {
    lists[i].push_back(i);
    for (int j = 1; j < k; ++j) lists[replay.uniform_index(particles)].push_back(i);
  }
  for (auto& l : lists) std::sort(l.begin(), l.end());
  return lists;
}

TEST(PsoVariants, RandomTopologyDrawsRedrawsAfterNoImprovementAndOneUpdateByHand) {
  const int particles = 5, k = 3, dim = 2;
  PsoConfig c = small(particles);
  c.topology = PsoTopology::random;
  c.neighbours = k;
  Pso pso(c, dim, 9);
  Rng replay(9);
  const auto x = drawn_positions(replay, particles, dim, 0.5);
  const auto first = replay_random_neighbourhoods(replay, particles, k);
  const std::vector<double> f0{2, 8, 1, 5, 3};
  pso.initialise(fixed_fitness(f0));
  std::size_t entries = 0;
  for (int p = 0; p < particles; ++p) {
    EXPECT_EQ(as_vector(pso.informants(p)), first[p]) << p;
    entries += pso.informants(p).size();
  }
  EXPECT_EQ(entries, static_cast<std::size_t>(particles * k));
  // One inertia update: r1 = 0.5, r2 = 0.75; pbest = x, so v = 2 r2 (x_best - x).
  std::vector<double> r;
  for (int i = 0; i < particles * dim; ++i) r.insert(r.end(), {0.5, 0.75});
  pso.move_with(r);
  for (int p = 0; p < particles; ++p) {
    int best = first[p][0];
    for (const int n : first[p])
      if (f0[n] > f0[best]) best = n;
    for (int d = 0; d < dim; ++d)
      EXPECT_DOUBLE_EQ(pso.velocities()[p * dim + d],
                       2 * 0.75 * (x[best * dim + d] - x[p * dim + d]))
          << p << " " << d;
  }
  // No new gbest (8 stays best): the next draws of the engine rewire the swarm.
  accept_fitness(pso, {0, 0, 0, 0, 0});
  const auto second = replay_random_neighbourhoods(replay, particles, k);
  for (int p = 0; p < particles; ++p) EXPECT_EQ(as_vector(pso.informants(p)), second[p]) << p;
  // A new gbest: the neighbourhoods stay.
  accept_fitness(pso, {0, 0, 9, 0, 0});
  for (int p = 0; p < particles; ++p) EXPECT_EQ(as_vector(pso.informants(p)), second[p]) << p;
}

TEST(PsoVariants, LinearInertiaScheduleFromWToWEnd) {
  PsoConfig c = small(2, 3);
  c.w = 0.9;
  c.w_end = 0.5;
  EXPECT_EQ(c.inertia_at(1), 0.9);
  EXPECT_DOUBLE_EQ(c.inertia_at(2), 0.7);
  EXPECT_DOUBLE_EQ(c.inertia_at(3), 0.5);
  // No schedule: exactly w at every generation (the paper's update, bit for bit).
  PsoConfig plain = small(2, 1000);
  for (int g = 1; g <= 1000; ++g) ASSERT_EQ(plain.inertia_at(g), plain.w);
  plain.w_end = plain.w;
  EXPECT_EQ(plain.inertia_at(500), plain.w);
  PsoConfig one = small(2, 1);
  one.w_end = 0.1;
  EXPECT_EQ(one.inertia_at(1), one.w);  // one generation: its move is the first

  // The second move (generation 2) uses w = 0.7 on the velocity of the first.
  Pso pso(c, 1, 3);
  Rng replay(3);
  const auto x = drawn_positions(replay, 2, 1, 0.5);
  pso.initialise(fixed_fitness({1, 2}));
  pso.move_with(std::vector<double>{0, 0.5, 0, 0});
  const double v0 = 2 * 0.5 * (x[1] - x[0]);
  EXPECT_DOUBLE_EQ(pso.velocities()[0], v0);
  accept_fitness(pso, {0, 0});  // no improvement: pbest0 = x0, gbest = x1
  const double x0 = pso.positions()[0];
  pso.move_with(std::vector<double>{0.5, 0.5, 0, 0});
  EXPECT_DOUBLE_EQ(pso.velocities()[0],
                   c.inertia_at(2) * v0 + 2 * 0.5 * (x[0] - x0) + 2 * 0.5 * (x[1] - x0));
}

// Mirrors y into [-b, b] one wall at a time (an independent statement of `reflect`).
std::pair<double, int> fold_by_walls(double y, double b) {
  int crossings = 0;
  while (y > b || y < -b) {
    y = y > b ? 2 * b - y : -2 * b - y;
    ++crossings;
  }
  return {y, crossings};
}

TEST(PsoVariants, BoundaryClampAndReflectOneUpdateByHand) {
  // Two particles in 3-D, particle 1 the gbest; c2 = 10 and r = 1 throw particle 0 far past
  // the box [-0.5, 0.5]: v = 10 (x1 - x0), up to 10 box widths.
  for (const PsoBoundary boundary : {PsoBoundary::clamp, PsoBoundary::reflect}) {
    PsoConfig c = small(2);
    c.c2 = 10;
    c.boundary = boundary;
    c.bound = 0.5;
    Pso pso(c, 3, 4);
    Rng replay(4);
    const auto x = drawn_positions(replay, 2, 3, 0.5);
    pso.initialise(fixed_fitness({0, 1}));
    pso.move_with(std::vector<double>(12, 1.0));
    int crossed = 0, folded_twice = 0;
    for (int d = 0; d < 3; ++d) {
      const double v = 10 * 1.0 * (x[3 + d] - x[d]);
      const double raw = x[d] + v;
      const bool outside = raw > 0.5 || raw < -0.5;
      crossed += outside;
      if (boundary == PsoBoundary::clamp) {
        EXPECT_EQ(pso.positions()[d], outside ? (raw > 0 ? 0.5 : -0.5) : raw) << d;
        EXPECT_EQ(pso.velocities()[d], outside ? 0.0 : v) << d;
      } else {
        const auto [expected, crossings] = fold_by_walls(raw, 0.5);
        folded_twice += crossings >= 2;
        EXPECT_NEAR(pso.positions()[d], expected, 1e-14) << d;
        EXPECT_EQ(pso.velocities()[d], crossings % 2 ? -v : v) << d;
      }
      EXPECT_LE(std::abs(pso.positions()[d]), 0.5);
    }
    EXPECT_EQ(crossed, 3) << "the test must throw particle 0 out of the box";
    if (boundary == PsoBoundary::reflect) {
      EXPECT_GE(folded_twice, 1);
    }
  }
}

TEST(PsoVariants, ReflectOneWallIsExact) {
  // x0 = 0.267 (seed 6), v = 4 r2 (x1 - x0) = 0.5 up to rounding: past 0.5, so mirrored to
  // 2 * 0.5 - (x0 + v), with v reversed.
  PsoConfig c = small(2);
  c.boundary = PsoBoundary::reflect;
  c.bound = 0.5;
  c.c2 = 4;
  Pso pso(c, 1, 6);
  Rng replay(6);
  const auto x = drawn_positions(replay, 2, 1, 0.5);
  pso.initialise(fixed_fitness({0, 1}));
  const double r2 = 0.5 / (4 * (x[1] - x[0]));
  ASSERT_GT(r2, 0);
  ASSERT_LT(r2, 1);
  pso.move_with(std::vector<double>{0, r2, 0, 0});
  const double v = 4 * r2 * (x[1] - x[0]);
  const double raw = x[0] + v;
  ASSERT_GT(raw, 0.5);
  EXPECT_DOUBLE_EQ(pso.positions()[0], 1.0 - raw);
  EXPECT_EQ(pso.velocities()[0], -v);
}

TEST(PsoVariants, BoxHoldsADivergentSwarm) {
  // w = 1.9: velocities grow geometrically; clamp and reflect keep every position in the box.
  for (const PsoBoundary boundary : {PsoBoundary::clamp, PsoBoundary::reflect}) {
    PsoConfig c = small(8, 60);
    c.w = 1.9;
    c.boundary = boundary;
    c.bound = 2;
    Pso pso(c, 4, 31);
    pso.run(batch_of([](std::span<const double> v) { return -std::abs(v[0] - 1); }, 4),
            [&](const GenerationRecord&) {
              for (double v : pso.positions()) ASSERT_LE(std::abs(v), 2.0);
            });
  }
}

TEST(PsoVariants, DiagnosticsByHand) {
  // Two particles: each lies half their distance from the centroid.
  PsoConfig c = small(2);
  Pso pso(c, 2, 12);
  Rng replay(12);
  const auto x = drawn_positions(replay, 2, 2, 0.5);
  pso.initialise(fixed_fitness({0, 1}));
  const double half = std::hypot(x[0] - x[2], x[1] - x[3]) / 2;
  EXPECT_DOUBLE_EQ(pso.last().swarm_diversity, half);
  EXPECT_EQ(pso.last().mean_velocity_norm, 0.0);  // generation 0: velocities 0
  pso.move_with(std::vector<double>{0, 0.5, 0, 0.25, 0, 0, 0, 0});
  const GenerationRecord& r = pso.accept(std::vector<double>{0, 0});
  const auto v = pso.velocities();
  const auto p = pso.positions();
  EXPECT_DOUBLE_EQ(r.mean_velocity_norm, (std::hypot(v[0], v[1]) + std::hypot(v[2], v[3])) / 2);
  EXPECT_DOUBLE_EQ(r.swarm_diversity, std::hypot(p[0] - p[2], p[1] - p[3]) / 2);
  EXPECT_EQ(v[2], 0.0);  // the gbest particle did not move
  // Three particles in 1-D: the mean absolute distance to their mean.
  Pso three(small(3), 1, 1);
  three.initialise(fixed_fitness({0, 0, 0}));
  const auto y = three.positions();
  const double centroid = (y[0] + y[1] + y[2]) / 3;
  EXPECT_DOUBLE_EQ(
      three.last().swarm_diversity,
      (std::abs(y[0] - centroid) + std::abs(y[1] - centroid) + std::abs(y[2] - centroid)) / 3);
}

TEST(PsoVariants, EveryVariantAndTopologyIsDeterministicPerSeed) {
  const auto neg_sphere = [](std::span<const double> x) {
    double s = 0;
    for (double v : x) s += (v - 0.3) * (v - 0.3);
    return -s;
  };
  for (const PsoVariant variant : {PsoVariant::inertia, PsoVariant::constriction, PsoVariant::fips})
    for (const PsoTopology topology :
         {PsoTopology::gbest, PsoTopology::ring, PsoTopology::von_neumann, PsoTopology::random}) {
      PsoConfig c = small(6, 15);
      c.variant = variant;
      c.topology = topology;
      c.c1 = c.c2 = 2.05;
      c.w = 0.7;
      c.w_end = 0.4;
      c.neighbours = topology == PsoTopology::random ? 3 : 2;
      c.boundary = PsoBoundary::reflect;
      c.bound = 1;
      const auto run = [&](std::uint64_t seed) {
        Pso pso(c, 3, seed);
        std::vector<double> trace;
        pso.run(batch_of(neg_sphere, 3), [&](const GenerationRecord& r) {
          trace.insert(trace.end(), {r.gbest_fitness, r.population_mean, r.swarm_diversity,
                                     r.mean_velocity_norm});
        });
        trace.insert(trace.end(), pso.positions().begin(), pso.positions().end());
        return trace;
      };
      SCOPED_TRACE(::testing::Message() << "variant " << static_cast<int>(variant) << " topology "
                                        << static_cast<int>(topology));
      const auto a = run(3);
      EXPECT_EQ(a, run(3));
      EXPECT_NE(a, run(4));
      for (double v : a) EXPECT_TRUE(std::isfinite(v));
    }
}

TEST(PsoVariants, InvalidOptionsThrowNamingTheKeyAndValue) {
  const auto message = [](const PsoConfig& c) -> std::string {
    try {
      c.validate();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  PsoConfig c;
  c.variant = PsoVariant::constriction;  // the paper's c1 = c2 = 2
  std::string m = message(c);
  EXPECT_NE(m.find("pso.variant = constriction: needs phi = pso.c1 + pso.c2 > 4"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("2 + 2 = 4"), std::string::npos) << m;
  EXPECT_NE(m.find("2.05"), std::string::npos) << m;
  c.variant = PsoVariant::fips;
  EXPECT_NE(message(c).find("pso.variant = fips"), std::string::npos);
  c.c1 = c.c2 = 2.05;
  EXPECT_EQ(message(c), "");

  c = {};
  c.topology = PsoTopology::ring;
  c.neighbours = 3;
  EXPECT_NE(message(c).find("pso.neighbours = 3: pso.topology = ring needs an even count"),
            std::string::npos)
      << message(c);
  c.neighbours = 10;  // pso.particles = 10
  EXPECT_NE(message(c).find("pso.neighbours = 10"), std::string::npos);
  c.neighbours = 0;
  EXPECT_NE(message(c).find("pso.neighbours = 0"), std::string::npos);
  c = {};
  c.topology = PsoTopology::random;
  c.neighbours = 11;
  EXPECT_NE(message(c).find("pso.neighbours = 11"), std::string::npos);
  c.neighbours = 10;
  EXPECT_EQ(message(c), "");
  c.particles = 100000;
  c.neighbours = 101;  // 1.01e7 list entries
  EXPECT_NE(message(c).find("pso.particles x pso.neighbours = 100000 x 101 must be <= 1e7"),
            std::string::npos)
      << message(c);
  c.neighbours = 100;
  EXPECT_EQ(message(c), "");

  c = {};
  c.w_end = 2;
  EXPECT_NE(message(c).find("pso.w_end = 2"), std::string::npos);
  c = {};
  c.boundary = PsoBoundary::clamp;
  EXPECT_NE(message(c).find("pso.bound = 0: pso.boundary = clamp needs"), std::string::npos)
      << message(c);
  c.bound = 0.25;  // below pso.init_range = 0.5
  EXPECT_NE(message(c).find("pso.bound = 0.25: must be >= pso.init_range = 0.5"), std::string::npos)
      << message(c);
  c.bound = 0.5;
  EXPECT_EQ(message(c), "");
  c = {};
  c.bound = -1;
  EXPECT_NE(message(c).find("pso.bound = -1"), std::string::npos);
  // The Pso constructor validates too.
  c = {};
  c.variant = PsoVariant::constriction;
  EXPECT_THROW(Pso(c, 2, 1), InputError);
}

}  // namespace
}  // namespace mightysim

namespace mightysim {
namespace {

TEST(PsoOptions, EveryNewKeyIsInTheTableAndInConfigHash) {
  const ModelConfig defaults;
  const auto values = canonical_values(defaults);
  EXPECT_EQ(values.at("pso.variant"), "inertia");
  EXPECT_EQ(values.at("pso.topology"), "gbest");
  EXPECT_EQ(values.at("pso.neighbours"), "2");
  EXPECT_EQ(values.at("pso.w_end"), values.at("pso.w"));  // no schedule
  EXPECT_EQ(values.at("pso.boundary"), "none");
  EXPECT_EQ(values.at("pso.bound"), "0");
  // A condition that overrides pso.w takes its w_end along; one that sets w_end keeps it.
  StudySettings settings;
  settings.runs = 1;
  settings.conditions = {parse_condition("slow: pso.w=0.5", "test"),
                         parse_condition("scheduled: pso.w_end=0.25", "test")};
  const Manifest m = make_manifest(settings, defaults, "test");
  EXPECT_EQ(m.conditions[0].config.at("pso.w_end"), "0.5");
  EXPECT_EQ(m.conditions[1].config.at("pso.w_end"), "0.25");
  EXPECT_EQ(m.conditions[1].config.at("pso.w"), "0.80000000000000004");
  // Each new key enters config_hash through the base config's canonical values.
  const auto hash_with = [&](const std::function<void(PsoConfig&)>& change) {
    ModelConfig base = defaults;
    change(base.pso);
    StudySettings s;
    s.runs = 1;
    return make_manifest(s, base, "test").config_hash;
  };
  const std::string plain = hash_with([](PsoConfig&) {});
  EXPECT_NE(hash_with([](PsoConfig& c) { c.topology = PsoTopology::ring; }), plain);
  EXPECT_NE(hash_with([](PsoConfig& c) { c.neighbours = 3; }), plain);
  EXPECT_NE(hash_with([](PsoConfig& c) { c.w_end = 0.4; }), plain);
  EXPECT_NE(hash_with([](PsoConfig& c) { c.bound = 1; }), plain);
  EXPECT_NE(hash_with([](PsoConfig& c) {
              c.boundary = PsoBoundary::clamp;
              c.bound = 1;
            }),
            hash_with([](PsoConfig& c) { c.bound = 1; }));
  EXPECT_NE(hash_with([](PsoConfig& c) {
              c.variant = PsoVariant::fips;
              c.c1 = c.c2 = 2.05;
            }),
            hash_with([](PsoConfig& c) { c.c1 = c.c2 = 2.05; }));
  EXPECT_EQ(hash_with([](PsoConfig& c) { c.w_end = c.w; }), plain);  // the same model
}

}  // namespace
}  // namespace mightysim

namespace mightysim {
namespace {

TEST(PsoVariants, ConstrictionAndFipsConvergeOnTheSphere) {
  // The canonical parameters (phi = 4.1) contract the swarm: 10-D sphere, 20 particles (FIPS on
  // a ring of 2, itself not an informant, is the slowest: about 1000 generations).
  const auto neg_sphere = [](std::span<const double> x) {
    double s = 0;
    for (double v : x) s += v * v;
    return -s;
  };
  for (const auto& [variant, topology] : {std::pair{PsoVariant::constriction, PsoTopology::gbest},
                                          std::pair{PsoVariant::constriction, PsoTopology::ring},
                                          std::pair{PsoVariant::fips, PsoTopology::von_neumann},
                                          std::pair{PsoVariant::fips, PsoTopology::ring}}) {
    PsoConfig c = small(20, 1500);
    c.variant = variant;
    c.topology = topology;
    c.c1 = c.c2 = 2.05;
    c.init_range = 5;
    Pso pso(c, 10, 42);
    GenerationRecord last;
    pso.run(batch_of(neg_sphere, 10), [&](const GenerationRecord& r) { last = r; });
    EXPECT_GT(pso.gbest_fitness(), -1e-6)
        << static_cast<int>(variant) << " " << static_cast<int>(topology);
    EXPECT_LT(last.swarm_diversity, 1e-2) << "the swarm contracted";
  }
}

}  // namespace
}  // namespace mightysim
