// Embeds assets/bodies/default_body.npz into the library (embedded_file.h).
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/embedded_file.h"

#ifdef IMUPOSER_DEFAULT_BODY_PATH
IMUPOSER_EMBED_FILE_ASM(imuposer_default_body, IMUPOSER_DEFAULT_BODY_PATH)
#endif

namespace imuposer {

std::span<const std::uint8_t> embedded_default_body_bytes() {
#ifdef IMUPOSER_DEFAULT_BODY_PATH
  return IMUPOSER_EMBEDDED_SPAN(imuposer_default_body);
#else
  return {};
#endif
}

}  // namespace imuposer
