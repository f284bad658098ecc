#pragma once
// The network in lanes (private to lib/sim): each lane's weights and inputs (the input layout of
// inputs.hpp), the forward pass of all blocks stage by stage and the delay lines. Header-only,
// so that the kernel's lane loop inlines it. nn's reference forward pass gives the same bits.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "inputs.hpp"
#include "lanes.hpp"
#include "listing_math.hpp"
#include "mightysim/config/model.hpp"
#include "mightysim/nn/network.hpp"

namespace mightysim::detail {

static_assert(kFirstDelaySlot == NetworkShape::kSensors, "the input layout is NetworkShape's");

struct NetworkLanes {
  NetworkShape shape;
  int inputs = 0, hidden = 0;
  MathMode math = MathMode::vector;
  DelayLines delay_lines = DelayLines::text;

  // Slot s lives in block s / kLanes, lane s % kLanes.
  std::vector<Lane> in;       // [block][input]
  std::vector<Lane> prev_in;  // [block][input] the inputs of the last step
  std::vector<Lane> w_ih;     // [block][input][hidden]
  std::vector<Lane> w_ho;     // [block][hidden][output]
  // Scratch of one step: [block][hidden] activations, [block][output] outputs.
  std::vector<Lane> act, out;

  explicit NetworkLanes(const ModelConfig& model)
      : shape(NetworkShape::from(model.network)),
        inputs(shape.inputs()),
        hidden(shape.hidden),
        math(model.numerics.math),
        delay_lines(model.network.delay_lines) {}

  void reserve(int blocks) {
    const std::size_t nb = static_cast<std::size_t>(blocks);
    in.assign(nb * inputs, Lane::Zero());
    prev_in.assign(nb * inputs, Lane::Zero());
    w_ih.assign(nb * inputs * hidden, Lane::Zero());
    w_ho.assign(nb * hidden * NetworkShape::kOutputs, Lane::Zero());
    act.assign(nb * hidden, Lane::Zero());
    out.assign(nb * NetworkShape::kOutputs, Lane::Zero());
  }

  Lane* inputs_of(int b) { return &in[static_cast<std::size_t>(b) * inputs]; }
  const Lane* inputs_of(int b) const { return &in[static_cast<std::size_t>(b) * inputs]; }
  const Lane* previous_inputs_of(int b) const {
    return &prev_in[static_cast<std::size_t>(b) * inputs];
  }
  const Lane& output(int b, int o) const { return out[2 * static_cast<std::size_t>(b) + o]; }

  // Loads a network into a slot: its weights, its inputs at 0 (the bias at 1) and its delay
  // slots from `buffer` when given (network.buffer = persistent).
  void load(int slot, std::span<const double> weights, const double* buffer) {
    const int b = slot / kLanes, k = slot % kLanes;
    const int n_ih = inputs * hidden;
    for (int j = 0; j < n_ih; ++j) w_ih[static_cast<std::size_t>(b) * n_ih + j][k] = weights[j];
    const int n_ho = hidden * NetworkShape::kOutputs;
    for (int j = 0; j < n_ho; ++j)
      w_ho[static_cast<std::size_t>(b) * n_ho + j][k] = weights[n_ih + j];
    Lane* lane_in = inputs_of(b);
    for (int i = 0; i < inputs; ++i) lane_in[i][k] = 0;  // delay lines start at 0
    if (shape.bias) lane_in[inputs - 1][k] = 1;
    if (buffer)
      for (int d = 0; d < shape.delay * NetworkShape::kOutputs; ++d)
        lane_in[kFirstDelaySlot + d][k] = buffer[d];
  }

  // Moves slot `from` into slot `to` (inputs and weights).
  void move_slot(int from, int to) {
    move_lane(in, inputs, from, to);
    move_lane(prev_in, inputs, from, to);
    move_lane(w_ih, inputs * hidden, from, to);
    move_lane(w_ho, hidden * NetworkShape::kOutputs, from, to);
  }

  // The input sums of hidden units h .. h + kUnits - 1 of a block, each in input order, kept in
  // registers while the inputs stream past (7 units: the paper's 14 in two passes).
  template <MathMode kMath, int kUnits>
  void hidden_sums(const Lane* lane_in, const double* wi, double* a, int h) const {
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
      for (int k = 0; k < kLanes; ++k) a[(h + u) * kLanes + k] = acc[u][k];
  }

  // The lanes of block b in use when `active` slots are.
  static int lanes_of(int b, int active) { return std::min(kLanes, active - b * kLanes); }

  // The logistic function of the `per_block` lanes of each of blocks 0 .. nb - 1, in place.
  template <MathMode kMath>
  static void logistic(Lane* v, int per_block, int nb, int active) {
    if constexpr (kMath == MathMode::vector) {
      sigmoid_vector(v[0].data(), v[0].data(), nb * per_block * kLanes);
    } else {
      for (int b = 0; b < nb; ++b) {
        double* first = v[static_cast<std::size_t>(b) * per_block].data();
        sigmoid_libm(first, first, per_block * kLanes, lanes_of(b, active));
      }
    }
  }

  // The outputs (`out`) of blocks 0 .. nb - 1, one stage at a time over all of them: the
  // hidden sums (each in input order), the logistic function of every hidden unit, the output
  // sums, their logistic function. A block alone is a chain of dependent steps; the blocks are
  // independent, so each stage is a stream of independent SIMD work.
  void forward(int nb, int active) {
    if (math == MathMode::vector)
      forward<MathMode::vector>(nb, active);
    else
      forward<MathMode::libm>(nb, active);
  }
  template <MathMode kMath>
  void forward(int nb, int active) {
    const std::size_t n_ih = static_cast<std::size_t>(inputs) * hidden;
    const std::size_t n_ho = static_cast<std::size_t>(hidden) * NetworkShape::kOutputs;
    for (int b = 0; b < nb; ++b) {
      const Lane* lane_in = inputs_of(b);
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

  // The delay lines of block b take its outputs (computed), most recent first.
  void push_delays(int b) {
    Lane* lane_in = inputs_of(b);
    if (delay_lines == DelayLines::text) {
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
      lane_in[kFirstDelaySlot] = output(b, 0);
      lane_in[kFirstDelaySlot + 1] = output(b, 1);
    }
  }
};

}  // namespace mightysim::detail
