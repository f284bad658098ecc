// The listing's evaluation order: carried robot state and persistent buffers (listing_order.hpp).
#include "listing_order.hpp"

#include <algorithm>
#include <stdexcept>

#include "kernel.hpp"

namespace mightysim::detail {

ListingOrder::ListingOrder(const ModelConfig& model)
    : carried_(model.fitness.state == EvaluationState::carried),
      persistent_(model.network.buffer == RecurrentBuffer::persistent),
      start_(model.world.start) {}

void ListingOrder::set_chains(int chains) {
  chains_ = chains;
  carry_valid_.clear();
}

void ListingOrder::run(Kernel& kernel, std::span<const double> positions,
                       std::span<EpisodeResult> results) {
  const int count = static_cast<int>(results.size());
  if (count % chains_ != 0)
    throw std::invalid_argument("Evaluator: rows are not a whole number of chains");
  const int per_chain = count / chains_;
  const NetworkShape& shape = kernel.shape();
  const std::size_t dim = static_cast<std::size_t>(shape.weight_count());
  const int slots = shape.delay * NetworkShape::kOutputs;
  if (buffers_.size() != static_cast<std::size_t>(count) * slots)
    buffers_.assign(static_cast<std::size_t>(count) * slots, 0.0);
  if (carry_valid_.size() != static_cast<std::size_t>(chains_)) {
    carry_valid_.assign(chains_, 0);
    carry_inputs_.assign(static_cast<std::size_t>(chains_) * kFirstDelaySlot, 0.0);
    carry_heading_.assign(chains_, start_.heading);
    carry_charged_.assign(chains_, 0.0);
  }
  const int rounds = carried_ ? per_chain : 1;
  const int width = carried_ ? chains_ : count;
  std::vector<double> subset(static_cast<std::size_t>(width) * dim);
  std::vector<EpisodeResult> out(width);
  std::vector<EpisodeSetup> setups(width);
  std::vector<int> rows(width);
  for (int round = 0; round < rounds; ++round) {
    for (int j = 0; j < width; ++j) {
      const int row = carried_ ? j * per_chain + round : j;
      rows[j] = row;
      std::copy_n(positions.begin() + static_cast<std::ptrdiff_t>(row * dim), dim,
                  subset.begin() + static_cast<std::ptrdiff_t>(j * dim));
      EpisodeSetup& setup = setups[j];
      setup = EpisodeSetup{start_, nullptr};
      // data() + offset, not &buffers_[i]: feed-forward rows have no slots and buffers_ is empty.
      if (persistent_) setup.buffer = buffers_.data() + static_cast<std::size_t>(row) * slots;
      if (carried_ && carry_valid_[j]) {
        setup.start.heading = carry_heading_[j];
        setup.carried_inputs = &carry_inputs_[static_cast<std::size_t>(j) * kFirstDelaySlot];
        setup.carried_charged = carry_charged_[j];
      }
    }
    kernel.run(subset, out, nullptr, setups);
    for (int j = 0; j < width; ++j) {
      results[rows[j]] = out[j];
      const double* end = kernel.end_inputs(j);
      if (persistent_)
        std::copy_n(end + kFirstDelaySlot, slots,
                    buffers_.data() + static_cast<std::size_t>(rows[j]) * slots);
      if (carried_) {
        std::copy_n(end, kFirstDelaySlot,
                    &carry_inputs_[static_cast<std::size_t>(j) * kFirstDelaySlot]);
        carry_heading_[j] = kernel.end_heading(j);
        carry_charged_[j] = kernel.end_charged(j);
        carry_valid_[j] = 1;
      }
    }
  }
}

}  // namespace mightysim::detail
