// The lockstep kernel's lane loop. One robot step depends on the previous one, so a single
// robot is latency-bound; the particles of a generation are independent chains, so the kernel
// steps kLanes of them at once in SIMD lanes (stored as Eigen fixed-size arrays, weights
// [input][hidden][lane]; computed as vectors, lanes.hpp), and each stage of a step runs over all
// blocks before the next (step_blocks). Every operation is element-wise, so a lane's arithmetic
// does not depend on the lane it sits in or on its neighbours: a network evaluated alone gives
// bit-identical results to the same network in a batch. Finished lanes are compacted away so
// that the remaining ones fill as few blocks as possible. Moves that cannot change a result are
// not made one by one: quiet moves are only counted (count_quiet), exact repeats and cycles are
// skipped at once (repeats.hpp, after_move).
#include "kernel.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <variant>

namespace mightysim::detail {

namespace {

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

}  // namespace

Kernel::Kernel(const ModelConfig& model, FitnessPlan plan)
    : config_(model), net_(model), robot_(model), cells_(model.world), task_(std::move(plan.task)) {
  max_moves_ = std::visit([](const auto& t) { return t.max_moves(); }, task_);
}

void Kernel::reserve(int count) {
  blocks_ = (count + kLanes - 1) / kLanes;
  net_.reserve(blocks_);
  robot_.reserve(blocks_);
  repeats_.reserve(blocks_, net_.inputs);
  const std::size_t slots = static_cast<std::size_t>(blocks_) * kLanes;
  particle_.assign(slots, -1);
  noise_.assign(slots, nullptr);
  tick_.assign(slots, 0);
  quiet_left_.assign(slots, 0);
  quiet_made_.assign(slots, 0);
  quiet_charged_.assign(slots, 0);
  quiet_marks_.assign(slots, 1);
  busy_.assign(blocks_, 0);
  cells_.resize(slots);
  std::visit([&](auto& t) { t.resize(static_cast<int>(slots)); }, task_);
}

// Loads a network into a slot and resets everything an evaluation starts from.
void Kernel::load(int slot, int which, std::span<const double> weights, const EpisodeSetup& setup) {
  const int b = slot / kLanes, k = slot % kLanes;
  net_.load(slot, weights, setup.buffer);
  robot_.place(slot, setup.start);
  particle_[slot] = which;
  noise_[slot] = setup.noise;
  tick_[slot] = 0;
  repeats_.start(slot);
  quiet_left_[slot] = quiet_made_[slot] = 0;
  quiet_marks_[slot] = 1;
  Lane* lane_in = net_.inputs_of(b);
  std::visit(
      [&](auto& t) {
        t.start(slot);
        lane_in[kBattery][k] = t.battery_input(slot);
      },
      task_);
  cells_.clear(slot);
}

// One move of every active lane: the network, then delay lines, kinematics, sensors and the
// repeat test, each stage over all blocks (see NetworkLanes::forward).
void Kernel::step_blocks(int active) {
  const int nb = (active + kLanes - 1) / kLanes;
  std::copy_n(net_.in.begin(), static_cast<std::size_t>(nb) * net_.inputs, net_.prev_in.begin());
  if (skip_repeats_) repeats_.before_step(nb, net_, robot_);
  net_.forward(nb, active);
  for (int b = 0; b < nb; ++b) {
    net_.push_delays(b);
    Vec left, right;
    Robot::wheel_commands(net_.output(b, 0), net_.output(b, 1), left, right);
    const std::size_t first = static_cast<std::size_t>(b) * kLanes;
    if (noisy_) apply_motor_noise(&noise_[first], &tick_[first], left, right);
    robot_.move(b, NetworkLanes::lanes_of(b, active), left, right, net_.inputs_of(b));
  }
  for (int b = 0; b < nb; ++b)
    robot_.sense(b, NetworkLanes::lanes_of(b, active), net_.inputs_of(b));
  const bool before_clamp = config_.world.coverage_point == CoveragePoint::before_clamp;
  for (int b = 0; b < nb; ++b) {
    const std::size_t first = static_cast<std::size_t>(b) * kLanes;
    const int lanes = NetworkLanes::lanes_of(b, active);
    if (noisy_)
      apply_sensor_noise(&noise_[first], &tick_[first], net_.inputs_of(b));
    else if (skip_repeats_)
      repeats_.detect(b, net_, robot_);
    // Cell ranges only where the task marks cells (a charge phase marks none).
    const std::uint8_t* marks = &quiet_marks_[first];
    if (std::any_of(marks, marks + lanes, [](std::uint8_t m) { return m != 0; }))
      cells_.prepare(b, (before_clamp ? robot_.mark_x : robot_.x)[b].data(),
                     (before_clamp ? robot_.mark_y : robot_.y)[b].data());
    busy_[b] = count_quiet(b, lanes);
  }
}

// The fitness task's bookkeeping after a move; returns true when the evaluation is over.
// Exact repeats of the move that the task would only count are skipped at once.
template <class Task, class Cells>
bool Kernel::after_move(Task& task, int slot, Cells& cell_map) {
  const int b = slot / kLanes, k = slot % kLanes;
  MoveInfo move;
  move.x = robot_.x[b][k];
  move.y = robot_.y[b][k];
  const bool before_clamp = config_.world.coverage_point == CoveragePoint::before_clamp;
  move.mark_x = before_clamp ? robot_.mark_x[b][k] : move.x;
  move.mark_y = before_clamp ? robot_.mark_y[b][k] : move.y;
  Lane* lane_in = net_.inputs_of(b);
  move.dx = lane_in[kDx][k];
  move.dy = lane_in[kDy][k];
  if (noise_[slot]) remove_displacement_noise(noise_[slot], tick_[slot], move.dx, move.dy);
  move.charged = robot_.charged[b][k] > 0;
  ++tick_[slot];
  if (quiet_made_[slot] > 0) {
    task.skip_moves(slot, quiet_made_[slot]);
    quiet_made_[slot] = 0;
  }
  quiet_left_[slot] = 0;
  const bool done = task.after_move(slot, move, cell_map);
  quiet_marks_[slot] = task.marks_cells(slot);
  const double battery = task.battery_input(slot);
  lane_in[kBattery][k] = battery;
  if (done) return true;
  const int moves = task.idle_moves(slot, move.charged);
  if (moves == 0) return false;
  if (battery == net_.previous_inputs_of(b)[kBattery][k]) {
    // A repeat goes on until the phase's last move, a cycle for as many whole cycles as fit.
    if (const int skipped = repeats_.repeatable(slot, moves); skipped > 0) {
      repeats_.skip(slot, skipped, robot_);
      tick_[slot] += skipped;
      task.skip_moves(slot, skipped);
      return false;
    }
  }
  if (quiet_moves_) {
    quiet_left_[slot] = moves;
    quiet_charged_[slot] = move.charged;
  }
  return false;
}

// A quiet move leaves the task's state unchanged but for its step count (idle_moves): it
// marks no new cell (or the task marks none now: marks_cells), keeps the charger flag, and
// the task allows more of them. The kernel only counts it and hands the count over before the
// task's next move (skip_moves). Exact repeats go the task's way, which skips them all at
// once. Counts block b's quiet moves and returns a bit for each of its `lanes` lanes whose move
// the task must see.
unsigned Kernel::count_quiet(int b, int lanes) {
  const std::size_t first = static_cast<std::size_t>(b) * kLanes;
  int* left = &quiet_left_[first];
  int* made = &quiet_made_[first];
  int* moves = &tick_[first];
  const std::uint8_t* repeats = &repeats_.repeat[first];
  const std::uint8_t* flag_then = &quiet_charged_[first];
  const std::uint8_t* marks = &quiet_marks_[first];
  const double* flag = robot_.charged[b].data();
  const int* c0 = &cells_.col0[first];
  const int* c1 = &cells_.col1[first];
  const int* r0 = &cells_.row0[first];
  const int* r1 = &cells_.row1[first];
  const std::uint64_t* visited = cells_.bits(static_cast<int>(first));
  const int words = cells_.words_per_lane, columns = cells_.columns;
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
void Kernel::move_slot(int from, int to) {
  net_.move_slot(from, to);
  robot_.move_slot(from, to);
  repeats_.move_slot(from, to);
  particle_[to] = particle_[from];
  noise_[to] = noise_[from];
  tick_[to] = tick_[from];
  quiet_left_[to] = quiet_left_[from];
  quiet_made_[to] = quiet_made_[from];
  quiet_charged_[to] = quiet_charged_[from];
  quiet_marks_[to] = quiet_marks_[from];
  std::visit([&](auto& t) { t.move_slot(from, to); }, task_);
  cells_.move_slot(from, to);
}

void Kernel::capture_end(int slot) {
  const int b = slot / kLanes, k = slot % kLanes, p = particle_[slot];
  const Lane* lane_in = net_.inputs_of(b);
  for (int i = 0; i < net_.inputs; ++i)
    end_inputs_[static_cast<std::size_t>(p) * net_.inputs + i] = lane_in[i][k];
  end_heading_[p] = robot_.heading[b][k];
  end_charged_[p] = robot_.charged[b][k];
}

void Kernel::run(std::span<const double> positions, std::span<EpisodeResult> results,
                 const Recording* record, std::span<const EpisodeSetup> setups) {
  if (record)
    run<true>(positions, results, record, setups);
  else
    run<false>(positions, results, nullptr, setups);
}

template <bool kRecord>
void Kernel::run(std::span<const double> positions, std::span<EpisodeResult> results,
                 const Recording* record, std::span<const EpisodeSetup> setups) {
  std::visit([&](auto& t) { run_task<kRecord>(t, positions, results, record, setups); }, task_);
}

// The lane loop, compiled for each task type.
template <bool kRecord, class Task>
void Kernel::run_task(Task& task, std::span<const double> positions,
                      std::span<EpisodeResult> results, const Recording* record,
                      std::span<const EpisodeSetup> setups) {
  const int count = static_cast<int>(results.size());
  const std::size_t dim = static_cast<std::size_t>(net_.shape.weight_count());
  if (positions.size() != count * dim)
    throw std::invalid_argument("Evaluator: positions size does not match");
  reserve(count);
  const EpisodeSetup plain{config_.world.start, nullptr};
  noisy_ = false;
  for (int p = 0; p < count; ++p) {
    const EpisodeSetup& setup = setups.empty() ? plain : setups[p];
    noisy_ = noisy_ || setup.noise != nullptr;
    load(p, p, positions.subspan(p * dim, dim), setup);
  }
  // A recorded path has one point per move, so it takes every move; with noise no two moves
  // are the same.
  skip_repeats_ = !kRecord && !noisy_;
  quiet_moves_ = !kRecord;
  for (int b = 0; b < blocks_; ++b) robot_.initial_sensors(b, net_.inputs_of(b));
  for (int p = 0; p < count && !setups.empty(); ++p) {
    if (!setups[p].carried_inputs) continue;
    Lane* lane_in = net_.inputs_of(p / kLanes);
    for (int i = kDx; i < kFirstDelaySlot; ++i)
      lane_in[i][p % kLanes] = setups[p].carried_inputs[i];
    robot_.charged[p / kLanes][p % kLanes] = setups[p].carried_charged;
  }
  end_inputs_.resize(static_cast<std::size_t>(count) * net_.inputs);
  end_heading_.resize(count);
  end_charged_.resize(count);
  int active = count;
  while (active > 0) {
    step_blocks(active);
    // The task sees the other moves, from the last slot down: a finished slot takes the last
    // active one, which has made its move already.
    for (int b = (active - 1) / kLanes; b >= 0; --b)
      for (unsigned lanes = busy_[b]; lanes != 0;) {
        const int k = std::bit_width(lanes) - 1;
        lanes &= ~(1u << k);
        const int slot = b * kLanes + k;
        bool done;
        if constexpr (kRecord) {
          // One evaluation (slot 0): its move `step` and the cells this move marked, as the
          // simulator's own bitmap marked them.
          const int step = tick_[0];
          RecordingCells recording{cells_, record->cells};
          const std::size_t marked = record->cells ? record->cells->size() : 0;
          done = after_move(task, slot, recording);
          const Phase phase = task.phase(0);
          if (record->path) record->path->push_back({robot_.x[0][0], robot_.y[0][0], phase});
          if (record->cells)
            for (std::size_t i = marked; i < record->cells->size(); ++i)
              (*record->cells)[i].step = step, (*record->cells)[i].phase = phase;
        } else {
          done = after_move(task, slot, cells_);
        }
        if (!done) continue;
        results[particle_[slot]] = task.result(slot);
        capture_end(slot);
        --active;
        if (slot != active) move_slot(active, slot);
      }
  }
}

}  // namespace mightysim::detail
