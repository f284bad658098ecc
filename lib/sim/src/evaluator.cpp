// The lockstep kernel. One robot step depends on the previous one, so a single robot is
// latency-bound; the particles of a generation are independent chains, so the kernel steps
// kLanes of them at once in SIMD lanes (stored as Eigen fixed-size arrays, weights
// [input][hidden][lane]; computed as vectors, lanes.hpp), and each stage of a step runs over all
// blocks before the next (step_blocks). Every operation is element-wise, so a lane's arithmetic
// does not depend on the lane it sits in or on its neighbours: a network evaluated alone gives
// bit-identical results to the same network in a batch. Finished lanes are compacted away so
// that the remaining ones fill as few blocks as possible. Moves that cannot change a result are
// not made one by one: quiet moves are only counted (count_quiet), exact repeats and cycles are
// skipped at once (detect_repeats, after_move).
#include "mightysim/sim/evaluator.hpp"

#include "coverage.hpp"
#include "lanes.hpp"
#include "mightysim/core/rng.hpp"
#include "mightysim/fitness/fitness.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <variant>

namespace mightysim {

namespace detail {

// Input slots of the network (NetworkShape order).
enum Input : int { kBattery = 0, kDx, kDy, kLeftWhisker, kRightWhisker, kIr, kFirstDelaySlot };

// The noise of one robust episode as a function of the step: every lane that runs the episode
// reads the same numbers at the same step, which makes them common random numbers.
struct NoiseTable {
  std::vector<double> dx, dy, motor_left, motor_right;
  std::vector<std::uint8_t> flip_left, flip_right;
  int length() const { return static_cast<int>(dx.size()); }
};

// How one evaluation starts: its pose and, for robust episodes, its noise.
struct EpisodeSetup {
  Pose start;
  const NoiseTable* noise = nullptr;
  const double* carried_inputs = nullptr;  // fitness.state = carried: inputs dx .. IR to start from
  double carried_charged = 0;
  const double* buffer = nullptr;  // network.buffer = persistent: the delay slots
};

// What evaluate_one records of its one evaluation; either may be null.
struct Recording {
  std::vector<PathPoint>* path = nullptr;
  std::vector<CellMark>* cells = nullptr;
};

// The kernel's coverage bitmap as a task's `Cells` while recording: it marks as the bitmap
// does and lists each cell it newly marks (step and phase are filled in after the move).
struct RecordingCells {
  CoverageMap& map;
  std::vector<CellMark>* marked;
  int mark(int slot, double px, double py) {
    return map.mark(slot, px, py, [&](int column, int row) {
      if (marked) marked->push_back({0, Phase::coverage, column, row});
    });
  }
  void clear(int slot) { map.clear(slot); }
};

// What a lane's last move says about its next ones (see detect_repeats).
// kCycle: the whole state (inputs, pose) is back to the one of kCycleWindow steps ago or
// less; kSpinCycle: the same for the inputs and the position of a lane that turned in place in
// free space all along, whose heading alone goes on turning (see detect_repeats).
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

struct KernelState {
  // Model constants.
  ModelConfig config;
  NetworkShape shape;
  int inputs = 0, hidden = 0;
  double cos_whisker = 1, sin_whisker = 0;
  double whisker_reach = 0;  // bound on a whisker point's distance from the centre

  // Lane storage; slot s lives in block s / kLanes, lane s % kLanes.
  int blocks = 0;
  std::vector<Lane> in;                           // [block][input]
  std::vector<Lane> prev_in;                      // [block][input] the inputs of the last step
  std::vector<Lane> w_ih;                         // [block][input][hidden]
  std::vector<Lane> w_ho;                         // [block][hidden][output]
  std::vector<Lane> x, y, heading, cos_h, sin_h;  // [block]
  std::vector<Lane> charged;                      // [block] 1 where the charger test holds, else 0
  std::vector<Lane> mark_x, mark_y;               // [block] the point a move marks cells at
  std::vector<Lane> turn;                         // [block] the last step's heading change
  // The cycle snapshot (see detect_repeats): [block][input] inputs, [block][4] x, y, heading and
  // charger flag, [block] 1 while every move since was a turn in place in free space, 1 while
  // the charger flag stayed; [block][window] the turns made since.
  std::vector<Lane> snap_in, snap_pose, snap_spin, snap_flag, snap_turns;
  int snap_age = kCycleWindow;  // steps since the snapshot
  // Scratch of one step: [block][hidden] activations, [block][output] outputs, [block] the
  // move's distance and the heading before it.
  std::vector<Lane> act, out, dist, old_heading;

  // Per-slot scalar state.
  std::vector<int> particle;             // which result this slot writes
  std::vector<const NoiseTable*> noise;  // robust episodes only
  std::vector<int> tick;                 // moves made in this evaluation
  // Quiet moves (see quiet()): how many more the task allows, under which charger flag, and
  // how many were made since the task last saw a move (it counts them in one skip_moves call).
  std::vector<int> quiet_left, quiet_made;
  std::vector<std::uint8_t> quiet_charged;
  std::vector<std::uint8_t> quiet_marks;  // [slot] the task's marks_cells after its last move
  std::vector<unsigned> busy;        // [block] a bit per lane whose move the task sees this step
  std::vector<std::uint8_t> repeat;  // [slot] Repeat of the last move
  CoverageMap cells;
  EpisodeTask task;  // the fitness function's bookkeeping
  // The state each row ended in (all inputs, heading, charger flag), for carried evaluations.
  std::vector<double> end_inputs, end_heading, end_charged;
  bool noisy = false;  // some slot of this run has a noise table
  // Skip the exact repeats of a lane's last move (off while recording a path or with noise).
  bool skip_repeats = true;
  // Count quiet moves without the task (off while recording a path: each move's phase is asked).
  bool quiet_moves = true;

  // The robust wrapper's protocol (fitness.function = robust).
  std::optional<RobustProtocol> robust;
  int max_moves = 0;

