#pragma once
// Exact repeats and cycles of the lockstep kernel (private to lib/sim). When a lane's network
// inputs repeat bit for bit, its outputs repeat; a lane that is back in a state it was in makes
// the same moves again, and the kernel skips them at once (Kernel::after_move). Header-only, so
// that the lane loop inlines it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lanes.hpp"
#include "network.hpp"
#include "robot.hpp"

namespace mightysim::detail {

// What a lane's last move says about its next ones (see Repeats::detect).
// kCycle: the whole state (inputs, pose) is back to the one of kCycleWindow steps ago or
// less; kSpinCycle: the same for the inputs and the position of a lane that turned in place in
// free space all along, whose heading alone goes on turning.
enum Repeat : std::uint8_t {
  kChanging = 0,
  kFixedPoint = 1,
  kSpinInFreeSpace = 2,
  kCycle = 3,
  kSpinCycle = 4
};
// Cycles of up to this many moves are found (a snapshot of every lane's state every this many
// steps, compared with every later state until the next one).
constexpr int kCycleWindow = 16;

struct Repeats {
  int inputs = 0;
  // The cycle snapshot: [block][input] inputs, [block][4] x, y, heading and charger flag,
  // [block] 1 while every move since was a turn in place in free space, 1 while the charger
  // flag stayed; [block][window] the turns made since.
  std::vector<Lane> snap_in, snap_pose, snap_spin, snap_flag, snap_turns;
  int snap_age = kCycleWindow;       // steps since the snapshot
  std::vector<std::uint8_t> repeat;  // [slot] Repeat of the last move

  void reserve(int blocks, int input_count) {
    inputs = input_count;
    const std::size_t nb = static_cast<std::size_t>(blocks);
    snap_in.assign(nb * inputs, Lane::Zero());
    snap_pose.assign(nb * 4, Lane::Zero());
    snap_spin.assign(nb, Lane::Zero());
    snap_flag.assign(nb, Lane::Zero());
    snap_turns.assign(nb * kCycleWindow, Lane::Zero());
    snap_age = kCycleWindow;
    repeat.assign(nb * kLanes, kChanging);
  }
  // A slot starts a new evaluation: no repeat, no cycle before the next snapshot.
  void start(int slot) {
    const int b = slot / kLanes, k = slot % kLanes;
    repeat[slot] = kChanging;
    snap_spin[b][k] = snap_flag[b][k] = 0;
  }
  void move_slot(int from, int to) {
    move_lane(snap_in, inputs, from, to);
    move_lane(snap_pose, 4, from, to);
    move_lane(snap_spin, 1, from, to);
    move_lane(snap_flag, 1, from, to);
    move_lane(snap_turns, kCycleWindow, from, to);
    repeat[to] = repeat[from];
  }

  // Before a step of blocks 0 .. nb - 1: every kCycleWindow steps, a snapshot of each lane.
  void before_step(int nb, const NetworkLanes& net, const Robot& robot) {
    if (snap_age == kCycleWindow) {
      std::copy_n(net.in.begin(), static_cast<std::size_t>(nb) * inputs, snap_in.begin());
      for (int b = 0; b < nb; ++b) {
        Lane* pose = &snap_pose[static_cast<std::size_t>(b) * 4];
        pose[0] = robot.x[b];
        pose[1] = robot.y[b];
        pose[2] = robot.heading[b];
        pose[3] = robot.charged[b];
        snap_spin[b] = snap_flag[b] = Lane::Ones();
      }
      snap_age = 0;
    }
    ++snap_age;
  }

