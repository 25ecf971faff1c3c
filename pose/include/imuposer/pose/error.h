// Errors a user can cause (a bad file, key, flag or value). The CLI prints what() as one line and
// exits non-zero; messages name the input (path, key, field) and what was expected.
#pragma once
#include <stdexcept>
#include <string>

namespace imuposer {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace imuposer
