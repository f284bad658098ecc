#include "mightysim/world/world.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <string>

#include "mightysim/core/error.hpp"
#include "mightysim/core/text.hpp"

namespace mightysim {

int WorldConfig::columns() const {
  return static_cast<int>(std::ceil(width / cell));
}
int WorldConfig::rows() const {
  return static_cast<int>(std::ceil(height / cell));
}

namespace {

void require_finite_rect(const Rect& r, const std::string& key) {
  for (double v : {r.x0, r.y0, r.x1, r.y1})
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: coordinates must be finite", key));
  if (!(r.x0 < r.x1) || !(r.y0 < r.y1))
    throw InputError(
        fmt::format("{} = {} {} {} {}: needs x0 < x1 and y0 < y1", key, r.x0, r.y0, r.x1, r.y1));
}

}  // namespace

void WorldConfig::validate() const {
  // Sizes: the grid must be small enough to index with int and allocate per lane.
  require(std::isfinite(width) && width > 0 && width <= 1e6, "world.width", width,
          "must be in (0, 1e6]");
  require(std::isfinite(height) && height > 0 && height <= 1e6, "world.height", height,
          "must be in (0, 1e6]");
  require(std::isfinite(cell) && cell > 0, "world.cell", cell, "must be > 0");
  require(width / cell * (height / cell) <= 1e6, "world.cell", cell,
          "gives more than 1e6 coverage cells");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Rect& o = obstacles[i];
    const std::string key = fmt::format("world.obstacle #{}", i + 1);
    require_finite_rect(o, key);
    // An obstacle may reach past the border (the listing's do), but must overlap the world.
    if (o.x1 < 0 || o.y1 < 0 || o.x0 > width || o.y0 > height)
      throw InputError(fmt::format("{} = {} {} {} {}: lies outside the {} x {} world", key, o.x0,
                                   o.y0, o.x1, o.y1, width, height));
  }
  const Rect& ch = charger;
  require_finite_rect(ch, "world.charger");
  if (ch.x0 < 0 || ch.y0 < 0 || ch.x1 > width || ch.y1 > height)
    throw InputError(fmt::format("world.charger = {} {} {} {}: must lie inside the {} x {} world",
                                 ch.x0, ch.y0, ch.x1, ch.y1, width, height));
  const Pose& s = start;
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.heading) || s.x < 0 ||
      s.y < 0 || s.x > width || s.y > height)
    throw InputError(fmt::format("world.start = {} {} {}: must lie inside the {} x {} world", s.x,
                                 s.y, s.heading, width, height));
  require(s.heading >= 0 && s.heading < 2 * std::numbers::pi, "world.start heading", s.heading,
          "must be in [0, 2*pi)");
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].contains(s.x, s.y))
      throw InputError(
          fmt::format("world.start = {} {}: lies inside obstacle #{}", s.x, s.y, i + 1));
}

void RobotConfig::validate() const {
  require(std::isfinite(wheelbase) && wheelbase > 0, "robot.wheelbase", wheelbase, "must be > 0");
  require(std::isfinite(whisker_length) && whisker_length >= 0, "robot.whisker_length",
          whisker_length, "must be >= 0");
  require(std::isfinite(whisker_angle) && whisker_angle >= 0 && whisker_angle <= std::numbers::pi,
          "robot.whisker_angle", whisker_angle, "must be in [0, pi]");
  require(std::isfinite(pi) && pi > 3 && pi < 3.2, "robot.pi", pi, "must be in (3, 3.2)");
}

}  // namespace mightysim
