// The listing's order-dependent evaluation (fitness.state = carried, network.buffer =
// persistent) against the text's clean state.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mightysim/config/parameters.hpp"
#include "mightysim/core/rng.hpp"
#include "mightysim/experiment/training.hpp"
#include "mightysim/sim/evaluator.hpp"

namespace mightysim {
namespace {

std::vector<double> swarm(const NetworkShape& shape, int n, std::uint64_t seed, double scale) {
  Rng rng(seed);
  std::vector<double> w(static_cast<std::size_t>(n) * shape.weight_count());
  for (double& v : w) v = rng.uniform(-scale, scale);
  return w;
}

ModelConfig model(const char* state, const char* buffer, int delay) {
  ModelConfig c;
  c.network.delay = delay;
  c.fitness.coverage_steps = 400;
  c.fitness.charge_steps = 400;
  find_parameter("fitness.state")->set(c, {state});
  find_parameter("network.buffer")->set(c, {buffer});
  return c;
}

// Results of row 1 after each of `firsts` as row 0.
std::vector<EpisodeResult> second_row_after(const ModelConfig& c, int firsts) {
  Evaluator e(c);
  const std::size_t dim = e.shape().weight_count();
  const auto pool = swarm(e.shape(), firsts + 1, 21, 3.0);
  std::vector<EpisodeResult> seconds;
  for (int f = 0; f < firsts; ++f) {
    Evaluator fresh(c);
    std::vector<double> rows(pool.begin() + f * dim, pool.begin() + (f + 1) * dim);
    rows.insert(rows.end(), pool.end() - dim, pool.end());
    std::vector<EpisodeResult> r(2);
    fresh.evaluate(rows, r);
    seconds.push_back(r[1]);
  }
  return seconds;
}

TEST(ListingState, CleanEvaluationsDoNotDependOnTheParticleBefore) {
  const auto seconds = second_row_after(model("clean", "reset", 1), 8);
  for (const auto& r : seconds) EXPECT_EQ(r, seconds[0]);
}

TEST(ListingState, CarriedStateMakesAFitnessDependOnTheParticleBefore) {
  const auto seconds = second_row_after(model("carried", "reset", 0), 8);
  int different = 0;
  for (const auto& r : seconds) different += !(r == seconds[0]);
  EXPECT_GT(different, 0) << "the heading and sensors left by the first particle must matter";
}

TEST(ListingState, PersistentBuffersCarryOverBetweenCallsOfTheSameRow) {
  const ModelConfig c = model("clean", "persistent", 2);
  Evaluator e(c);
  const auto rows = swarm(e.shape(), 6, 5, 3.0);
  std::vector<EpisodeResult> first(6), second(6);
  e.evaluate(rows, first);
  e.evaluate(rows, second);
  int different = 0;
  for (int p = 0; p < 6; ++p) different += !(first[p] == second[p]);
  EXPECT_GT(different, 0);
  // The first call starts from zero buffers, like a clean evaluation.
  Evaluator clean(model("clean", "reset", 2));
  std::vector<EpisodeResult> reference(6);
  clean.evaluate(rows, reference);
  EXPECT_EQ(first, reference);
}

TEST(ListingState, ChainsOfAGroupDoNotInteract) {
  // Two swarms side by side carry their own state: each gives what it gives alone.
  const ModelConfig c = model("carried", "persistent", 1);
  Evaluator alone(c);
  const auto a = swarm(alone.shape(), 5, 1, 3.0), b = swarm(alone.shape(), 5, 2, 3.0);
  std::vector<EpisodeResult> ra(5), rb(5), both(10);
  for (int call = 0; call < 2; ++call) alone.evaluate(a, ra);
  Evaluator alone_b(c);
  for (int call = 0; call < 2; ++call) alone_b.evaluate(b, rb);
  Evaluator group(c);
  group.set_chains(2);
  std::vector<double> ab(a);
  ab.insert(ab.end(), b.begin(), b.end());
  for (int call = 0; call < 2; ++call) group.evaluate(ab, both);
  for (int p = 0; p < 5; ++p) {
    EXPECT_EQ(both[p], ra[p]);
    EXPECT_EQ(both[5 + p], rb[p]);
  }
}

TEST(ListingState, TrainingUnderTheListingStateIsDeterministic) {
  ModelConfig c = model("carried", "persistent", 2);
  c.pso.generations = 4;
  const auto run = [&](std::uint64_t seed) {
    std::string csv;
    train(c, seed, [&](const GenerationLog& log) { csv += generations_csv_line(log); });
    return csv;
  };
  EXPECT_EQ(run(3), run(3));
  // And a group gives each trial its solo result here too.
  std::vector<std::string> csv(2);
  std::vector<TrialSpec> specs = {
      {3, [&](const GenerationLog& l) { csv[0] += generations_csv_line(l); }},
      {4, [&](const GenerationLog& l) { csv[1] += generations_csv_line(l); }}};
  train_group(c, specs);
  EXPECT_EQ(csv[0], run(3));
  EXPECT_EQ(csv[1], run(4));
}

}  // namespace
}  // namespace mightysim

