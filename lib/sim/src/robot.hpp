#pragma once
// The robot of the lockstep kernel (private to lib/sim): its pose in lanes, its kinematics (the
// wheel commands, the turn, the move with walls and obstacles, the displacement it reports as
// dx, dy) and its sensors (whiskers, the IR charger sensor). Header-only, so that the kernel's
// lane loop inlines it. One place to change a sensor: sense() and initial_sensors() write every
// sensor slot of the input layout (inputs.hpp), and nothing else reads how a sensor works.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "inputs.hpp"
#include "lanes.hpp"
#include "listing_math.hpp"
#include "mightysim/config/model.hpp"

namespace mightysim::detail {

struct Robot {
  WorldConfig world;
  RobotConfig robot;
  MathMode math = MathMode::vector;
  IrInput ir_input = IrInput::ir;
  double cos_whisker = 1, sin_whisker = 0;
  double whisker_reach = 0;  // bound on a whisker point's distance from the centre

  // [block] lanes; slot s lives in block s / kLanes, lane s % kLanes.
  std::vector<Lane> x, y, heading, cos_h, sin_h;
  std::vector<Lane> charged;            // 1 where the charger test holds, else 0
  std::vector<Lane> mark_x, mark_y;     // the point a move marks cells at
  std::vector<Lane> turn;               // the last move's heading change
  std::vector<Lane> dist, old_heading;  // scratch of one move: its distance, the heading before

  explicit Robot(const ModelConfig& model)
      : world(model.world),
        robot(model.robot),
        math(model.numerics.math),
        ir_input(model.network.ir_input) {
    cos_whisker = std::cos(robot.whisker_angle);
    sin_whisker = std::sin(robot.whisker_angle);
    whisker_reach = robot.whisker_length * (1 + 1e-9) + 1e-9 * (1 + world.width + world.height);
  }

  void reserve(int blocks) {
    for (auto* v :
         {&x, &y, &heading, &cos_h, &sin_h, &charged, &mark_x, &mark_y, &turn, &dist, &old_heading})
      v->assign(blocks, Lane::Zero());
  }
  void place(int slot, const Pose& pose) {
    const int b = slot / kLanes, k = slot % kLanes;
    x[b][k] = pose.x;
    y[b][k] = pose.y;
    heading[b][k] = pose.heading;
  }
  void move_slot(int from, int to) {
    const int bf = from / kLanes, kf = from % kLanes, bt = to / kLanes, kt = to % kLanes;
    for (auto* v : {&x, &y, &heading, &cos_h, &sin_h, &charged, &mark_x, &mark_y, &turn})
      (*v)[bt][kt] = (*v)[bf][kf];
  }

  // An angle brought back into [0, 2 pi) by the configured rule.
  double wrap_angle(double a) const {
    const double two_pi = 2 * robot.pi;
    if (robot.heading_wrap == HeadingWrap::reflect) {
      if (a < 0) a = two_pi - a;  // the listing's reflection
      if (a > two_pi) a -= two_pi;
      return a;
    }
    a -= two_pi * std::floor(a / two_pi);
    return a >= two_pi ? a - two_pi : a;
  }

  // The heading after `moves` more turns of `step`, by the move's own rule, operation for
  // operation (the kernel's skipped repeats).
  double advance_heading(double h, double step, int moves) const {
    const double two_pi = 2 * robot.pi;
    if (robot.heading_wrap == HeadingWrap::wrap) {
      const double inverse = 1.0 / two_pi;
      for (int m = 0; m < moves; ++m) {
        h = h + step;
        const double turns = h * inverse;
        // floor(turns) is +0 for turns in (0, 1), and h - two_pi * +0 is h: skip the floor.
        if (!(turns > 0.0 && turns < 1.0)) h = h - two_pi * std::floor(turns);
        h = h >= two_pi ? h - two_pi : h;
      }
      return h;
    }
    for (int m = 0; m < moves; ++m) h = wrap_angle(h + step);
    return h;
  }