  // Which lanes of block b will repeat their last move exactly, as long as the fitness task
  // does not change the battery input (checked by the caller). Equal inputs give equal outputs,
  // so the robot makes the same wheel commands again. A lane is at a fixed point when its pose
  // did not change (a wall or obstacle stopped it, or it neither moves nor turns): every later
  // step is the same. A lane spins in free space when it turns in place with no whisker able to
  // touch anything whatever the heading (Robot::spins_in_free_space): only its heading changes.
  void detect(int b, const NetworkLanes& net, const Robot& robot) {
    const Lane* now = net.inputs_of(b);
    const Lane* before = net.previous_inputs_of(b);
    std::uint8_t* out_repeat = &repeat[static_cast<std::size_t>(b) * kLanes];
    // A fixed point, a spin and a spin cycle do not move: most blocks have no such lane.
    Mask still = (vec(now[kDx]) == 0.0) & (vec(now[kDy]) == 0.0);
    Mask fixed{}, spin{};
    if (any(still)) {
      for (int i = kDx; i < inputs; ++i) still &= same_bits(vec(now[i]), vec(before[i]));
      fixed = same_bits(vec(robot.heading[b]), vec(robot.old_heading[b]));
      spin = robot.spins_in_free_space(b);
    }

    // Cycles: the state after this move against the snapshot taken snap_age moves ago. The
    // battery input compared is the one of this move; after_move checks that the task keeps it.
    const Lane* snap = &snap_in[static_cast<std::size_t>(b) * inputs];
    const Lane* pose = &snap_pose[static_cast<std::size_t>(b) * 4];
    snap_turns[static_cast<std::size_t>(b) * kCycleWindow + snap_age - 1] = robot.turn[b];
    const Mask spin_since = (vec(snap_spin[b]) != 0.0) & spin;
    const Mask flag_since =
        (vec(snap_flag[b]) != 0.0) & same_bits(vec(robot.charged[b]), vec(pose[3]));
    store(snap_spin[b], spin_since ? splat(1.0) : splat(0.0));
    store(snap_flag[b], flag_since ? splat(1.0) : splat(0.0));
    Mask back = flag_since & same_bits(vec(robot.x[b]), vec(pose[0])) &
                same_bits(vec(robot.y[b]), vec(pose[1]));
    if (!any(still) && !any(back)) {  // the usual case: every lane is on its way
      std::fill_n(out_repeat, kLanes, kChanging);
      return;
    }
    for (int i = 0; i < inputs; ++i) back &= same_bits(vec(now[i]), vec(snap[i]));
    const Mask cycle = back & same_bits(vec(robot.heading[b]), vec(pose[2]));
    const Mask spin_cycle = back & spin_since;
    const Mask code = (still & fixed)  ? Mask{} + std::int64_t{kFixedPoint}
                      : (still & spin) ? Mask{} + std::int64_t{kSpinInFreeSpace}
                      : cycle          ? Mask{} + std::int64_t{kCycle}
                      : spin_cycle     ? Mask{} + std::int64_t{kSpinCycle}
                                       : Mask{} + std::int64_t{kChanging};
    for (int k = 0; k < kLanes; ++k) out_repeat[k] = static_cast<std::uint8_t>(code[k]);
  }

  // The moves of `slot`'s repeat that fit in `moves`: its last move again and again, or as
  // many whole cycles as fit, which bring the lane back to this very state (its heading turned
  // on). 0 when the last move is not a repeat.
  int repeatable(int slot, int moves) const {
    if (repeat[slot] == kChanging) return 0;
    const int period = repeat[slot] >= kCycle ? snap_age : 1;
    return moves / period * period;
  }
  // Skips `skipped` moves (repeatable()'s) of `slot`: a spin's or a spin cycle's heading turns
  // on by the robot's own rule; a fixed point and a whole-state cycle end where they began.
  void skip(int slot, int skipped, Robot& robot) const {
    const int b = slot / kLanes, k = slot % kLanes;
    if (repeat[slot] == kSpinInFreeSpace)
      robot.heading[b][k] = robot.advance_heading(robot.heading[b][k], robot.turn[b][k], skipped);
    if (repeat[slot] == kSpinCycle) {
      const int period = snap_age;
      const Lane* turns = &snap_turns[static_cast<std::size_t>(b) * kCycleWindow];
      double h = robot.heading[b][k];
      for (int m = 0; m < skipped; m += period)
        for (int j = 0; j < period; ++j) h = robot.advance_heading(h, turns[j][k], 1);
      robot.heading[b][k] = h;
    }
  }
};

}  // namespace mightysim::detail