namespace mightysim {
namespace {

void set_option(ModelConfig& c, const std::string& key, const std::string& value) {
  find_parameter(key)->set(c, {value});
}

TEST(ListingOptions, WhiskersListingFeedsTheClockwiseWhiskerFirst) {
  // Heading east along the north wall: only the counter-clockwise point (y = 100.57) is out.
  ModelConfig c;
  SensorReading s = sense_at(c, {20, 98, 0});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, -1);
  set_option(c, "robot.whiskers", "listing");
  s = sense_at(c, {20, 98, 0});
  EXPECT_EQ(s.left_whisker, -1);  // the listing's "lsw" looks at heading - 0.698
  EXPECT_EQ(s.right_whisker, 1);
}

TEST(ListingOptions, ListingWhiskerAnglesAreReflectedLikeTheHeading) {
  // At heading 0 the listing's wrap mirrors heading - 0.698 to +0.698: both whiskers sample the
  // same point (listing-notes Q12), so near the north wall both touch.
  ModelConfig c;
  set_option(c, "robot.whiskers", "listing");
  set_option(c, "robot.heading_wrap", "reflect");
  const SensorReading s = sense_at(c, {20, 98, 0});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, 1);
}

TEST(ListingOptions, IrInputZeroAndSensorsOff) {
  ModelConfig c;
  set_option(c, "network.ir_input", "zero");
  EXPECT_EQ(sense_at(c, {10, 10, 0}).ir, 0);
  ModelConfig off;
  set_option(off, "robot.initial_sensors", "off");
  const SensorReading s = sense_at(off, {98, 50, 0});  // both whiskers would touch
  EXPECT_EQ(s.left_whisker, -1);
  EXPECT_EQ(s.right_whisker, -1);
  EXPECT_EQ(s.ir, -1);
}

TEST(ListingOptions, AnExactCoverageTargetCanBeSkipped) {
  // A spinner at a cell corner marks 4 cells at once: a target of 3 is reached with >= but
  // never with == (listing-notes Q9), so no coverage bonus.
  ModelConfig c;
  c.network = {1, 0, true};
  c.fitness.coverage_steps = 50;
  c.fitness.charge_steps = 10;
  c.fitness.coverage_target = 3;
  Weights spin{NetworkShape::from(c.network), std::vector<double>(7 + 2, 0.0)};
  spin.values[6] = 40;   // bias -> hidden
  spin.values[7] = 40;   // left wheel +1
  spin.values[8] = -40;  // right wheel -1
  Evaluator at_least(c);
  EXPECT_EQ(at_least.evaluate_one(spin.values).coverage_bonus, 50);
  set_option(c, "fitness.coverage_test", "exactly");
  Evaluator exactly(c);
  const EpisodeResult r = exactly.evaluate_one(spin.values);
  EXPECT_EQ(r.coverage_bonus, 0);
  EXPECT_EQ(r.steps_coverage, 50);
}

