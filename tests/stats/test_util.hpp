#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace mightysim::stats::testing {

// |actual - expected| <= rtol * |expected| + atol.
inline ::testing::AssertionResult RelNear(double actual, double expected, double rtol = 1e-9,
                                          double atol = 0.0) {
  const double diff = std::abs(actual - expected);
  if (diff <= rtol * std::abs(expected) + atol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << ::testing::PrintToString(actual) << " expected "
         << ::testing::PrintToString(expected) << " (relative difference "
         << diff / std::max(std::abs(expected), 1e-300) << ", rtol " << rtol << ")";
}

inline ::testing::AssertionResult RelNear(const std::optional<double>& actual, double expected,
                                          double rtol = 1e-9, double atol = 0.0) {
  if (!actual) return ::testing::AssertionFailure() << "value is undefined (empty optional)";
  return RelNear(*actual, expected, rtol, atol);
}

}  // namespace mightysim::stats::testing
