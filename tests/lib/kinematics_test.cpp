// Kinematics, world borders, obstacles, sensors and coverage marking, with scripted controllers
// whose wheel commands are exactly -1, 0 or +1 (see test_support.hpp), so positions are exact.
#include <gtest/gtest.h>

#include <numbers>

#include "test_support.hpp"

namespace mightysim {
namespace {

using testing::constant_wheels;
using testing::run_path;
using testing::scripted_config;
constexpr double kPi = std::numbers::pi;

TEST(Kinematics, StraightDrivingAdvancesOneUnitPerStepAndClampsAtTheBorder) {
  ModelConfig c = scripted_config(10, 10, 0);
  c.fitness.coverage_steps = 100;
  c.fitness.charge_steps = 3;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  ASSERT_EQ(path.size(), 103u);
  EXPECT_EQ(path[0].x, 11.0);
  EXPECT_EQ(path[0].y, 10.0);
  EXPECT_EQ(path[88].x, 99.0);
  EXPECT_EQ(path[89].x, 100.0);  // the world border
  EXPECT_EQ(path[99].x, 100.0);  // stays clamped
  EXPECT_EQ(path[99].phase, Phase::coverage);
  EXPECT_EQ(path[100].phase, Phase::charge);
  // y = 10 is a grid line: each point marks the cells of rows 1 and 2; x = 11..100 spans
  // columns 2..19, so 18 columns x 2 rows.
  EXPECT_EQ(r.cells, 36);
  EXPECT_EQ(r.steps_coverage, 100);
  EXPECT_EQ(r.charge_bonus, 0);
  EXPECT_EQ(r.steps_charge, 3);
  EXPECT_EQ(r.fitness, 36);
}

TEST(Kinematics, ReversingMovesBackwards) {
  ModelConfig c = scripted_config(10, 12, 0);
  c.fitness.coverage_steps = 15;
  c.fitness.charge_steps = 0;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(-1, -1), &r);
  ASSERT_EQ(path.size(), 15u);
  EXPECT_EQ(path[0].x, 9.0);
  EXPECT_EQ(path[9].x, 0.0);
  EXPECT_EQ(path[14].x, 0.0);
  EXPECT_EQ(path[14].y, 12.0);
  // Interior row 2 (y = 12): x = 9..5 column 1 (x = 5 also column 0), 4..0 column 0.
  EXPECT_EQ(r.cells, 2);
}

TEST(Kinematics, OppositeWheelsTurnInPlace) {
  ModelConfig c = scripted_config(50, 50, 0);
  c.fitness.coverage_steps = 4;
  c.fitness.charge_steps = 0;
  const auto path = run_path(c, constant_wheels(1, -1), nullptr);
  for (const auto& p : path) {
    EXPECT_EQ(p.x, 50.0);
    EXPECT_EQ(p.y, 50.0);
  }
}

TEST(Kinematics, OneWheelStoppedTurnsInPlace) {
  ModelConfig c = scripted_config(50, 50, 0);
  c.fitness.coverage_steps = 3;
  c.fitness.charge_steps = 0;
  for (const auto& p : run_path(c, constant_wheels(1, 0), nullptr)) EXPECT_EQ(p.x, 50.0);
}

TEST(Obstacles, FacesStopTheRobotFromEachSide) {
  // Obstacle 1 is [-1, 40] x [30, 40]; obstacle 2 is [45, 55] x [65, 101].
  struct Case {
    double x, y, heading;
    double stop_x, stop_y;
  } cases[] = {
      {10, 20, kPi / 2, 10, 30},      // from below: stops on y = 30
      {10, 50, 3 * kPi / 2, 10, 40},  // from above: stops on y = 40
      {50, 35, kPi, 40, 35},          // from the right: stops on x = 40
      {40, 80, 0, 45, 80},            // from the left of obstacle 2: stops on x = 45
  };
  for (const auto& k : cases) {
    ModelConfig c = scripted_config(k.x, k.y, k.heading);
    c.fitness.coverage_steps = 20;
    c.fitness.charge_steps = 0;
    const auto path = run_path(c, constant_wheels(1, 1), nullptr);
    EXPECT_NEAR(path.back().x, k.stop_x, 1e-12) << "start " << k.x << "," << k.y;
    EXPECT_NEAR(path.back().y, k.stop_y, 1e-12) << "start " << k.x << "," << k.y;
    for (const auto& p : path)
      for (const Rect& o : c.world.obstacles)
        EXPECT_FALSE(p.x > o.x0 && p.x < o.x1 && p.y > o.y0 && p.y < o.y1) << "entered an obstacle";
  }
}

TEST(Obstacles, SlidingAlongAnEdgeKeepsTheTangentialMotion) {
  // Heading 45 degrees up into the lower face of obstacle 1: y is clamped to 30, x advances.
  ModelConfig c = scripted_config(10, 28, kPi / 4);
  c.fitness.coverage_steps = 10;
  c.fitness.charge_steps = 0;
  const auto path = run_path(c, constant_wheels(1, 1), nullptr);
  EXPECT_EQ(path.back().y, 30.0);
  EXPECT_GT(path.back().x, 15.0);
}

TEST(Obstacles, TheCornerSticks) {
  // Diagonally into the corner (45, 65) of obstacle 2: both coordinates clamp and the robot stays.
  ModelConfig c = scripted_config(44, 64, kPi / 4);
  c.fitness.coverage_steps = 6;
  c.fitness.charge_steps = 0;
  const auto path = run_path(c, constant_wheels(1, 1), nullptr);
  ASSERT_EQ(path.size(), 6u);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_EQ(path[i].x, 45.0);
    EXPECT_EQ(path[i].y, 65.0);
  }
}

