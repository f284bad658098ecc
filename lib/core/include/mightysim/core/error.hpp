#pragma once
#include <stdexcept>

namespace mightysim {

// Bad user input (a config, a data file, a results folder). The message names the file, the
// key or line and the value; the CLI prints it and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mightysim
