#include "mightysim/config/parameters.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "mightysim/core/error.hpp"
#include "mightysim/fitness/fitness.hpp"

namespace mightysim {

namespace {

std::string one(const std::string& key, const std::vector<std::string>& values) {
  if (values.size() != 1)
    throw InputError(fmt::format("{}: given {} times; give it once", key, values.size()));
  return values[0];
}

std::string rect_text(const Rect& r) {
  return fmt::format("{} {} {} {}", format_real(r.x0), format_real(r.y0), format_real(r.x1),
                     format_real(r.y1));
}

Rect parse_rect(const std::string& key, const std::string& text) {
  const auto v = parse_reals(key, text, 4);
  return {v[0], v[1], v[2], v[3]};
}

template <class T>
Parameter real_parameter(std::string key, T ModelConfig::*section, double T::*field,
                         std::string unit, std::string range, std::string help) {
  Parameter p{key, std::move(unit), std::move(range), std::move(help)};
  p.get = [section, field](const ModelConfig& c) {
    return std::vector{format_real(c.*section.*field)};
  };
  p.set = [key, section, field](ModelConfig& c, const std::vector<std::string>& v) {
    c.*section.*field = parse_real(key, one(key, v));
  };
  return p;
}

template <class T>
Parameter count_parameter(std::string key, T ModelConfig::*section, int T::*field,
                          std::string range, std::string help) {
  Parameter p{key, "", std::move(range), std::move(help)};
  p.get = [section, field](const ModelConfig& c) {
    return std::vector{std::to_string(c.*section.*field)};
  };
  p.set = [key, section, field](ModelConfig& c, const std::vector<std::string>& v) {
    c.*section.*field = parse_count(key, one(key, v));
  };
  return p;
}

// An option whose value is one of a few names.
template <class Section, class Enum>
Parameter choice_parameter(std::string key, Section ModelConfig::*section, Enum Section::*field,
                           std::vector<std::pair<std::string, Enum>> names, std::string help) {
  std::string range;
  for (const auto& n : names) range += (range.empty() ? "" : " | ") + n.first;
  Parameter p{key, "", range, std::move(help)};
  p.get = [section, field, names](const ModelConfig& c) {
    for (const auto& n : names)
      if (n.second == c.*section.*field) return std::vector{n.first};
    return std::vector<std::string>{"?"};
  };
  p.set = [key, section, field, names, range](ModelConfig& c, const std::vector<std::string>& v) {
    const std::string text = one(key, v);
    for (const auto& n : names)
      if (n.first == text) {
        c.*section.*field = n.second;
        return;
      }
    throw InputError(fmt::format("{} = '{}': must be one of {}", key, text, range));
  };
  return p;
}

std::vector<Parameter> build_parameters() {
  std::vector<Parameter> table;
  using M = ModelConfig;
  table.push_back(real_parameter("world.width", &M::world, &WorldConfig::width, "world units",
                                 "(0, 1e6]", "world width; origin at the lower left (text: 100)"));
  table.push_back(real_parameter("world.height", &M::world, &WorldConfig::height, "world units",
                                 "(0, 1e6]", "world height (text: 100)"));
  table.push_back(real_parameter("world.cell", &M::world, &WorldConfig::cell, "world units", "> 0",
                                 "side of a square coverage cell (text: 5, so 400 cells)"));
  {
    Parameter p{"world.obstacle", "world units", "x0 < x1, y0 < y1, overlapping the world",
                "axis-aligned obstacle 'x0 y0 x1 y1', repeatable; 'none' for an empty world "
                "(listing: -1 30 40 40 and 45 65 55 101)",
                true};
    p.get = [](const M& c) {
      std::vector<std::string> out;
      for (const Rect& r : c.world.obstacles) out.push_back(rect_text(r));
      if (out.empty()) out.push_back("none");
      return out;
    };
    p.set = [](M& c, const std::vector<std::string>& values) {
      c.world.obstacles.clear();
      if (values.size() == 1 && values[0] == "none") return;
      for (const auto& v : values) c.world.obstacles.push_back(parse_rect("world.obstacle", v));
    };
    table.push_back(p);
  }
  {
    Parameter p{"world.charger", "world units", "inside the world",
                "charger region 'x0 y0 x1 y1' (listing: 0 0 20 20)"};
    p.get = [](const M& c) { return std::vector{rect_text(c.world.charger)}; };
    p.set = [](M& c, const std::vector<std::string>& v) {
      c.world.charger = parse_rect("world.charger", one("world.charger", v));
    };
    table.push_back(p);
  }
  {
    Parameter p{"world.start", "world units, radians",
                "inside the world, outside obstacles, heading in [0, 2pi)",
                "start pose 'x y heading' (listing: 10 10 0)"};
    p.get = [](const M& c) {
      const Pose& s = c.world.start;
      return std::vector{
          fmt::format("{} {} {}", format_real(s.x), format_real(s.y), format_real(s.heading))};
    };
    p.set = [](M& c, const std::vector<std::string>& v) {
      const auto r = parse_reals("world.start", one("world.start", v), 3);
      c.world.start = {r[0], r[1], r[2]};
    };
    table.push_back(p);
  }
  table.push_back(
      real_parameter("robot.wheelbase", &M::robot, &RobotConfig::wheelbase, "world units", "> 0",
                     "heading change per step = (right - left) / wheelbase (listing: 3)"));
  table.push_back(
      real_parameter("robot.whisker_length", &M::robot, &RobotConfig::whisker_length, "world units",
                     ">= 0", "distance of the whisker test points from the centre (listing: 4)"));
  table.push_back(real_parameter("robot.whisker_angle", &M::robot, &RobotConfig::whisker_angle,
                                 "radians", "[0, pi]",
                                 "whisker angle either side of the heading (listing: 0.698132)"));
  table.push_back(count_parameter("network.hidden", &M::network, &NetworkConfig::hidden,
                                  "[1, 4096]", "hidden sigmoid units (text: 14)"));
  table.push_back(count_parameter("network.delay", &M::network, &NetworkConfig::delay, "[0, 64]",
                                  "output delay lines fed back as inputs (text: 0, 1 or 2)"));
  {
    Parameter p{"network.bias", "", "true or false",
                "append a constant input 1 (text and listing: no bias)"};
    p.get = [](const M& c) { return std::vector<std::string>{c.network.bias ? "true" : "false"}; };
    p.set = [](M& c, const std::vector<std::string>& v) {
      c.network.bias = parse_bool("network.bias", one("network.bias", v));
    };
    table.push_back(p);
  }
  {
    Parameter p{"numerics.math", "", "vector or libm",
                "exp/sin/cos: 'vector' SIMD polynomials (fast, ~1 ulp) or 'libm' per lane (as the "
                "listing)"};
    p.get = [](const M& c) {
      return std::vector<std::string>{c.numerics.math == MathMode::vector ? "vector" : "libm"};
    };
    p.set = [](M& c, const std::vector<std::string>& v) {
      const std::string text = one("numerics.math", v);
      if (text == "vector")
        c.numerics.math = MathMode::vector;
      else if (text == "libm")
        c.numerics.math = MathMode::libm;
      else
        throw InputError(fmt::format("numerics.math = '{}': must be 'vector' or 'libm'", text));
    };
    table.push_back(p);
  }
  table.push_back(count_parameter("pso.particles", &M::pso, &PsoConfig::particles, "[1, 100000]",
                                  "swarm size (listing: 10)"));
  table.push_back(count_parameter("pso.generations", &M::pso, &PsoConfig::generations, "[0, 1e8]",
                                  "generations after the initial swarm (text: 1000)"));
  table.push_back(
      real_parameter("pso.w", &M::pso, &PsoConfig::w, "", "[0, 2)", "inertia weight (text: 0.8)"));
  table.push_back(real_parameter("pso.c1", &M::pso, &PsoConfig::c1, "", ">= 0",
                                 "cognitive coefficient (text: 2.0; listing: 1.2)"));
  table.push_back(real_parameter("pso.c2", &M::pso, &PsoConfig::c2, "", ">= 0",
                                 "social coefficient (text: 2.0; listing: 1.2)"));
  table.push_back(real_parameter("pso.init_range", &M::pso, &PsoConfig::init_range, "", "> 0",
                                 "initial positions U(-r, r), velocities 0 (listing: 0.5)"));
  table.push_back(real_parameter("pso.vmax", &M::pso, &PsoConfig::vmax, "", ">= 0",
                                 "velocity clamp per dimension; 0 = off (listing: none)"));
  // The PSO variants of docs/pso.md (issue 13); the defaults are the paper's PSO.
  table.push_back(choice_parameter(
      "pso.variant", &M::pso, &PsoConfig::variant,
      {{"inertia", PsoVariant::inertia},
       {"constriction", PsoVariant::constriction},
       {"fips", PsoVariant::fips}},
      "velocity update: the paper's inertia weight (pagmo variant 1), Clerc-Kennedy "
      "constriction (pagmo 5) or the fully informed swarm (Mendes-Kennedy, pagmo 6); the last "
      "two need pso.c1 + pso.c2 > 4"));
  table.push_back(choice_parameter(
      "pso.topology", &M::pso, &PsoConfig::topology,
      {{"gbest", PsoTopology::gbest},
       {"ring", PsoTopology::ring},
       {"von_neumann", PsoTopology::von_neumann},
       {"random", PsoTopology::random}},
      "whose personal bests a particle sees: all (text), a ring, a von Neumann lattice or "
      "pagmo's adaptive random graph, redrawn after a generation without a new gbest"));
  table.push_back(count_parameter(
      "pso.neighbours", &M::pso, &PsoConfig::neighbours, "[1, 100000]",
      "ring: 2k neighbours, k on each side (even, < pso.particles); random: each particle "
      "informs itself and pso.neighbours - 1 drawn particles (<= pso.particles); else unused"));
  {
    Parameter p{"pso.w_end", "", "[0, 2)",
                "inertia of the last generation's move, linear from pso.w at generation 1; "
                "default: pso.w (no schedule); inertia variant only"};
    p.get = [](const M& c) { return std::vector{format_real(c.pso.final_inertia())}; };
    p.set = [](M& c, const std::vector<std::string>& v) {
      c.pso.w_end = parse_real("pso.w_end", one("pso.w_end", v));
    };
    table.push_back(p);
  }
  table.push_back(choice_parameter(
      "pso.boundary", &M::pso, &PsoConfig::boundary,
      {{"none", PsoBoundary::none},
       {"clamp", PsoBoundary::clamp},
       {"reflect", PsoBoundary::reflect}},
      "a position past [-pso.bound, pso.bound]: left (text), put on the bound with its velocity "
      "component 0, or mirrored back with it reversed"));
  table.push_back(real_parameter("pso.bound", &M::pso, &PsoConfig::bound, "", ">= 0",
                                 "half-width of the box of pso.boundary, per weight; > 0 and >= "
                                 "pso.init_range unless pso.boundary = none"));
  {
    std::string names;  // the registry's, in its order
    for (const auto& function : fitness_functions())
      names += (names.empty() ? "" : ", ") + function.name;
    Parameter p{
        "fitness.function", "", names,
        "fitness function (text: two_phase); mightysim fitness --list shows each one's keys"};
    p.get = [](const M& c) { return std::vector{c.fitness.function}; };
    p.set = [](M& c, const std::vector<std::string>& v) {
      c.fitness.function = one("fitness.function", v);
    };
    table.push_back(p);
  }
  table.push_back(count_parameter("fitness.coverage_steps", &M::fitness,
                                  &FitnessConfig::coverage_steps, "[1, 1e8]",
                                  "phase 1 (coverage) step budget (text: 5000)"));
  table.push_back(count_parameter("fitness.charge_steps", &M::fitness, &FitnessConfig::charge_steps,
                                  "[0, 1e8]",
                                  "phase 2 (return to charger) step budget (text: 5000)"));
  table.push_back(count_parameter(
      "fitness.coverage_target", &M::fitness, &FitnessConfig::coverage_target, "[0, cells]",
      "cells that end phase 1 (a >= test); 0 = all cells (text: 400; listing: 100)"));
  // The listing's behaviours where they differ from the text (configs/listing.ini sets them all).
  table.push_back(choice_parameter(
      "world.coverage_point", &M::world, &WorldConfig::coverage_point,
      {{"after_move", CoveragePoint::after_move}, {"before_clamp", CoveragePoint::before_clamp}},
      "where a move marks cells: the position after it (text) or the proposed point "
      "before the obstacle clamp, so cells inside obstacles count (listing)"));
  table.push_back(choice_parameter(
      "world.charger_test", &M::world, &WorldConfig::charger_test,
      {{"centre", ChargerTest::centre}, {"region", ChargerTest::region}},
      "IR flag and charger arrival: centre inside the charger (text) or the listing's "
      "region of the pre-clamp point, an obstacle overriding the charger (listing)"));
  table.push_back(
      real_parameter("robot.pi", &M::robot, &RobotConfig::pi, "", "(3, 3.2)",
                     "pi in heading arithmetic (text: double precision; listing: 3.14159265)"));
  table.push_back(choice_parameter(
      "robot.heading_wrap", &M::robot, &RobotConfig::heading_wrap,
      {{"wrap", HeadingWrap::wrap}, {"reflect", HeadingWrap::reflect}},
      "keep the heading in [0, 2pi) (text) or the listing's 'heading = 2*PI - heading' "
      "for negative headings (listing: reflect)"));
  table.push_back(
      choice_parameter("robot.whiskers", &M::robot, &RobotConfig::whiskers,
                       {{"text", WhiskerSides::text}, {"listing", WhiskerSides::listing}},
                       "text: the 4th input is the whisker at heading + angle (the robot's left); "
                       "listing: at heading - angle, each whisker angle wrapped like the heading"));
  table.push_back(choice_parameter(
      "robot.reverse", &M::robot, &RobotConfig::reverse,
      {{"slower", ReverseRule::slower}, {"faster", ReverseRule::faster}},
      "both wheels negative: reverse by the smaller magnitude (text) or the larger (listing)"));
  table.push_back(choice_parameter(
      "robot.initial_sensors", &M::robot, &RobotConfig::initial_sensors,
      {{"computed", InitialSensors::computed}, {"off", InitialSensors::off}},
      "sensors before the first step: computed at the start pose (text) or all off (listing)"));
  table.push_back(
      choice_parameter("network.delay_lines", &M::network, &NetworkConfig::delay_lines,
                       {{"text", DelayLines::text}, {"listing", DelayLines::listing}},
                       "delay slots hold both outputs of each delay (text), or the listing's shift "
                       "(index j*i): for d2 out0(t-2) is lost and one slot stays 0"));
  table.push_back(choice_parameter(
      "network.battery_input", &M::network, &NetworkConfig::battery_input,
      {{"text", BatteryInput::text}, {"listing", BatteryInput::listing}},
      "battery input +1 in coverage, -1 seeking the charger (text) or the reverse (listing)"));
  table.push_back(
      choice_parameter("network.ir_input", &M::network, &NetworkConfig::ir_input,
                       {{"ir", IrInput::ir}, {"zero", IrInput::zero}},
                       "sixth input: the IR flag +-1 (text) or 0, never assigned (listing)"));
  table.push_back(
      choice_parameter("fitness.coverage_test", &M::fitness, &FitnessConfig::coverage_test,
                       {{"at_least", CoverageTest::at_least}, {"exactly", CoverageTest::exactly}},
                       "phase 1 ends when cells >= target (text) or cells == target (listing)"));
  table.push_back(choice_parameter(
      "fitness.state", &M::fitness, &FitnessConfig::state,
      {{"clean", EvaluationState::clean}, {"carried", EvaluationState::carried}},
      "every evaluation starts from a clean state (text) or carries heading, displacement "
      "and sensor flags over from the previous particle's evaluation (listing: carried)"));
  table.push_back(choice_parameter(
      "network.buffer", &M::network, &NetworkConfig::buffer,
      {{"reset", RecurrentBuffer::reset}, {"persistent", RecurrentBuffer::persistent}},
      "delay lines start at 0 in every evaluation (text) or keep what the same particle's "
      "network left in its last evaluation (listing: persistent)"));
  // Each fitness function's own keys, from the registry.
  for (const auto& function : fitness_functions())
    for (const auto& fp : function.parameters) {
      const std::string key = "fitness." + fp.name;
      Parameter p{key, "", fp.range, fmt::format("{} ({})", fp.help, function.name)};
      const std::string name = fp.name;
      const FitnessParameterKind kind = fp.kind;
      // Canonical text whether the value was given or is the default (reals as %.17g).
      p.get = [key, name, kind](const M& c) {
        const std::string text = fitness_text(c.fitness, name);
        return std::vector{kind == FitnessParameterKind::real ? format_real(parse_real(key, text))
                                                              : text};
      };
      p.set = [key, name, kind](M& c, const std::vector<std::string>& v) {
        const std::string text = one(key, v);
        switch (kind) {
          case FitnessParameterKind::real:
            c.fitness.params[name] = format_real(parse_real(key, text));
            break;
          case FitnessParameterKind::count:
            c.fitness.params[name] = std::to_string(parse_count(key, text));
            break;
          case FitnessParameterKind::boolean:
            c.fitness.params[name] = parse_bool(key, text) ? "true" : "false";
            break;
          case FitnessParameterKind::name:
            c.fitness.params[name] = std::string(trim(text));
            break;
        }
      };
      table.push_back(p);
    }
  std::sort(table.begin(), table.end(),
            [](const Parameter& a, const Parameter& b) { return a.key < b.key; });
  return table;
}

}  // namespace

const std::vector<Parameter>& model_parameters() {
  static const std::vector<Parameter> table = build_parameters();
  return table;
}

const Parameter* find_parameter(const std::string& key) {
  for (const auto& p : model_parameters())
    if (p.key == key) return &p;
  return nullptr;
}

std::map<std::string, std::string> canonical_values(const ModelConfig& config) {
  std::map<std::string, std::string> out;
  for (const auto& p : model_parameters()) {
    std::string joined;
    for (const auto& v : p.get(config)) joined += (joined.empty() ? "" : "; ") + v;
    out[p.key] = joined;
  }
  return out;
}

}  // namespace mightysim
