// Embeds assets/bodies/default_body.npz into the library, so programs need no asset path at run time.
#include <cstdint>
#include <span>

#include "imuposer/pose/body_model_io.h"

#ifdef IMUPOSER_DEFAULT_BODY_PATH
__asm__(
    ".section .rodata\n"
    ".global imuposer_default_body_begin\n"
    ".global imuposer_default_body_end\n"
    ".balign 16\n"
    "imuposer_default_body_begin:\n"
    ".incbin \"" IMUPOSER_DEFAULT_BODY_PATH "\"\n"
    "imuposer_default_body_end:\n"
    ".previous\n");
extern "C" const std::uint8_t imuposer_default_body_begin[];
extern "C" const std::uint8_t imuposer_default_body_end[];
#endif

namespace imuposer {

std::span<const std::uint8_t> embedded_default_body_bytes() {
#ifdef IMUPOSER_DEFAULT_BODY_PATH
  return {imuposer_default_body_begin, static_cast<std::size_t>(imuposer_default_body_end - imuposer_default_body_begin)};
#else
  return {};
#endif
}

}  // namespace imuposer
