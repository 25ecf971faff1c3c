// libFuzzer target: arbitrary bytes as a Python pickle or torch.save zip, read as the official SMPL .pkl would be (the
// root dict's arrays, then a body model). Every input must either load or throw InputError; a crash,
// leak, sanitizer report, timeout or any other exception is a bug. Seeds: tests/core/write_test_pickles.py.
#include <cstddef>
#include <cstdint>
#include <span>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/pickle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const imuposer::Pickle p(std::span<const std::uint8_t>(data, size), "fuzz.pkl");
    imuposer::body_model_from_npz(p.arrays(), "fuzz.pkl");
  } catch (const imuposer::InputError&) {
  }
  return 0;
}