  KernelState(const ModelConfig& model, FitnessPlan plan)
      : config(model),
        shape(NetworkShape::from(model.network)),
        cells(model.world),
        task(std::move(plan.task)),
        robust(plan.robust) {
    inputs = shape.inputs();
    hidden = shape.hidden;
    cos_whisker = std::cos(model.robot.whisker_angle);
    sin_whisker = std::sin(model.robot.whisker_angle);
    whisker_reach = model.robot.whisker_length * (1 + 1e-9) +
                    1e-9 * (1 + model.world.width + model.world.height);
    max_moves = std::visit([](const auto& t) { return t.max_moves(); }, task);
  }
  explicit KernelState(const ModelConfig& model)
      : KernelState(model, fitness_plan(model.fitness, model.fitness_context())) {}

  // Episode k of the episodes keyed `key`: a start pose and the noise of every step, drawn from
  // xoshiro256** seeded with splitmix64(key ^ splitmix64(k + 1)). Draw order: the start x, y
  // (redrawn while inside an obstacle) and heading, then per step dx, dy noise, the two flip
  // tests and the two motor noises. Gaussians by Box-Muller: sqrt(-2 ln(1 - u1)) cos(2 pi u2).
  void draw_episode(std::uint64_t key, int k, EpisodeSetup& setup, NoiseTable& table) const {
    Rng rng(splitmix64(key ^ splitmix64(static_cast<std::uint64_t>(k) + 1)));
    const auto gauss = [&rng](double sd) {
      const double u1 = 1.0 - rng.uniform01(), u2 = rng.uniform01();
      return sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
    };
    setup.start = config.world.start;
    if (robust->random_start) {
      for (int attempt = 0;; ++attempt) {
        setup.start.x = rng.uniform(robust->start_low, robust->start_high);
        setup.start.y = rng.uniform(robust->start_low, robust->start_high);
        bool blocked = false;
        for (const Rect& o : config.world.obstacles)
          blocked = blocked || o.contains(setup.start.x, setup.start.y);
        if (!blocked) break;
        if (attempt > 10000)  // validate() refuses a box less than 1% free of obstacles
          throw std::logic_error("robust: 10000 start poses in a row inside obstacles");
      }
      setup.start.heading = rng.uniform(0.0, kTwoPi);
    }
    const std::size_t n = static_cast<std::size_t>(max_moves);
    for (auto* v : {&table.dx, &table.dy, &table.motor_left, &table.motor_right}) v->resize(n);
    table.flip_left.resize(n);
    table.flip_right.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      table.dx[t] = gauss(robust->sensor_sd);
      table.dy[t] = gauss(robust->sensor_sd);
      table.flip_left[t] = rng.uniform01() < robust->flip_p;
      table.flip_right[t] = rng.uniform01() < robust->flip_p;
      table.motor_left[t] = gauss(robust->motor_sd);
      table.motor_right[t] = gauss(robust->motor_sd);
    }
    setup.noise = &table;
  }

  // K episodes per row; rows sharing a key share episodes (common random numbers). Fitness and
  // components are means over the episodes; cells, bonuses and steps are totals.
  template <bool kRecord>
  void run_robust(std::span<const double> positions, std::span<EpisodeResult> results,
                  const Recording* record, std::span<const std::uint64_t> keys) {
    const std::size_t count = results.size();
    std::vector<std::uint64_t> distinct;
    for (std::size_t p = 0; p < count; ++p) {
      const std::uint64_t key = keys.empty() ? 0 : keys[p];
      if (std::find(distinct.begin(), distinct.end(), key) == distinct.end())
        distinct.push_back(key);
    }
    std::vector<EpisodeResult> sum(count), one(count);
    std::vector<NoiseTable> tables(distinct.size());
    std::vector<EpisodeSetup> by_key(distinct.size()), setups(count);
    const int episodes = robust->episodes;
    for (int k = 0; k < episodes; ++k) {
      for (std::size_t d = 0; d < distinct.size(); ++d)
        draw_episode(distinct[d], k, by_key[d], tables[d]);
      for (std::size_t p = 0; p < count; ++p) {
        const std::uint64_t key = keys.empty() ? 0 : keys[p];
        setups[p] = by_key[std::find(distinct.begin(), distinct.end(), key) - distinct.begin()];
      }
      if (kRecord && k == 0)
        run<true>(positions, one, record, setups);
      else
        run<false>(positions, one, nullptr, setups);
      for (std::size_t p = 0; p < count; ++p) {
        EpisodeResult& s = sum[p];
        const EpisodeResult& r = one[p];
        s.fitness += r.fitness;
        s.coverage += r.coverage;
        s.charge += r.charge;
        s.cells += r.cells;
        s.coverage_bonus += r.coverage_bonus;
        s.charge_bonus += r.charge_bonus;
        s.steps_coverage += r.steps_coverage;
        s.steps_charge += r.steps_charge;
      }
    }
    for (std::size_t p = 0; p < count; ++p) {
      results[p] = sum[p];
      results[p].fitness /= episodes;
      results[p].coverage /= episodes;
      results[p].charge /= episodes;
    }
  }

  void reserve(int count) {
    blocks = (count + kLanes - 1) / kLanes;
    in.assign(static_cast<std::size_t>(blocks) * inputs, Lane::Zero());
    prev_in.assign(static_cast<std::size_t>(blocks) * inputs, Lane::Zero());
    w_ih.assign(static_cast<std::size_t>(blocks) * inputs * hidden, Lane::Zero());
    w_ho.assign(static_cast<std::size_t>(blocks) * hidden * NetworkShape::kOutputs, Lane::Zero());
    for (auto* v :
         {&x, &y, &heading, &cos_h, &sin_h, &charged, &mark_x, &mark_y, &turn, &dist, &old_heading})
      v->assign(blocks, Lane::Zero());
    act.assign(static_cast<std::size_t>(blocks) * hidden, Lane::Zero());
    snap_in.assign(static_cast<std::size_t>(blocks) * inputs, Lane::Zero());
    snap_pose.assign(static_cast<std::size_t>(blocks) * 4, Lane::Zero());
    snap_spin.assign(blocks, Lane::Zero());
    snap_flag.assign(blocks, Lane::Zero());
    snap_turns.assign(static_cast<std::size_t>(blocks) * kCycleWindow, Lane::Zero());
    snap_age = kCycleWindow;
    out.assign(static_cast<std::size_t>(blocks) * NetworkShape::kOutputs, Lane::Zero());
    const std::size_t slots = static_cast<std::size_t>(blocks) * kLanes;
    particle.assign(slots, -1);
    noise.assign(slots, nullptr);
    tick.assign(slots, 0);
    repeat.assign(slots, kChanging);
    quiet_left.assign(slots, 0);
    quiet_made.assign(slots, 0);
    quiet_charged.assign(slots, 0);
    quiet_marks.assign(slots, 1);
    busy.assign(blocks, 0);
    cells.resize(slots);
    std::visit([&](auto& t) { t.resize(static_cast<int>(slots)); }, task);
  }