TEST(ListingOptions, BatteryInputListingIsReversed) {
  // A network whose wheels follow the battery input: +1 drives forward, -1 backward. In the
  // coverage phase the text's battery input is +1 (forward), the listing's -1 (backward).
  ModelConfig c;
  c.network = {1, 0, false};
  c.world.start = {50, 50, 0};
  c.fitness.coverage_steps = 1;
  c.fitness.charge_steps = 0;
  Weights follow{NetworkShape::from(c.network), std::vector<double>(6 + 2, 0.0)};
  // battery -> hidden: h = sigmoid(40 battery) is 1 or 4e-18; hidden -> both wheels with
  // weight 80: out = sigmoid(80) = 1 (wheels +1) or sigmoid(~0) = 0.5 (wheels 0, no move).
  follow.values[0] = 40;
  follow.values[6] = 80;
  follow.values[7] = 80;
  std::vector<PathPoint> path;
  Evaluator text(c);
  text.evaluate_one(follow.values, &path);
  EXPECT_EQ(path.back().x, 51.0);
  set_option(c, "network.battery_input", "listing");
  Evaluator listing(c);
  path.clear();
  listing.evaluate_one(follow.values, &path);
  EXPECT_EQ(path.back().x, 50.0);
}

}  // namespace
}  // namespace mightysim

