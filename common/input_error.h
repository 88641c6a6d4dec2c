// The error of bad input at the edges (a file, a flag, a config, a key):
// what() names what was wrong and where, for the user to fix it. A process
// that catches one exits with its "bad input" code.
#pragma once

#include <stdexcept>

namespace molecube {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace molecube