  // Sensors before the first move: computed at the start pose, or all off (listing).
  void initial_sensors(int b, Lane* lane_in) {
    heading_vector(b, kLanes);
    if (robot.initial_sensors == InitialSensors::computed) {
      const double* px = x[b].data();
      const double* py = y[b].data();
      for (int k = 0; k < kLanes; ++k) {
        charged[b][k] = world.charger.contains(px[k], py[k]) ? 1.0 : 0.0;
        if (world.charger_test == ChargerTest::region)
          for (const Rect& o : world.obstacles)
            if (o.contains(px[k], py[k])) charged[b][k] = 0.0;
      }
      sense(b, kLanes, lane_in);
      return;
    }
    lane_in[kLeftWhisker] = Lane::Constant(-1);
    lane_in[kRightWhisker] = Lane::Constant(-1);
    charged[b] = Lane::Zero();
    lane_in[kIr] = Lane::Constant(ir_input == IrInput::zero ? 0.0 : -1.0);
  }

  // cos and sin of the block's headings (libm: of its first `lanes` lanes, the ones in use).
  void heading_vector(int b, int lanes) {
    if (math == MathMode::vector) {
      sincos_vector(heading[b], sin_h[b], cos_h[b]);
      return;
    }
    sincos_libm(heading[b], sin_h[b], cos_h[b], lanes);
  }

  // The sensors: whiskers and IR input of block b at its current pose (heading vector and
  // charger flag already computed); `lanes` of its lanes are in use.
  void sense(int b, int lanes, Lane* lane_in) const {
    const Vec px = vec(x[b]), py = vec(y[b]);
    const double length = robot.whisker_length;
    Vec left_x, left_y, right_x, right_y;
    if (robot.whiskers == WhiskerSides::text) {
      // The robot's own left is counter-clockwise: heading + angle, one rotation of the heading.
      const Vec c = vec(cos_h[b]), s = vec(sin_h[b]);
      left_x = px + length * (c * cos_whisker - s * sin_whisker);
      left_y = py + length * (s * cos_whisker + c * sin_whisker);
      right_x = px + length * (c * cos_whisker + s * sin_whisker);
      right_y = py + length * (s * cos_whisker - c * sin_whisker);
    } else {
      // Listing: the fourth input ("lsw") looks at heading - angle, the fifth at heading +
      // angle, each angle wrapped by the heading rule and taken through cos and sin itself.
      const double angle = robot.whisker_angle;
      left_x = right_x = px;  // stale lanes of a part-filled block: no libm calls
      left_y = right_y = py;
      for (int k = 0; k < lanes; ++k) {
        const double first = wrap_angle(heading[b][k] - angle);
        const double second = wrap_angle(heading[b][k] + angle);
        left_x[k] = px[k] + length * cosine(first);
        left_y[k] = py[k] + length * sine(first);
        right_x[k] = px[k] + length * cosine(second);
        right_y[k] = py[k] + length * sine(second);
      }
    }
    store(lane_in[kLeftWhisker], touching(left_x, left_y));
    store(lane_in[kRightWhisker], touching(right_x, right_y));
    if (ir_input == IrInput::zero)
      store(lane_in[kIr], splat(0.0));
    else
      store(lane_in[kIr], vec(charged[b]) > 0.0 ? splat(1.0) : splat(-1.0));
  }

  double cosine(double a) const {
    if (math == MathMode::libm) return std::cos(a);
    Lane v = Lane::Constant(a), sn, cs;
    sincos_vector(v, sn, cs);
    return cs[0];
  }
  double sine(double a) const {
    if (math == MathMode::libm) return std::sin(a);
    Lane v = Lane::Constant(a), sn, cs;
    sincos_vector(v, sn, cs);
    return sn[0];
  }

  // +1 where a whisker point is outside the world (strictly) or inside an obstacle (closed).
  Vec touching(const Vec& px, const Vec& py) const {
    const double width = world.width, height = world.height;
    const Mask outside = (px < 0.0) | (px > width) | (py < 0.0) | (py > height);
    Vec hit = outside ? splat(1.0) : splat(-1.0);
    for (const Rect& o : world.obstacles)
      hit = ((px >= o.x0) & (px <= o.x1) & (py >= o.y0) & (py <= o.y1)) ? splat(1.0) : hit;
    return hit;
  }

  // The wheel commands in [-1, 1] of the network's two outputs.
  static void wheel_commands(const Lane& out0, const Lane& out1, Vec& left, Vec& right) {
    left = 2.0 * vec(out0) - 1.0;
    right = 2.0 * vec(out1) - 1.0;
  }