namespace mightysim {
namespace {

void set_opt(ModelConfig& c, const std::string& key, const std::string& value) {
  find_parameter(key)->set(c, {value});
}

// A bias network with one hidden unit held at 1: wheels 2 sigmoid(a) - 1 and 2 sigmoid(b) - 1.
Weights two_wheels(double a, double b) {
  Weights w{NetworkShape::from({1, 0, true}), std::vector<double>(7 + 2, 0.0)};
  w.values[6] = 40;
  w.values[7] = a;
  w.values[8] = b;
  return w;
}

std::vector<PathPoint> path_of(const ModelConfig& c, const Weights& w) {
  Evaluator e(c);
  std::vector<PathPoint> path;
  e.evaluate_one(w.values, &path);
  return path;
}

ModelConfig one_step_at(double x, double y, double heading) {
  ModelConfig c;
  c.network = {1, 0, true};
  c.world.start = {x, y, heading};
  c.fitness.coverage_steps = 1;
  c.fitness.charge_steps = 0;
  return c;
}

TEST(ListingOptions, CoveragePointBeforeClampMarksTheCellInsideTheObstacle) {
  // Obstacle [42, 69.5] x [55, 101] off the grid lines. From (47, 68.4) north at speed 1:
  // (47, 69.4) marks cell row 13; the next proposed point (47, 70.4) lies inside the obstacle
  // in row 14 and is clamped back to (47, 69.5) in row 13.
  ModelConfig c = one_step_at(47, 68.4, std::numbers::pi / 2);
  c.world.obstacles = {{42, 69.5, 55, 101}};
  c.fitness.coverage_steps = 2;
  const Weights straight = two_wheels(40, 40);
  Evaluator after(c);
  EXPECT_EQ(after.evaluate_one(straight.values).cells, 1);
  set_opt(c, "world.coverage_point", "before_clamp");
  Evaluator before(c);
  EXPECT_EQ(before.evaluate_one(straight.values).cells, 2);
}

TEST(ListingOptions, ChargerRegionIsOverriddenByAnObstacle) {
  // An obstacle [18, 5, 30, 15] overlapping the charger [0, 20]^2. From (17.5, 10) east the
  // proposed point (18.5, 10) is in the obstacle; the clamped centre (18, 10) is in the charger.
  ModelConfig c = one_step_at(17.5, 10, 0);
  c.world.obstacles = {{18, 5, 30, 15}};
  c.fitness.function = "charge_only";
  c.fitness.charge_steps = 5;
  const Weights straight = two_wheels(40, 40);
  Evaluator centre(c);
  EXPECT_EQ(centre.evaluate_one(straight.values).charge_bonus, 5);
  set_opt(c, "world.charger_test", "region");
  Evaluator region(c);
  EXPECT_EQ(region.evaluate_one(straight.values).charge_bonus, 0);
}

TEST(ListingOptions, ReflectTurnsAClockwiseTurnAtHeadingZeroCounterClockwise) {
  // Left wheel 1, right wheel 2 sigmoid(-ln 3) - 1 = -0.5... use sigmoid(ln 3) = 0.75: right
  // 0.5, so the robot moves 0.5 and turns by (0.5 - 1) / 3 = -1/6. Wrapped, the heading is
  // 2 pi - 1/6 (y decreases); reflected, it is +1/6 (y increases).
  ModelConfig c = one_step_at(50, 50, 0);
  const Weights turn = two_wheels(40, std::log(3.0));
  EXPECT_LT(path_of(c, turn)[0].y, 50.0);
  set_opt(c, "robot.heading_wrap", "reflect");
  EXPECT_GT(path_of(c, turn)[0].y, 50.0);
}

TEST(ListingOptions, PiIsTheListingsShortValueInTheWrap) {
  // The same clockwise turn, wrapped with pi = 3.14159265: the heading is 2 * 3.14159265 - 1/6,
  // 7.18e-9 rad less than with pi, so y moves by about 0.5 cos(1/6) 7.18e-9 = 3.5e-9 more.
  ModelConfig c = one_step_at(50, 50, 0);
  c.numerics.math = MathMode::libm;
  const Weights turn = two_wheels(40, std::log(3.0));
  const double y_text = path_of(c, turn)[0].y;
  set_opt(c, "robot.pi", "3.14159265");
  const double y_listing = path_of(c, turn)[0].y;
  EXPECT_NEAR(y_text - y_listing, 0.5 * std::cos(1.0 / 6) * (2 * std::numbers::pi - 2 * 3.14159265),
              2e-10);
}

TEST(ListingOptions, ReverseFasterMovesByTheLargerMagnitude) {
  // Left -1, right 2 sigmoid(ln(1/3)) - 1 = -0.5: the text reverses by 0.5, the listing by 1.
  ModelConfig c = one_step_at(50, 50, 0);
  c.numerics.math = MathMode::libm;
  const Weights back = two_wheels(-40, std::log(1.0 / 3));
  const auto moved = [&] {
    const PathPoint p = path_of(c, back)[0];
    return std::hypot(p.x - 50, p.y - 50);
  };
  EXPECT_NEAR(moved(), 0.5, 1e-12);
  set_opt(c, "robot.reverse", "faster");
  EXPECT_NEAR(moved(), 1.0, 1e-12);
}

TEST(ListingOptions, DelayLinesListingNeverFillsTheLastSlot) {
  // A d2 network that listens only to input 9: out1(t-2) in the text, a slot the listing never
  // writes. Its wheels are 2 sigmoid(4 h) - 1 with h = sigmoid(40 in9): 0.76 while in9 = 0;
  // from step 2 on, in the text, in9 = out1(0) = 0.88, h = 1 and the wheels 0.96.
  ModelConfig c;
  c.network = {1, 2, false};
  c.world.start = {50, 50, 0};
  c.fitness.coverage_steps = 4;
  c.fitness.charge_steps = 0;
  Weights w{NetworkShape::from(c.network), std::vector<double>(10 + 2, 0.0)};
  w.values[9] = 40;  // input 9 -> hidden
  w.values[10] = 4;  // hidden -> left
  w.values[11] = 4;  // hidden -> right
  const auto text = path_of(c, w);
  set_opt(c, "network.delay_lines", "listing");
  const auto listing = path_of(c, w);
  EXPECT_EQ(text[1].x, listing[1].x);
  EXPECT_NEAR(text[2].x - text[1].x, 2 / (1 + std::exp(-4.0)) - 1, 1e-9);
  EXPECT_NEAR(listing[2].x - listing[1].x, 2 / (1 + std::exp(-2.0)) - 1, 1e-9);
}

}  // namespace
}  // namespace mightysim
