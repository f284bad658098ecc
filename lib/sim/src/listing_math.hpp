#pragma once
// The listing profile's math (numerics.math = libm, private to lib/sim): the C library's exp,
// sin and cos, lane by lane, as the listing computes them. libm is paid per lane, not per
// vector, so only the lanes in use are computed. Its evaluation order is listing_order.hpp.
#include <cmath>

#include "lanes.hpp"

namespace mightysim::detail {

// The logistic function with libm's exp, as the listing: only the first `lanes` lanes of each
// block of kLanes values are computed, since libm is paid per lane, not per vector; the rest of
// a part-filled block is stale.
inline void sigmoid_libm(const double* in, double* result, int count, int lanes) {
  for (int base = 0; base < count; base += kLanes) {
    for (int k = 0; k < lanes; ++k) result[base + k] = 1.0 / (1.0 + std::exp(-in[base + k]));
    for (int k = lanes; k < kLanes; ++k) result[base + k] = 0.5;
  }
}

// cos and sin of the first `lanes` lanes of x with libm; the other lanes keep what they held.
inline void sincos_libm(const Lane& x, Lane& sin_out, Lane& cos_out, int lanes) {
  for (int k = 0; k < lanes; ++k) {
    cos_out[k] = std::cos(x[k]);
    sin_out[k] = std::sin(x[k]);
  }
}

}  // namespace mightysim::detail