  // Loads a network into a slot and resets everything an evaluation starts from.
  void load(int slot, int which, std::span<const double> weights, const EpisodeSetup& setup) {
    const int b = slot / kLanes, k = slot % kLanes;
    const int n_ih = inputs * hidden;
    for (int j = 0; j < n_ih; ++j) w_ih[static_cast<std::size_t>(b) * n_ih + j][k] = weights[j];
    const int n_ho = hidden * NetworkShape::kOutputs;
    for (int j = 0; j < n_ho; ++j)
      w_ho[static_cast<std::size_t>(b) * n_ho + j][k] = weights[n_ih + j];
    Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    for (int i = 0; i < inputs; ++i) lane_in[i][k] = 0;  // delay lines start at 0
    if (shape.bias) lane_in[inputs - 1][k] = 1;
    if (setup.buffer)
      for (int d = 0; d < shape.delay * NetworkShape::kOutputs; ++d)
        lane_in[kFirstDelaySlot + d][k] = setup.buffer[d];
    x[b][k] = setup.start.x;
    y[b][k] = setup.start.y;
    heading[b][k] = setup.start.heading;
    particle[slot] = which;
    noise[slot] = setup.noise;
    tick[slot] = 0;
    repeat[slot] = kChanging;
    snap_spin[b][k] = snap_flag[b][k] = 0;  // no cycle before the next snapshot
    quiet_left[slot] = quiet_made[slot] = 0;
    quiet_marks[slot] = 1;
    std::visit(
        [&](auto& t) {
          t.start(slot);
          lane_in[kBattery][k] = t.battery_input(slot);
        },
        task);
    cells.clear(slot);
  }

  // An angle brought back into [0, 2 pi) by the configured rule.
  double wrap_angle(double a) const {
    const double two_pi = 2 * config.robot.pi;
    if (config.robot.heading_wrap == HeadingWrap::reflect) {
      if (a < 0) a = two_pi - a;  // the listing's reflection
      if (a > two_pi) a -= two_pi;
      return a;
    }
    a -= two_pi * std::floor(a / two_pi);
    return a >= two_pi ? a - two_pi : a;
  }

  // Sensors before the first step: computed at the start pose, or all off (listing).
  void initial_sensors(int b) {
    heading_vector(b, kLanes);
    if (config.robot.initial_sensors == InitialSensors::computed) {
      const double* px = x[b].data();
      const double* py = y[b].data();
      for (int k = 0; k < kLanes; ++k) {
        charged[b][k] = config.world.charger.contains(px[k], py[k]) ? 1.0 : 0.0;
        if (config.world.charger_test == ChargerTest::region)
          for (const Rect& o : config.world.obstacles)
            if (o.contains(px[k], py[k])) charged[b][k] = 0.0;
      }
      sense(b, kLanes);
      return;
    }
    Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    lane_in[kLeftWhisker] = Lane::Constant(-1);
    lane_in[kRightWhisker] = Lane::Constant(-1);
    charged[b] = Lane::Zero();
    lane_in[kIr] = Lane::Constant(config.network.ir_input == IrInput::zero ? 0.0 : -1.0);
  }

  // cos and sin of the block's headings (libm: of its first `lanes` lanes, the ones in use).
  void heading_vector(int b, int lanes) {
    if (config.numerics.math == MathMode::vector) {
      sincos_vector(heading[b], sin_h[b], cos_h[b]);
      return;
    }
    for (int k = 0; k < lanes; ++k) {
      cos_h[b][k] = std::cos(heading[b][k]);
      sin_h[b][k] = std::sin(heading[b][k]);
    }
  }

