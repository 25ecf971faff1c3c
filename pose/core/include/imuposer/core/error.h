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

// An array whose element type the project does not read (strings, pickled objects, complex).
// Archives keep such members as placeholders, so a model file with extra string fields still loads.
class UnsupportedDtypeError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace imuposer
