#pragma once
// The listing's evaluation order (fitness.state = carried, network.buffer = persistent; private
// to lib/sim): the robot state carried from evaluation to evaluation and each row's persistent
// delay buffer (listing_order.cpp). Its math is listing_math.hpp.
#include <span>
#include <vector>

#include "mightysim/config/model.hpp"
#include "mightysim/world/episode.hpp"

namespace mightysim::detail {

class Kernel;

// `chains` swarms of equal size side by side; within a chain, particle p starts from the state
// particle p - 1 ended in (the last particle hands over to the next call), so the chains step in
// lockstep, one particle index at a time. Persistent buffers belong to rows.
class ListingOrder {
 public:
  explicit ListingOrder(const ModelConfig& model);

  // Whether the config asks for this order (else every evaluation starts clean).
  bool applies() const { return carried_ || persistent_; }
  void set_chains(int chains);
  void run(Kernel& kernel, std::span<const double> positions, std::span<EpisodeResult> results);

 private:
  bool carried_ = false, persistent_ = false;
  Pose start_;
  int chains_ = 1;
  std::vector<double> carry_inputs_, carry_heading_, carry_charged_;
  std::vector<char> carry_valid_;
  std::vector<double> buffers_;
};

}  // namespace mightysim::detail
