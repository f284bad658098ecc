#pragma once
// The world and the robot's body as plain aggregates with the paper's values as defaults. Every
// field says its unit, its range and its source: "text" is the paper's prose, "listing" its
// Appendix A. Each config's validate() holds the only copy of its range rules.
#include <vector>

namespace mightysim {

// An axis-aligned rectangle [x0, x1] x [y0, y1]; all tests on it are inclusive (closed), as the
// listing's fregion::InRegion.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  friend bool operator==(const Rect&, const Rect&) = default;
};

struct Pose {
  double x = 10, y = 10;  // position, world units
  double heading = 0;     // radians, counter-clockwise from +x
  friend bool operator==(const Pose&, const Pose&) = default;
};

// Listing behaviours of the world and the robot, each a named option (docs/model.md,
// "Differences from the listing").
enum class CoveragePoint { after_move, before_clamp };  // where cells are marked
enum class ChargerTest {
  centre,
  region
};  // region: the listing's pre-clamp region, obstacles overriding
enum class HeadingWrap { wrap, reflect };  // reflect: the listing's `heading = 2*PI - heading`
enum class WhiskerSides {
  text,
  listing
};  // listing: 4th input at heading - angle, angles wrapped too
enum class ReverseRule { slower, faster };  // both wheels negative: smaller or larger magnitude
enum class InitialSensors { computed, off };

struct WorldConfig {
  double width = 100;   // > 0, world units (text: 100 x 100)
  double height = 100;  // > 0
  double cell = 5;      // coverage cell side, > 0 (text: 400 cells of 5 x 5)
  // Obstacles (listing: [-1,40]x[30,40] and [45,55]x[65,101]; the text shows them in Figure 7).
  std::vector<Rect> obstacles = {{-1, 30, 40, 40}, {45, 65, 55, 101}};
  Rect charger = {0, 0, 20, 20};                             // listing: [0,20]^2
  Pose start = {10, 10, 0};                                  // listing: StartAt(10,10), heading 0
  CoveragePoint coverage_point = CoveragePoint::after_move;  // listing: before_clamp
  ChargerTest charger_test = ChargerTest::centre;            // listing: region

  int columns() const;  // coverage columns: ceil(width / cell)
  int rows() const;     // coverage rows: ceil(height / cell)
  int cells() const { return columns() * rows(); }
  // Throws InputError naming the key (world.width, world.obstacle #2, ...), the value and the
  // rule broken.
  void validate() const;
};

struct RobotConfig {
  double wheelbase = 3;             // > 0; heading change = (right - left) / wheelbase (listing)
  double whisker_length = 4;        // >= 0, distance of the whisker test points (listing: 4)
  double whisker_angle = 0.698132;  // radians from the heading, in [0, pi] (listing: 0.698132)
  double pi = 3.141592653589793;    // the value of pi in heading arithmetic (listing: 3.14159265)
  HeadingWrap heading_wrap = HeadingWrap::wrap;               // listing: reflect
  WhiskerSides whiskers = WhiskerSides::text;                 // listing: listing
  ReverseRule reverse = ReverseRule::slower;                  // listing: faster
  InitialSensors initial_sensors = InitialSensors::computed;  // listing: off

  // Throws InputError naming the key (robot.wheelbase, ...), the value and the rule broken.
  void validate() const;
};

}  // namespace mightysim