TEST(Sensors, WhiskersTouchWallsAndObstaclesOnTheRightSide) {
  const ModelConfig c;
  // At the start both whisker points (13.06, 12.57) and (13.06, 7.43) are free; IR is on.
  SensorReading s = sense_at(c, {10, 10, 0});
  EXPECT_EQ(s.left_whisker, -1);
  EXPECT_EQ(s.right_whisker, -1);
  EXPECT_EQ(s.ir, 1);
  // Facing the east wall: both points lie beyond x = 100.
  s = sense_at(c, {98, 50, 0});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, 1);
  // Heading east along the north wall: the left whisker (counter-clockwise) is past y = 100.
  s = sense_at(c, {20, 98, 0});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, -1);
  // Heading west along the south wall: the left whisker is now the southern one.
  s = sense_at(c, {50, 2, kPi});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, -1);
  // Facing obstacle 1 from below: both points at y = 30.06 are inside it.
  s = sense_at(c, {10, 27, kPi / 2});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, 1);
  // Beside obstacle 1, facing away from it: free.
  s = sense_at(c, {42, 35, 0});
  EXPECT_EQ(s.left_whisker, -1);
  EXPECT_EQ(s.right_whisker, -1);
  s = sense_at(c, {42, 35, kPi});
  EXPECT_EQ(s.left_whisker, 1);
  EXPECT_EQ(s.right_whisker, 1);
}

TEST(Sensors, ChargerFlagIsInclusive) {
  const ModelConfig c;
  EXPECT_EQ(sense_at(c, {20, 20, 0}).ir, 1);
  EXPECT_EQ(sense_at(c, {0, 0, 0}).ir, 1);
  EXPECT_EQ(sense_at(c, {20.000001, 10, 0}).ir, -1);
  EXPECT_EQ(sense_at(c, {10, 20.5, 0}).ir, -1);
}

TEST(Coverage, InteriorBorderAndCornerPoints) {
  // Spinning in place at a cell corner marks 4 cells; in a cell interior 1; on an edge 2.
  const auto cells_when_spinning = [](double x, double y) {
    ModelConfig c = scripted_config(x, y, 0);
    c.fitness.coverage_steps = 3;
    c.fitness.charge_steps = 0;
    EpisodeResult r;
    run_path(c, constant_wheels(1, -1), &r);
    return r.cells;
  };
  EXPECT_EQ(cells_when_spinning(10, 10), 4);
  EXPECT_EQ(cells_when_spinning(12, 12), 1);
  EXPECT_EQ(cells_when_spinning(12, 10), 2);
  EXPECT_EQ(cells_when_spinning(10, 12), 2);
  EXPECT_EQ(cells_when_spinning(0, 0), 1);      // world corner: only cell (0, 0) exists
  EXPECT_EQ(cells_when_spinning(100, 50), 2);   // east border on a grid line: 2 cells of column 19
  EXPECT_EQ(cells_when_spinning(100, 100), 1);  // north-east corner
}

TEST(Coverage, CellsInsideObstaclesCountWhenTouchedFromTheEdge) {
  // Driving along the lower face y = 30 of obstacle 1 marks row 5 and row 6 (inside it).
  ModelConfig c = scripted_config(10, 28, kPi / 2);
  c.fitness.coverage_steps = 2;
  c.fitness.charge_steps = 0;
  EpisodeResult r;
  const auto path = run_path(c, constant_wheels(1, 1), &r);
  EXPECT_EQ(path[1].y, 30.0);
  // (10, 29): column 1 and 2 (x = 10 on a line) of row 5; (10, 30): rows 5 and 6 -> 4 cells.
  EXPECT_EQ(r.cells, 4);
}

}  // namespace
}  // namespace mightysim
