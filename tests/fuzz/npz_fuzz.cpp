// libFuzzer target: arbitrary bytes as a .npz body model. Every input must either load or throw
// InputError; a crash, leak, sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const imuposer::NpzArchive a = imuposer::read_npz_bytes(std::span<const std::uint8_t>(data, size), "fuzz.npz");
    imuposer::body_model_from_npz(a, "fuzz.npz");
  } catch (const imuposer::InputError&) {
  }
  return 0;
}