  // Whiskers and IR input of a block at its current pose (heading vector and charger flag
  // already computed); `lanes` of its lanes are in use.
  void sense(int b, int lanes) {
    const Vec px = vec(x[b]), py = vec(y[b]);
    const double length = config.robot.whisker_length;
    Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    Vec left_x, left_y, right_x, right_y;
    if (config.robot.whiskers == WhiskerSides::text) {
      // The robot's own left is counter-clockwise: heading + angle, one rotation of the heading.
      const Vec c = vec(cos_h[b]), s = vec(sin_h[b]);
      left_x = px + length * (c * cos_whisker - s * sin_whisker);
      left_y = py + length * (s * cos_whisker + c * sin_whisker);
      right_x = px + length * (c * cos_whisker + s * sin_whisker);
      right_y = py + length * (s * cos_whisker - c * sin_whisker);
    } else {
      // Listing: the fourth input ("lsw") looks at heading - angle, the fifth at heading +
      // angle, each angle wrapped by the heading rule and taken through cos and sin itself.
      const double angle = config.robot.whisker_angle;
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
    if (config.network.ir_input == IrInput::zero)
      store(lane_in[kIr], splat(0.0));
    else
      store(lane_in[kIr], vec(charged[b]) > 0.0 ? splat(1.0) : splat(-1.0));
  }

  double cosine(double a) const {
    if (config.numerics.math == MathMode::libm) return std::cos(a);
    Lane v = Lane::Constant(a), sn, cs;
    sincos_vector(v, sn, cs);
    return cs[0];
  }
  double sine(double a) const {
    if (config.numerics.math == MathMode::libm) return std::sin(a);
    Lane v = Lane::Constant(a), sn, cs;
    sincos_vector(v, sn, cs);
    return sn[0];
  }

  // +1 where a whisker point is outside the world (strictly) or inside an obstacle (closed).
  Vec touching(const Vec& px, const Vec& py) const {
    const double width = config.world.width, height = config.world.height;
    const Mask outside = (px < 0.0) | (px > width) | (py < 0.0) | (py > height);
    Vec hit = outside ? splat(1.0) : splat(-1.0);
    for (const Rect& o : config.world.obstacles)
      hit = ((px >= o.x0) & (px <= o.x1) & (py >= o.y0) & (py <= o.y1)) ? splat(1.0) : hit;
    return hit;
  }

  // The input sums of hidden units h .. h + kUnits - 1 of a block, each in input order, kept in
  // registers while the inputs stream past (7 units: the paper's 14 in two passes).
  template <MathMode kMath, int kUnits>
  void hidden_sums(const Lane* lane_in, const double* wi, double* act, int h) const {
    const int stride = hidden * kLanes;  // one input's weights of every hidden unit
    double acc[kUnits][kLanes];
    const double* x0 = lane_in[0].data();
    for (int u = 0; u < kUnits; ++u)
      for (int k = 0; k < kLanes; ++k) acc[u][k] = wi[(h + u) * kLanes + k] * x0[k];
    for (int i = 1; i < inputs; ++i) {
      const double* xi = lane_in[i].data();
      const double* w = wi + static_cast<std::size_t>(i) * stride + h * kLanes;
      for (int u = 0; u < kUnits; ++u)
        for (int k = 0; k < kLanes; ++k) {
          // The vector mode fuses the multiply-add (std::fma, exact on every CPU); libm mode
          // rounds twice, exactly as the listing's plain loop.
          if constexpr (kMath == MathMode::vector)
            acc[u][k] = mul_add(w[u * kLanes + k], xi[k], acc[u][k]);
          else
            acc[u][k] += w[u * kLanes + k] * xi[k];
        }
    }
    for (int u = 0; u < kUnits; ++u)
      for (int k = 0; k < kLanes; ++k) act[(h + u) * kLanes + k] = acc[u][k];
  }

  // The lanes of block b in use when `active` slots are.
  static int lanes_of(int b, int active) { return std::min(kLanes, active - b * kLanes); }

  // The logistic function of the `per_block` lanes of each of blocks 0 .. nb - 1, in place.
  template <MathMode kMath>
  void logistic(Lane* v, int per_block, int nb, int active) const {
    if constexpr (kMath == MathMode::vector) {
      sigmoid_vector(v[0].data(), v[0].data(), nb * per_block * kLanes);
    } else {
      for (int b = 0; b < nb; ++b) {
        double* first = v[static_cast<std::size_t>(b) * per_block].data();
        sigmoid_libm(first, first, per_block * kLanes, lanes_of(b, active));
      }
    }
  }

  // The network's outputs (`out`) of blocks 0 .. nb - 1, one stage at a time over all of them:
  // the hidden sums (each in input order), the logistic function of every hidden unit, the
  // output sums, their logistic function. A block alone is a chain of dependent steps; the
  // blocks are independent, so each stage is a stream of independent SIMD work.
  template <MathMode kMath>
  void network(int nb, int active) {
    const std::size_t n_ih = static_cast<std::size_t>(inputs) * hidden;
    const std::size_t n_ho = static_cast<std::size_t>(hidden) * NetworkShape::kOutputs;
    for (int b = 0; b < nb; ++b) {
      const Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
      const double* wi = w_ih[b * n_ih].data();
      double* a = act[static_cast<std::size_t>(b) * hidden].data();
      int h = 0;
      for (; h + 7 <= hidden; h += 7) hidden_sums<kMath, 7>(lane_in, wi, a, h);
      for (; h + 4 <= hidden; h += 4) hidden_sums<kMath, 4>(lane_in, wi, a, h);
      for (; h < hidden; ++h) hidden_sums<kMath, 1>(lane_in, wi, a, h);
    }
    logistic<kMath>(act.data(), hidden, nb, active);
    for (int b = 0; b < nb; ++b) {
      const Lane* a = &act[static_cast<std::size_t>(b) * hidden];
      const Lane* wo = &w_ho[b * n_ho];  // [hidden][output]
      Vec o0 = vec(wo[0]) * vec(a[0]), o1 = vec(wo[1]) * vec(a[0]);
      for (int h = 1; h < hidden; ++h) {
        const Vec ah = vec(a[h]);
        if constexpr (kMath == MathMode::vector) {
          o0 = mul_add(vec(wo[2 * h]), ah, o0);
          o1 = mul_add(vec(wo[2 * h + 1]), ah, o1);
        } else {
          o0 += vec(wo[2 * h]) * ah;
          o1 += vec(wo[2 * h + 1]) * ah;
        }
      }
      store(out[2 * static_cast<std::size_t>(b)], o0);
      store(out[2 * static_cast<std::size_t>(b) + 1], o1);
    }
    logistic<kMath>(out.data(), NetworkShape::kOutputs, nb, active);
  }

  // One move of every active lane: the network, then delay lines, kinematics, sensors and the
  // repeat test, each stage over all blocks (see network()).
  void step_blocks(int active) {
    const int nb = (active + kLanes - 1) / kLanes;
    const std::size_t n_in = static_cast<std::size_t>(nb) * inputs;
    std::copy_n(in.begin(), n_in, prev_in.begin());
    if (skip_repeats && snap_age == kCycleWindow) {
      std::copy_n(in.begin(), n_in, snap_in.begin());
      for (int b = 0; b < nb; ++b) {
        Lane* pose = &snap_pose[static_cast<std::size_t>(b) * 4];
        pose[0] = x[b];
        pose[1] = y[b];
        pose[2] = heading[b];
        pose[3] = charged[b];
        snap_spin[b] = snap_flag[b] = Lane::Ones();
      }
      snap_age = 0;
    }
    ++snap_age;
    if (config.numerics.math == MathMode::vector)
      network<MathMode::vector>(nb, active);
    else
      network<MathMode::libm>(nb, active);
    for (int b = 0; b < nb; ++b) kinematics(b, lanes_of(b, active));
    for (int b = 0; b < nb; ++b) sense(b, lanes_of(b, active));
    const bool before_clamp = config.world.coverage_point == CoveragePoint::before_clamp;
    for (int b = 0; b < nb; ++b) {
      if (noisy)
        apply_sensor_noise(b);
      else if (skip_repeats)
        detect_repeats(b);
      // Cell ranges only where the task marks cells (a charge phase marks none).
      const std::uint8_t* marks = &quiet_marks[static_cast<std::size_t>(b) * kLanes];
      if (std::any_of(marks, marks + lanes_of(b, active), [](std::uint8_t m) { return m != 0; }))
        cells.prepare(b, (before_clamp ? mark_x : x)[b].data(),
                      (before_clamp ? mark_y : y)[b].data());
      busy[b] = count_quiet(b, lanes_of(b, active));
    }
  }

  // Delay lines, wheel commands, the turn and the move of block b (its outputs computed).
  void kinematics(int b, int lanes) {
    Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    const Lane& out0 = out[2 * static_cast<std::size_t>(b)];
    const Lane& out1 = out[2 * static_cast<std::size_t>(b) + 1];
    // Delay lines hold the sigmoid outputs, most recent first.
    if (config.network.delay_lines == DelayLines::text) {
      for (int d = shape.delay - 1; d >= 1; --d) {
        lane_in[kFirstDelaySlot + 2 * d] = lane_in[kFirstDelaySlot + 2 * (d - 1)];
        lane_in[kFirstDelaySlot + 2 * d + 1] = lane_in[kFirstDelaySlot + 2 * (d - 1) + 1];
      }
    } else {
      // The listing's bpann::ffd shift, index j*i instead of (i-1)*outputs + j.
      for (int i = shape.delay; i > 1; --i)
        for (int j = 0; j < NetworkShape::kOutputs; ++j)
          lane_in[kFirstDelaySlot + j * i] = lane_in[kFirstDelaySlot + j * (i - 1)];
    }
    if (shape.delay > 0) {
      lane_in[kFirstDelaySlot] = out0;
      lane_in[kFirstDelaySlot + 1] = out1;
    }

    // Kinematics (text): turn first, then move by the slower wheel when both wheels agree.
    Vec left = 2.0 * vec(out0) - 1.0;
    Vec right = 2.0 * vec(out1) - 1.0;
    if (noisy) apply_motor_noise(b, left, right);
    const Vec step = (right - left) / config.robot.wheelbase;
    store(turn[b], step);
    Lane h = heading[b] + turn[b];
    const double two_pi = 2 * config.robot.pi;
    if (config.robot.heading_wrap == HeadingWrap::wrap) {
      h = h - two_pi * (h * (1.0 / two_pi)).floor();
      const Vec hv = vec(h);
      store(h, hv >= two_pi ? hv - two_pi : hv);
    } else {
      for (int k = 0; k < kLanes; ++k) h[k] = wrap_angle(h[k]);
    }
    const Vec lower = left < right ? left : right, higher = left > right ? left : right;
    const Vec back = config.robot.reverse == ReverseRule::faster ? lower : higher;
    const Vec distance = ((left > 0.0) & (right > 0.0))   ? lower
                         : ((left < 0.0) & (right < 0.0)) ? back
                                                          : splat(0.0);
    store(dist[b], distance);
    old_heading[b] = heading[b];
    heading[b] = h;
    heading_vector(b, lanes);
    const Vec c = vec(cos_h[b]), s = vec(sin_h[b]);
    const Vec px = vec(x[b]), py = vec(y[b]);
    const WorldConfig& w = config.world;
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

  // Which lanes of a block will repeat their last move exactly, as long as the fitness task
  // does not change the battery input (checked by the caller). Equal inputs give equal outputs,
  // so the robot makes the same wheel commands again. A lane is at a fixed point when its pose
  // did not change (a wall or obstacle stopped it, or it neither moves nor turns): every later
  // step is the same. A lane spins in free space when it turns in place (distance 0) farther
  // than a whisker's reach from every wall and obstacle: only its heading changes, and no
  // whisker can touch whatever the heading.
  void detect_repeats(int b) {
    const Lane* now = &in[static_cast<std::size_t>(b) * inputs];
    const Lane* before = &prev_in[static_cast<std::size_t>(b) * inputs];
    std::uint8_t* out_repeat = &repeat[static_cast<std::size_t>(b) * kLanes];
    // A fixed point, a spin and a spin cycle do not move: most blocks have no such lane.
    Mask still = (vec(now[kDx]) == 0.0) & (vec(now[kDy]) == 0.0);
    Mask fixed{}, spin{};
    if (any(still)) {
      for (int i = kDx; i < inputs; ++i) still &= same_bits(vec(now[i]), vec(before[i]));
      fixed = same_bits(vec(heading[b]), vec(old_heading[b]));
      const Vec px = vec(x[b]), py = vec(y[b]);
      const double reach = whisker_reach;
      const double width = config.world.width, height = config.world.height;
      Mask free = (px - reach >= 0.0) & (px + reach <= width) & (py - reach >= 0.0) &
                  (py + reach <= height);
      for (const Rect& o : config.world.obstacles) {
        const double x0 = o.x0 - reach, x1 = o.x1 + reach, y0 = o.y0 - reach, y1 = o.y1 + reach;
        free &= (px < x0) | (px > x1) | (py < y0) | (py > y1);
      }
      spin = free & (vec(dist[b]) == 0.0);
    }

    // Cycles: the state after this move against the snapshot taken snap_age moves ago. The
    // battery input compared is the one of this move; after_move checks that the task keeps it.
    const Lane* snap = &snap_in[static_cast<std::size_t>(b) * inputs];
    const Lane* pose = &snap_pose[static_cast<std::size_t>(b) * 4];
    snap_turns[static_cast<std::size_t>(b) * kCycleWindow + snap_age - 1] = turn[b];
    const Mask spin_since = (vec(snap_spin[b]) != 0.0) & spin;
    const Mask flag_since = (vec(snap_flag[b]) != 0.0) & same_bits(vec(charged[b]), vec(pose[3]));
    store(snap_spin[b], spin_since ? splat(1.0) : splat(0.0));
    store(snap_flag[b], flag_since ? splat(1.0) : splat(0.0));
    Mask back =
        flag_since & same_bits(vec(x[b]), vec(pose[0])) & same_bits(vec(y[b]), vec(pose[1]));
    if (!any(still) && !any(back)) {  // the usual case: every lane is on its way
      std::fill_n(out_repeat, kLanes, kChanging);
      return;
    }
    for (int i = 0; i < inputs; ++i) back &= same_bits(vec(now[i]), vec(snap[i]));
    const Mask cycle = back & same_bits(vec(heading[b]), vec(pose[2]));
    const Mask spin_cycle = back & spin_since;
    const Mask code = (still & fixed)  ? Mask{} + std::int64_t{kFixedPoint}
                      : (still & spin) ? Mask{} + std::int64_t{kSpinInFreeSpace}
                      : cycle          ? Mask{} + std::int64_t{kCycle}
                      : spin_cycle     ? Mask{} + std::int64_t{kSpinCycle}
                                       : Mask{} + std::int64_t{kChanging};
    for (int k = 0; k < kLanes; ++k) out_repeat[k] = static_cast<std::uint8_t>(code[k]);
  }

  // The heading after `moves` more turns of the lane's last turn, by the kernel's own rule.
  double advance_heading(double h, double step, int moves) const {
    const double two_pi = 2 * config.robot.pi;
    if (config.robot.heading_wrap == HeadingWrap::wrap) {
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

  // The noise of the lane's current step, or null (no table, or a finished lane's stale copy).
  const NoiseTable* noise_of(int slot, int& t) const {
    const NoiseTable* table = noise[slot];
    if (!table || table->length() == 0) return nullptr;
    t = std::min(tick[slot], table->length() - 1);
    return table;
  }

  void apply_motor_noise(int b, Vec& left, Vec& right) const {
    for (int k = 0; k < kLanes; ++k) {
      int t = 0;
      const NoiseTable* table = noise_of(b * kLanes + k, t);
      if (!table) continue;
      left[k] = std::clamp(left[k] + table->motor_left[t], -1.0, 1.0);
      right[k] = std::clamp(right[k] + table->motor_right[t], -1.0, 1.0);
    }
  }

  // dx, dy noise and whisker flips act on what the network sees, not on the robot.
  void apply_sensor_noise(int b) {
    Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    for (int k = 0; k < kLanes; ++k) {
      int t = 0;
      const NoiseTable* table = noise_of(b * kLanes + k, t);
      if (!table) continue;
      lane_in[kDx][k] += table->dx[t];
      lane_in[kDy][k] += table->dy[t];
      if (table->flip_left[t]) lane_in[kLeftWhisker][k] = -lane_in[kLeftWhisker][k];
      if (table->flip_right[t]) lane_in[kRightWhisker][k] = -lane_in[kRightWhisker][k];
    }
  }

  // The fitness task's bookkeeping after a move; returns true when the evaluation is over.
  // Exact repeats of the move that the task would only count are skipped at once.
  template <class Task, class Cells>
  bool after_move(Task& task, int slot, Cells& cell_map) {
    const int b = slot / kLanes, k = slot % kLanes;
    MoveInfo move;
    move.x = x[b][k];
    move.y = y[b][k];
    const bool before_clamp = config.world.coverage_point == CoveragePoint::before_clamp;
    move.mark_x = before_clamp ? mark_x[b][k] : move.x;
    move.mark_y = before_clamp ? mark_y[b][k] : move.y;
    const Lane* lane_in = &in[static_cast<std::size_t>(b) * inputs];
    move.dx = lane_in[kDx][k];
    move.dy = lane_in[kDy][k];
    if (noise[slot]) {  // the task sees the true move, not the noisy input
      int t = 0;
      if (const NoiseTable* table = noise_of(slot, t)) {
        move.dx -= table->dx[t];
        move.dy -= table->dy[t];
      }
    }
    move.charged = charged[b][k] > 0;
    ++tick[slot];
    if (quiet_made[slot] > 0) {
      task.skip_moves(slot, quiet_made[slot]);
      quiet_made[slot] = 0;
    }
    quiet_left[slot] = 0;
    const bool done = task.after_move(slot, move, cell_map);
    quiet_marks[slot] = task.marks_cells(slot);
    const double battery = task.battery_input(slot);
    in[static_cast<std::size_t>(b) * inputs + kBattery][k] = battery;
    if (done) return true;
    const int moves = task.idle_moves(slot, move.charged);
    if (moves == 0) return false;
    if (repeat[slot] != kChanging &&
        battery == prev_in[static_cast<std::size_t>(b) * inputs + kBattery][k]) {
      // A repeat goes on until the phase's last move; a cycle for as many whole cycles as fit
      // before it, which bring the lane back to this very state (its heading turned on).
      const int period = repeat[slot] >= kCycle ? snap_age : 1;
      const int skipped = moves / period * period;
      if (skipped > 0) {
        if (repeat[slot] == kSpinInFreeSpace)
          heading[b][k] = advance_heading(heading[b][k], turn[b][k], skipped);
        if (repeat[slot] == kSpinCycle) {
          const Lane* turns = &snap_turns[static_cast<std::size_t>(b) * kCycleWindow];
          double h = heading[b][k];
          for (int m = 0; m < skipped; m += period)
            for (int j = 0; j < period; ++j) h = advance_heading(h, turns[j][k], 1);
          heading[b][k] = h;
        }
        tick[slot] += skipped;
        task.skip_moves(slot, skipped);
        return false;
      }
    }
    if (quiet_moves) {
      quiet_left[slot] = moves;
      quiet_charged[slot] = move.charged;
    }
    return false;
  }

  // A quiet move leaves the task's state unchanged but for its step count (idle_moves): it
  // marks no new cell (or the task marks none now: marks_cells), keeps the charger flag, and
  // the task allows more of them. The kernel
  // only counts it and hands the count over before the task's next move (skip_moves). Exact
  // repeats go the task's way, which skips them all at once. Counts block b's quiet moves and
  // returns a bit for each of its `lanes` lanes whose move the task must see.
  unsigned count_quiet(int b, int lanes) {
    const std::size_t first = static_cast<std::size_t>(b) * kLanes;
    int* left = &quiet_left[first];
    int* made = &quiet_made[first];
    int* moves = &tick[first];
    const std::uint8_t* repeats = &repeat[first];
    const std::uint8_t* flag_then = &quiet_charged[first];
    const std::uint8_t* marks = &quiet_marks[first];
    const double* flag = charged[b].data();
    const int* c0 = &cells.col0[first];
    const int* c1 = &cells.col1[first];
    const int* r0 = &cells.row0[first];
    const int* r1 = &cells.row1[first];
    const std::uint64_t* visited = cells.bits(static_cast<int>(first));
    const int words = cells.words_per_lane, columns = cells.columns;
    unsigned seen = 0;
    for (int k = 0; k < lanes; ++k) {
      // The range has one cell, or two or four on a border: its corners are all its cells.
      const std::uint64_t* lane_bits = visited + k * words;
      const auto marked = [&](int r, int c) -> unsigned {  // 0 or 1
        const int index = r * columns + c;
        return lane_bits[index >> 6] >> (index & 63) & 1;
      };
      const unsigned all_marked =
          marked(r0[k], c0[k]) & marked(r0[k], c1[k]) & marked(r1[k], c0[k]) & marked(r1[k], c1[k]);
      const bool quiet = (left[k] > 0) & (repeats[k] == kChanging) &
                         ((flag[k] > 0) == (flag_then[k] != 0)) & ((marks[k] == 0) | all_marked);
      left[k] -= quiet;
      made[k] += quiet;
      moves[k] += quiet;
      seen |= unsigned{!quiet} << k;
    }
    return seen;
  }

  // Moves slot `from` into slot `to` (both state and weights).
  void move_slot(int from, int to) {
    const int bf = from / kLanes, kf = from % kLanes, bt = to / kLanes, kt = to % kLanes;
    const auto copy_lanes = [&](std::vector<Lane>& v, int per_block) {
      for (int j = 0; j < per_block; ++j)
        v[static_cast<std::size_t>(bt) * per_block + j][kt] =
            v[static_cast<std::size_t>(bf) * per_block + j][kf];
    };
    copy_lanes(in, inputs);
    copy_lanes(prev_in, inputs);
    copy_lanes(w_ih, inputs * hidden);
    copy_lanes(w_ho, hidden * NetworkShape::kOutputs);
    copy_lanes(snap_in, inputs);
    copy_lanes(snap_pose, 4);
    copy_lanes(snap_spin, 1);
    copy_lanes(snap_flag, 1);
    copy_lanes(snap_turns, kCycleWindow);
    for (auto* v : {&x, &y, &heading, &cos_h, &sin_h, &charged, &mark_x, &mark_y, &turn})
      (*v)[bt][kt] = (*v)[bf][kf];
    particle[to] = particle[from];
    noise[to] = noise[from];
    tick[to] = tick[from];
    repeat[to] = repeat[from];
    quiet_left[to] = quiet_left[from];
    quiet_made[to] = quiet_made[from];
    quiet_charged[to] = quiet_charged[from];
    quiet_marks[to] = quiet_marks[from];
    std::visit([&](auto& t) { t.move_slot(from, to); }, task);
    cells.move_slot(from, to);
  }

  void capture_end(int slot) {
    const int b = slot / kLanes, k = slot % kLanes, p = particle[slot];
    for (int i = 0; i < inputs; ++i)
      end_inputs[static_cast<std::size_t>(p) * inputs + i] =
          in[static_cast<std::size_t>(b) * inputs + i][k];
    end_heading[p] = heading[b][k];
    end_charged[p] = charged[b][k];
  }

  // The listing's evaluation order (fitness.state = carried, network.buffer = persistent):
  // `chains` swarms of equal size side by side; within a chain, particle p starts from the
  // state particle p - 1 ended in (the last particle hands over to the next call), so the
  // chains step in lockstep, one particle index at a time. Persistent buffers belong to rows.
  int chains = 1;
  std::vector<double> carry_inputs, carry_heading, carry_charged;
  std::vector<char> carry_valid;
  std::vector<double> buffers;

  void run_stateful(std::span<const double> positions, std::span<EpisodeResult> results) {
    const int count = static_cast<int>(results.size());
    const bool carried = config.fitness.state == EvaluationState::carried;
    const bool persistent = config.network.buffer == RecurrentBuffer::persistent;
    if (count % chains != 0)
      throw std::invalid_argument("Evaluator: rows are not a whole number of chains");
    const int per_chain = count / chains;
    const std::size_t dim = static_cast<std::size_t>(shape.weight_count());
    const int slots = shape.delay * NetworkShape::kOutputs;
    if (buffers.size() != static_cast<std::size_t>(count) * slots)
      buffers.assign(static_cast<std::size_t>(count) * slots, 0.0);
    if (carry_valid.size() != static_cast<std::size_t>(chains)) {
      carry_valid.assign(chains, 0);
      carry_inputs.assign(static_cast<std::size_t>(chains) * kFirstDelaySlot, 0.0);
      carry_heading.assign(chains, config.world.start.heading);
      carry_charged.assign(chains, 0.0);
    }
    const int rounds = carried ? per_chain : 1;
    const int width = carried ? chains : count;
    std::vector<double> subset(static_cast<std::size_t>(width) * dim);
    std::vector<EpisodeResult> out(width);
    std::vector<EpisodeSetup> setups(width);
    std::vector<int> rows(width);
    for (int round = 0; round < rounds; ++round) {
      for (int j = 0; j < width; ++j) {
        const int row = carried ? j * per_chain + round : j;
        rows[j] = row;
        std::copy_n(positions.begin() + static_cast<std::ptrdiff_t>(row * dim), dim,
                    subset.begin() + static_cast<std::ptrdiff_t>(j * dim));
        EpisodeSetup& setup = setups[j];
        setup = EpisodeSetup{config.world.start, nullptr};
        // data() + offset, not &buffers[i]: feed-forward rows have no slots and buffers is empty.
        if (persistent) setup.buffer = buffers.data() + static_cast<std::size_t>(row) * slots;
        if (carried && carry_valid[j]) {
          setup.start.heading = carry_heading[j];
          setup.carried_inputs = &carry_inputs[static_cast<std::size_t>(j) * kFirstDelaySlot];
          setup.carried_charged = carry_charged[j];
        }
      }
      run<false>(subset, out, nullptr, setups);
      for (int j = 0; j < width; ++j) {
        results[rows[j]] = out[j];
        const double* end = &end_inputs[static_cast<std::size_t>(j) * inputs];
        if (persistent)
          std::copy_n(end + kFirstDelaySlot, slots,
                      buffers.data() + static_cast<std::size_t>(rows[j]) * slots);
        if (carried) {
          std::copy_n(end, kFirstDelaySlot,
                      &carry_inputs[static_cast<std::size_t>(j) * kFirstDelaySlot]);
          carry_heading[j] = end_heading[j];
          carry_charged[j] = end_charged[j];
          carry_valid[j] = 1;
        }
      }
    }
  }

  // Evaluates every row of `positions`; setups[p] gives row p's start (default: world.start).
  template <bool kRecord>
  void run(std::span<const double> positions, std::span<EpisodeResult> results,
           const Recording* record, std::span<const EpisodeSetup> setups = {}) {
    std::visit([&](auto& t) { run_task<kRecord>(t, positions, results, record, setups); }, task);
  }

  // The lane loop, compiled for each task type.
  template <bool kRecord, class Task>
  void run_task(Task& task, std::span<const double> positions, std::span<EpisodeResult> results,
                const Recording* record, std::span<const EpisodeSetup> setups) {
    const int count = static_cast<int>(results.size());
    const std::size_t dim = static_cast<std::size_t>(shape.weight_count());
    if (positions.size() != count * dim)
      throw std::invalid_argument("Evaluator: positions size does not match");
    reserve(count);
    const EpisodeSetup plain{config.world.start, nullptr};
    noisy = false;
    for (int p = 0; p < count; ++p) {
      const EpisodeSetup& setup = setups.empty() ? plain : setups[p];
      noisy = noisy || setup.noise != nullptr;
      load(p, p, positions.subspan(p * dim, dim), setup);
    }
    // A recorded path has one point per move, so it takes every move; with noise no two moves
    // are the same.
    skip_repeats = !kRecord && !noisy;
    quiet_moves = !kRecord;
    for (int b = 0; b < blocks; ++b) initial_sensors(b);
    for (int p = 0; p < count && !setups.empty(); ++p) {
      if (!setups[p].carried_inputs) continue;
      Lane* lane_in = &in[static_cast<std::size_t>(p / kLanes) * inputs];
      for (int i = kDx; i <= kIr; ++i) lane_in[i][p % kLanes] = setups[p].carried_inputs[i];
      charged[p / kLanes][p % kLanes] = setups[p].carried_charged;
    }
    end_inputs.resize(static_cast<std::size_t>(count) * inputs);
    end_heading.resize(count);
    end_charged.resize(count);
    int active = count;
    while (active > 0) {
      step_blocks(active);
      // The task sees the other moves, from the last slot down: a finished slot takes the last
      // active one, which has made its move already.
      for (int b = (active - 1) / kLanes; b >= 0; --b)
        for (unsigned lanes = busy[b]; lanes != 0;) {
          const int k = std::bit_width(lanes) - 1;
          lanes &= ~(1u << k);
          const int slot = b * kLanes + k;
          bool done;
          if constexpr (kRecord) {
            // One evaluation (slot 0): its move `step` and the cells this move marked, as the
            // simulator's own bitmap marked them.
            const int step = tick[0];
            RecordingCells recording{cells, record->cells};
            const std::size_t marked = record->cells ? record->cells->size() : 0;
            done = after_move(task, slot, recording);
            const Phase phase = task.phase(0);
            if (record->path) record->path->push_back({x[0][0], y[0][0], phase});
            if (record->cells)
              for (std::size_t i = marked; i < record->cells->size(); ++i)
                (*record->cells)[i].step = step, (*record->cells)[i].phase = phase;
          } else {
            done = after_move(task, slot, cells);
          }
          if (!done) continue;
          results[particle[slot]] = task.result(slot);
          capture_end(slot);
          --active;
          if (slot != active) move_slot(active, slot);
        }
    }
  }
};

}  // namespace detail

Evaluator::Evaluator(const ModelConfig& config)
    : shape_(NetworkShape::from(config.network)),
      state_(std::make_unique<detail::KernelState>(config)) {}
Evaluator::~Evaluator() = default;
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;

void Evaluator::evaluate(std::span<const double> positions, std::span<EpisodeResult> results,
                         std::span<const std::uint64_t> episode_keys) {
  const bool stateful = state_->config.fitness.state == EvaluationState::carried ||
                        state_->config.network.buffer == RecurrentBuffer::persistent;
  if (stateful && !state_->robust.has_value())
    state_->run_stateful(positions, results);
  else if (!state_->robust.has_value())
    state_->run<false>(positions, results, nullptr);
  else
    state_->run_robust<false>(positions, results, nullptr, episode_keys);
}

void Evaluator::set_chains(int chains) {
  if (chains < 1) throw std::invalid_argument("Evaluator::set_chains: need at least 1");
  state_->chains = chains;
  state_->carry_valid.clear();
}

SensorReading sense_at(const ModelConfig& config, const Pose& pose) {
  detail::KernelState state(config);
  state.reserve(1);
  state.load(0, 0, std::vector<double>(state.shape.weight_count(), 0.0), {pose, nullptr});
  state.x[0][0] = pose.x;
  state.y[0][0] = pose.y;
  state.heading[0][0] = pose.heading;
  state.initial_sensors(0);
  const auto* in = &state.in[0];
  return {in[detail::kLeftWhisker][0], in[detail::kRightWhisker][0], in[detail::kIr][0]};
}

EpisodeResult Evaluator::evaluate_one(std::span<const double> weights, std::vector<PathPoint>* path,
                                      std::uint64_t episode_key, std::vector<CellMark>* cells) {
  EpisodeResult result;
  const std::span<EpisodeResult> one(&result, 1);
  const detail::Recording record{path, cells};
  const bool recording = path || cells;
  if (state_->robust.has_value()) {
    const std::uint64_t keys[1] = {episode_key};
    if (recording)
      state_->run_robust<true>(weights, one, &record, keys);
    else
      state_->run_robust<false>(weights, one, nullptr, keys);
  } else if (recording) {
    state_->run<true>(weights, one, &record);
  } else {
    state_->run<false>(weights, one, nullptr);
  }
  return result;
}

}  // namespace mightysim
