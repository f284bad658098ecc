#pragma once
// The model's parameters as plain aggregates with the paper's values as defaults. Every field
// says its unit, its range and its source: "text" is the paper's prose, "listing" its Appendix A.
#include <cstdint>
#include <map>
#include <string>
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

// Listing behaviours, each a named option (docs/model.md, "Differences from the listing").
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
enum class DelayLines { text, listing };    // listing: the d2 shift bug drops out0(t-2)
enum class BatteryInput { text, listing };  // listing: -1 in coverage, +1 when seeking the charger
enum class IrInput { ir, zero };            // listing: the sixth input is never assigned (0)
enum class CoverageTest { at_least, exactly };
enum class EvaluationState { clean, carried };     // carried: the listing's one shared robot
enum class RecurrentBuffer { reset, persistent };  // persistent: each network keeps its buffer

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
};

struct NetworkConfig {
  int hidden = 14;    // hidden units, >= 1 (text: 6x14x2)
  int delay = 0;      // output delay lines, >= 0 (text: 0, 1 or 2)
  bool bias = false;  // append a constant input 1 (text and listing: no bias)
  DelayLines delay_lines = DelayLines::text;        // listing: listing
  BatteryInput battery_input = BatteryInput::text;  // listing: listing
  IrInput ir_input = IrInput::ir;                   // listing: zero
  RecurrentBuffer buffer = RecurrentBuffer::reset;  // listing: persistent
};

// How the kernel computes exp, sin and cos. `vector` is the fast default (SIMD polynomials,
// about 1 ulp from libm); `libm` calls the C library one lane at a time, like the listing.
enum class MathMode { vector, libm };

struct NumericsConfig {
  MathMode math = MathMode::vector;
};

struct PsoConfig {
  int particles = 10;       // swarm size, >= 1 (listing: 10; the text does not say)
  int generations = 1000;   // >= 0 (text: 1000); generation 0 is the initial swarm
  double w = 0.8;           // inertia, [0, 2) (text: 0.8)
  double c1 = 2.0;          // cognitive coefficient, >= 0 (text: 2.0; listing: 1.2)
  double c2 = 2.0;          // social coefficient, >= 0 (text: 2.0; listing: 1.2)
  double init_range = 0.5;  // initial positions U(-r, r), > 0 (listing: rand()/RAND_MAX - 0.5)
  double vmax = 0;          // velocity clamp per dimension, >= 0; 0 = off (listing: none)
};

struct FitnessConfig {
  std::string function = "two_phase";  // the fitness function's name
  int coverage_steps = 5000;           // phase 1 step budget, >= 1 (text: 5000)
  int charge_steps = 5000;             // phase 2 step budget, >= 0 (text: 5000)
  int coverage_target = 0;  // cells that end phase 1; 0 = all cells (text: 400; listing: 100)
  CoverageTest coverage_test = CoverageTest::at_least;  // listing: exactly (Hits == 100)
  // carried: heading, displacement and sensor flags carry over from the previous evaluation
  // of the same swarm, in particle order (listing Q1); only the position is reset.
  EvaluationState state = EvaluationState::clean;
  // Each function's own keys (fitness.alpha, fitness.episodes, ...) as canonical text; a key
  // not given here takes its registered default (lib/src/fitness/).
  std::map<std::string, std::string> params;
};

struct ModelConfig {
  WorldConfig world;
  RobotConfig robot;
  NetworkConfig network;
  NumericsConfig numerics;
  PsoConfig pso;
  FitnessConfig fitness;

  // Throws InputError naming the key, the value and the rule broken.
  void validate() const;
  int coverage_target() const {
    return fitness.coverage_target > 0 ? fitness.coverage_target : world.cells();
  }
};

}  // namespace mightysim