  // The move of block b by the wheel commands (text: turn first, then move by the slower wheel
  // when both wheels agree), clamped by the walls and obstacles; sets the charger flag and the
  // displacement inputs dx, dy. The sensors at the new pose are sense()'s.
  void move(int b, int lanes, const Vec& left, const Vec& right, Lane* lane_in) {
    const Vec step = (right - left) / robot.wheelbase;
    store(turn[b], step);
    Lane h = heading[b] + turn[b];
    const double two_pi = 2 * robot.pi;
    if (robot.heading_wrap == HeadingWrap::wrap) {
      h = h - two_pi * (h * (1.0 / two_pi)).floor();
      const Vec hv = vec(h);
      store(h, hv >= two_pi ? hv - two_pi : hv);
    } else {
      for (int k = 0; k < kLanes; ++k) h[k] = wrap_angle(h[k]);
    }
    const Vec lower = left < right ? left : right, higher = left > right ? left : right;
    const Vec back = robot.reverse == ReverseRule::faster ? lower : higher;
    const Vec distance = ((left > 0.0) & (right > 0.0))   ? lower
                         : ((left < 0.0) & (right < 0.0)) ? back
                                                          : splat(0.0);
    store(dist[b], distance);
    old_heading[b] = heading[b];
    heading[b] = h;
    heading_vector(b, lanes);
    const Vec c = vec(cos_h[b]), s = vec(sin_h[b]);
    const Vec px = vec(x[b]), py = vec(y[b]);
    const WorldConfig& w = world;
    const double width = w.width, height = w.height;
    const Vec tx = px + distance * c, ty = py + distance * s;
    Vec nx = tx < 0.0 ? splat(0.0) : (tx > width ? splat(width) : tx);
    Vec ny = ty < 0.0 ? splat(0.0) : (ty > height ? splat(height) : ty);
    // The proposed point, before any obstacle: the listing marks cells and finds its region here.
    const Vec mx = nx, my = ny;
    store(mark_x[b], mx);
    store(mark_y[b], my);
    Mask in_obstacle{};  // all lanes false
    // An obstacle clamps each coordinate to the side the current position lies on (listing).
    for (const Rect& o : w.obstacles) {
      const Mask inside = (nx >= o.x0) & (nx <= o.x1) & (ny >= o.y0) & (ny <= o.y1);
      Vec cx = px <= o.x0 ? splat(o.x0) : nx;
      cx = px >= o.x1 ? splat(o.x1) : cx;
      Vec cy = py <= o.y0 ? splat(o.y0) : ny;
      cy = py >= o.y1 ? splat(o.y1) : cy;
      nx = inside ? cx : nx;
      ny = inside ? cy : ny;
      in_obstacle |= inside;
    }
    const Rect& ch = w.charger;
    const Mask in_charger =
        w.charger_test == ChargerTest::centre
            ? (nx >= ch.x0) & (nx <= ch.x1) & (ny >= ch.y0) & (ny <= ch.y1)
            : ~in_obstacle & (mx >= ch.x0) & (mx <= ch.x1) & (my >= ch.y0) & (my <= ch.y1);
    store(charged[b], in_charger ? splat(1.0) : splat(0.0));
    store(lane_in[kDx], nx - px);
    store(lane_in[kDy], ny - py);
    store(x[b], nx);
    store(y[b], ny);
  }

  // Lanes of block b whose last move was a turn in place (distance 0) farther than a whisker's
  // reach from every wall and obstacle: only the heading changes, and no whisker can touch
  // whatever the heading, so the sensors stay as they are while it goes on turning.
  Mask spins_in_free_space(int b) const {
    const Vec px = vec(x[b]), py = vec(y[b]);
    const double reach = whisker_reach;
    const double width = world.width, height = world.height;
    Mask free =
        (px - reach >= 0.0) & (px + reach <= width) & (py - reach >= 0.0) & (py + reach <= height);
    for (const Rect& o : world.obstacles) {
      const double x0 = o.x0 - reach, x1 = o.x1 + reach, y0 = o.y0 - reach, y1 = o.y1 + reach;
      free &= (px < x0) | (px > x1) | (py < y0) | (py > y1);
    }
    return free & (vec(dist[b]) == 0.0);
  }
};

}  // namespace mightysim::detail
