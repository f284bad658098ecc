#pragma once
#include <stdexcept>

namespace mightysim::stats {

// Bad input to the statistics module (a data file, a sample too small for a test). The CLI
// prints the message and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mightysim::stats
