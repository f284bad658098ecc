#include "mightysim/model.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>

#include "mightysim/core/error.hpp"
#include "mightysim/fitness.hpp"

namespace mightysim {

int WorldConfig::columns() const {
  return static_cast<int>(std::ceil(width / cell));
}
int WorldConfig::rows() const {
  return static_cast<int>(std::ceil(height / cell));
}

namespace {

void require(bool ok, const char* key, double value, const char* rule) {
  if (!ok) throw InputError(fmt::format("{} = {}: {}", key, value, rule));
}

void require_finite_rect(const Rect& r, const std::string& key) {
  for (double v : {r.x0, r.y0, r.x1, r.y1})
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: coordinates must be finite", key));
  if (!(r.x0 < r.x1) || !(r.y0 < r.y1))
    throw InputError(
        fmt::format("{} = {} {} {} {}: needs x0 < x1 and y0 < y1", key, r.x0, r.y0, r.x1, r.y1));
}

}  // namespace

void ModelConfig::validate() const {
  // Sizes: the grid must be small enough to index with int and allocate per lane.
  require(std::isfinite(world.width) && world.width > 0 && world.width <= 1e6, "world.width",
          world.width, "must be in (0, 1e6]");
  require(std::isfinite(world.height) && world.height > 0 && world.height <= 1e6, "world.height",
          world.height, "must be in (0, 1e6]");
  require(std::isfinite(world.cell) && world.cell > 0, "world.cell", world.cell, "must be > 0");
  require(world.width / world.cell * (world.height / world.cell) <= 1e6, "world.cell", world.cell,
          "gives more than 1e6 coverage cells");
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Rect& o = world.obstacles[i];
    const std::string key = fmt::format("world.obstacle #{}", i + 1);
    require_finite_rect(o, key);
    // An obstacle may reach past the border (the listing's do), but must overlap the world.
    if (o.x1 < 0 || o.y1 < 0 || o.x0 > world.width || o.y0 > world.height)
      throw InputError(fmt::format("{} = {} {} {} {}: lies outside the {} x {} world", key, o.x0,
                                   o.y0, o.x1, o.y1, world.width, world.height));
  }
  const Rect& ch = world.charger;
  require_finite_rect(ch, "world.charger");
  if (ch.x0 < 0 || ch.y0 < 0 || ch.x1 > world.width || ch.y1 > world.height)
    throw InputError(fmt::format("world.charger = {} {} {} {}: must lie inside the {} x {} world",
                                 ch.x0, ch.y0, ch.x1, ch.y1, world.width, world.height));
  const Pose& s = world.start;
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.heading) || s.x < 0 ||
      s.y < 0 || s.x > world.width || s.y > world.height)
    throw InputError(fmt::format("world.start = {} {} {}: must lie inside the {} x {} world", s.x,
                                 s.y, s.heading, world.width, world.height));
  require(s.heading >= 0 && s.heading < 2 * std::numbers::pi, "world.start heading", s.heading,
          "must be in [0, 2*pi)");
  for (std::size_t i = 0; i < world.obstacles.size(); ++i)
    if (world.obstacles[i].contains(s.x, s.y))
      throw InputError(
          fmt::format("world.start = {} {}: lies inside obstacle #{}", s.x, s.y, i + 1));

  require(std::isfinite(robot.wheelbase) && robot.wheelbase > 0, "robot.wheelbase", robot.wheelbase,
          "must be > 0");
  require(std::isfinite(robot.whisker_length) && robot.whisker_length >= 0, "robot.whisker_length",
          robot.whisker_length, "must be >= 0");
  require(std::isfinite(robot.whisker_angle) && robot.whisker_angle >= 0 &&
              robot.whisker_angle <= std::numbers::pi,
          "robot.whisker_angle", robot.whisker_angle, "must be in [0, pi]");

  require(std::isfinite(robot.pi) && robot.pi > 3 && robot.pi < 3.2, "robot.pi", robot.pi,
          "must be in (3, 3.2)");
  require(network.hidden >= 1 && network.hidden <= 4096, "network.hidden", network.hidden,
          "must be in [1, 4096]");
  require(network.delay >= 0 && network.delay <= 64, "network.delay", network.delay,
          "must be in [0, 64]");

  require(pso.particles >= 1 && pso.particles <= 100000, "pso.particles", pso.particles,
          "must be in [1, 100000]");
  require(pso.generations >= 0 && pso.generations <= 100000000, "pso.generations", pso.generations,
          "must be in [0, 1e8]");
  require(std::isfinite(pso.w) && pso.w >= 0 && pso.w < 2, "pso.w", pso.w, "must be in [0, 2)");
  require(std::isfinite(pso.c1) && pso.c1 >= 0, "pso.c1", pso.c1, "must be >= 0");
  require(std::isfinite(pso.c2) && pso.c2 >= 0, "pso.c2", pso.c2, "must be >= 0");
  require(std::isfinite(pso.init_range) && pso.init_range > 0, "pso.init_range", pso.init_range,
          "must be > 0");
  require(std::isfinite(pso.vmax) && pso.vmax >= 0, "pso.vmax", pso.vmax,
          "must be >= 0 (0 = no clamp)");

  const FitnessFunction* function = find_fitness_function(fitness.function);
  if (!function) {
    std::string known;
    for (const auto& f : fitness_functions()) known += (known.empty() ? "" : ", ") + f.name;
    throw InputError(fmt::format("fitness.function = {}: unknown function (known: {})",
                                 fitness.function, known));
  }
  require(fitness.coverage_steps >= 1 && fitness.coverage_steps <= 100000000,
          "fitness.coverage_steps", fitness.coverage_steps, "must be in [1, 1e8]");
  require(fitness.charge_steps >= 0 && fitness.charge_steps <= 100000000, "fitness.charge_steps",
          fitness.charge_steps, "must be in [0, 1e8]");
  require(fitness.coverage_target >= 0 && fitness.coverage_target <= world.cells(),
          "fitness.coverage_target", fitness.coverage_target,
          "must be in [0, cells] (0 = all cells)");
  if (function->validate) function->validate(*this);
}

}  // namespace mightysim
