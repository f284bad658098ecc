// The lockstep kernel against an independent, deliberately plain implementation of the text's
// model written here from docs/model.md: one robot, libm, a scan over all cells for coverage,
// angles instead of rotated heading vectors. With numerics.math = libm both must agree on the
// fitness and on every point of the path; with the vector math they agree to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mightysim/core/rng.hpp"
#include "mightysim/sim/evaluator.hpp"

namespace mightysim {
namespace {

struct ReferenceRun {
  EpisodeResult result;
  std::vector<PathPoint> path;
};

ReferenceRun reference_episode(const ModelConfig& c, const Weights& weights) {
  const WorldConfig& w = c.world;
  const double two_pi = 2 * std::numbers::pi;
  double x = w.start.x, y = w.start.y, heading = w.start.heading, dx = 0, dy = 0;
  std::vector<double> delay(2 * c.network.delay, 0.0);
  const int columns = w.columns(), rows = w.rows();
  std::vector<bool> visited(columns * rows, false);
  int cells = 0;
  const auto outside_or_obstacle = [&](double px, double py) {
    if (px < 0 || px > w.width || py < 0 || py > w.height) return true;
    for (const Rect& o : w.obstacles)
      if (o.contains(px, py)) return true;
    return false;
  };
  double left_whisker = 0, right_whisker = 0, ir = 0;
  const auto sense = [&] {
    const double a = c.robot.whisker_angle, len = c.robot.whisker_length;
    left_whisker =
        outside_or_obstacle(x + len * std::cos(heading + a), y + len * std::sin(heading + a)) ? 1
                                                                                              : -1;
    right_whisker =
        outside_or_obstacle(x + len * std::cos(heading - a), y + len * std::sin(heading - a)) ? 1
                                                                                              : -1;
    ir = w.charger.contains(x, y) ? 1 : -1;
  };
  ReferenceRun run;
  EpisodeResult& r = run.result;
  const auto step = [&](double battery, Phase phase) {
    std::vector<double> in = {battery, dx, dy, left_whisker, right_whisker, ir};
    in.insert(in.end(), delay.begin(), delay.end());
    if (c.network.bias) in.push_back(1.0);
    const std::vector<double> out = forward_reference(weights, in);
    if (!delay.empty()) {
      std::rotate(delay.rbegin(), delay.rbegin() + 2, delay.rend());  // shift by one output pair
      delay[0] = out[0];
      delay[1] = out[1];
    }
    const double left = 2 * out[0] - 1, right = 2 * out[1] - 1;
    heading += (right - left) / c.robot.wheelbase;
    if (heading < 0) heading += two_pi;
    if (heading >= two_pi) heading -= two_pi;
    double dist = 0;
    if (left > 0 && right > 0) dist = std::min(left, right);
    if (left < 0 && right < 0) dist = std::max(left, right);  // the smaller magnitude
    double nx = std::clamp(x + dist * std::cos(heading), 0.0, w.width);
    double ny = std::clamp(y + dist * std::sin(heading), 0.0, w.height);
    for (const Rect& o : w.obstacles) {
      if (!o.contains(nx, ny)) continue;
      if (x <= o.x0) nx = o.x0;
      if (x >= o.x1) nx = o.x1;
      if (y <= o.y0) ny = o.y0;
      if (y >= o.y1) ny = o.y1;
    }
    dx = nx - x;
    dy = ny - y;
    x = nx;
    y = ny;
    for (int i = 0; i < columns; ++i)
      for (int j = 0; j < rows; ++j) {
        const Rect cell{i * w.cell, j * w.cell, (i + 1) * w.cell, (j + 1) * w.cell};
        if (cell.contains(x, y) && !visited[j * columns + i]) {
          visited[j * columns + i] = true;
          ++cells;
        }
      }
    sense();
    run.path.push_back({x, y, phase});
  };
  sense();
  const int target = c.coverage_target();
  for (int j = 0; j < c.fitness.coverage_steps; ++j) {
    step(1.0, Phase::coverage);
    r.steps_coverage = j + 1;
    if (cells >= target) {
      r.coverage_bonus = c.fitness.coverage_steps - j;
      break;
    }
  }
  r.cells = cells;
  for (int j = 0; j < c.fitness.charge_steps; ++j) {
    step(-1.0, Phase::charge);
    r.steps_charge = j + 1;
    if (ir > 0) {
      r.charge_bonus = c.fitness.charge_steps - j;
      break;
    }
  }
  r.coverage = r.cells + r.coverage_bonus;
  r.charge = r.charge_bonus;
  r.fitness = r.coverage + r.charge;
  return run;
}

Weights random_weights(const NetworkConfig& network, std::uint64_t seed, double scale) {
  Weights w{NetworkShape::from(network), {}};
  Rng rng(seed);
  w.values.resize(w.shape.weight_count());
  for (double& v : w.values) v = rng.uniform(-scale, scale);
  return w;
}

class ReferenceModel : public ::testing::TestWithParam<int> {};

TEST_P(ReferenceModel, KernelMatchesThePlainImplementationExactlyWithLibm) {
  ModelConfig c;
  c.network.delay = GetParam();
  c.numerics.math = MathMode::libm;
  c.fitness.coverage_steps = 400;
  c.fitness.charge_steps = 400;
  Evaluator evaluator(c);
  int moving = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Weights w = random_weights(c.network, seed, 1.0 + seed % 4 * 2.0);
    const ReferenceRun expected = reference_episode(c, w);
    std::vector<PathPoint> path;
    const EpisodeResult got = evaluator.evaluate_one(w.values, &path);
    EXPECT_EQ(got, expected.result) << "seed " << seed;
    ASSERT_EQ(path.size(), expected.path.size()) << "seed " << seed;
    for (std::size_t i = 0; i < path.size(); ++i) {
      ASSERT_EQ(path[i].x, expected.path[i].x) << "seed " << seed << " step " << i;
      ASSERT_EQ(path[i].y, expected.path[i].y) << "seed " << seed << " step " << i;
      ASSERT_EQ(path[i].phase, expected.path[i].phase);
    }
    if (expected.result.cells > 4) ++moving;
  }
  EXPECT_GE(moving, 4) << "the random controllers should include some that explore";
}

TEST_P(ReferenceModel, VectorMathFollowsTheSamePathToRounding) {
  ModelConfig c;
  c.network.delay = GetParam();
  c.fitness.coverage_steps = 200;
  c.fitness.charge_steps = 0;
  Evaluator evaluator(c);
  ModelConfig exact = c;
  exact.numerics.math = MathMode::libm;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Weights w = random_weights(c.network, seed, 1.0);
    const ReferenceRun expected = reference_episode(exact, w);
    std::vector<PathPoint> path;
    evaluator.evaluate_one(w.values, &path);
    ASSERT_EQ(path.size(), expected.path.size());
    // The first 50 steps: differences of an ulp grow slowly on smooth stretches.
    for (std::size_t i = 0; i < 50; ++i) {
      EXPECT_NEAR(path[i].x, expected.path[i].x, 1e-9) << "seed " << seed << " step " << i;
      EXPECT_NEAR(path[i].y, expected.path[i].y, 1e-9) << "seed " << seed << " step " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Delays, ReferenceModel, ::testing::Values(0, 1, 2));

TEST(ReferenceModel, BiasNetworkMatchesToo) {
  ModelConfig c;
  c.network = {5, 1, true};
  c.numerics.math = MathMode::libm;
  c.fitness.coverage_steps = 300;
  c.fitness.charge_steps = 300;
  Evaluator evaluator(c);
  for (std::uint64_t seed = 20; seed < 24; ++seed) {
    const Weights w = random_weights(c.network, seed, 3.0);
    EXPECT_EQ(evaluator.evaluate_one(w.values), reference_episode(c, w).result);
  }
}

TEST(Batching, ANetworkGivesTheSameResultAloneAndInABatch) {
  ModelConfig c;
  c.fitness.coverage_steps = 500;
  c.fitness.charge_steps = 500;
  c.network.delay = 1;
  Evaluator evaluator(c);
  const int n = 21;  // three blocks, the last one partly filled
  Rng rng(9);
  std::vector<double> positions(n * evaluator.shape().weight_count());
  for (double& v : positions) v = rng.uniform(-4, 4);
  std::vector<EpisodeResult> batch(n);
  evaluator.evaluate(positions, batch);
  const std::size_t dim = evaluator.shape().weight_count();
  for (int p = 0; p < n; ++p)
    EXPECT_EQ(evaluator.evaluate_one(std::span(positions).subspan(p * dim, dim)), batch[p])
        << "particle " << p;
  // And in another order: reversed rows give the reversed results.
  std::vector<double> reversed(positions.size());
  for (int p = 0; p < n; ++p)
    std::copy_n(positions.begin() + p * dim, dim, reversed.begin() + (n - 1 - p) * dim);
  std::vector<EpisodeResult> batch_reversed(n);
  evaluator.evaluate(reversed, batch_reversed);
  for (int p = 0; p < n; ++p) EXPECT_EQ(batch_reversed[n - 1 - p], batch[p]);
}

// The kernel skips the exact repeats of a move (a robot at a fixed point, or spinning in place
// far from every wall) at once. A recorded path takes every move one by one, so evaluating with
// a path is the step-by-step reference for the skipping: both must give the same results, for
// the text's and the listing's model, every delay, and controllers that mostly spin (weights
// U(-0.5, 0.5), as PSO starts) or drive (U(-3, 3)), from the start in the charger and from one
// outside it (where the heading a spin ends with decides the charge phase).
TEST(Repeats, SkippingExactRepeatsChangesNoResult) {
  ModelConfig listing;
  listing.world.coverage_point = CoveragePoint::before_clamp;
  listing.world.charger_test = ChargerTest::region;
  listing.robot.pi = 3.14159265;
  listing.robot.heading_wrap = HeadingWrap::reflect;
  listing.robot.whiskers = WhiskerSides::listing;
  listing.robot.reverse = ReverseRule::faster;
  listing.robot.initial_sensors = InitialSensors::off;
  listing.network.delay_lines = DelayLines::listing;
  listing.network.battery_input = BatteryInput::listing;
  listing.network.ir_input = IrInput::zero;
  listing.numerics.math = MathMode::libm;
  listing.fitness.coverage_target = 100;
  listing.fitness.coverage_test = CoverageTest::exactly;
  for (const bool text : {true, false})
    for (const int delay : {0, 1, 2})
      for (const double scale : {0.5, 3.0})
        for (const Pose start : {Pose{10, 10, 0}, Pose{60, 30, 1}}) {
          ModelConfig c = text ? ModelConfig{} : listing;
          c.world.start = start;
          c.fitness.coverage_steps = 1500;
          c.fitness.charge_steps = 1500;
          c.network.delay = delay;
          Evaluator evaluator(c);
          const int n = 12;
          Rng rng(static_cast<std::uint64_t>(100 * delay + 10 * scale + text));
          std::vector<double> positions(n * evaluator.shape().weight_count());
          for (double& v : positions) v = rng.uniform(-scale, scale);
          std::vector<EpisodeResult> batch(n);
          evaluator.evaluate(positions, batch);
          const std::size_t dim = evaluator.shape().weight_count();
          for (int p = 0; p < n; ++p) {
            std::vector<PathPoint> path;
            const EpisodeResult stepwise =
                evaluator.evaluate_one(std::span(positions).subspan(p * dim, dim), &path);
            EXPECT_EQ(stepwise, batch[p])
                << (text ? "text" : "listing") << " delay " << delay << " scale " << scale
                << " start x " << start.x << " particle " << p;
            EXPECT_EQ(static_cast<int>(path.size()),
                      stepwise.steps_coverage + stepwise.steps_charge);
          }
        }
}

}  // namespace
}  // namespace mightysim
