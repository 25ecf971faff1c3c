// Embeds assets/models/imuposer_default.npz into the library (embedded_file.h).
#include "imuposer/core/embedded_file.h"
#include "imuposer/model/pose_model.h"

#ifdef IMUPOSER_DEFAULT_MODEL_PATH
IMUPOSER_EMBED_FILE_ASM(imuposer_default_model, IMUPOSER_DEFAULT_MODEL_PATH)
#endif

namespace imuposer {

std::span<const std::uint8_t> embedded_default_model_bytes() {
#ifdef IMUPOSER_DEFAULT_MODEL_PATH
  return IMUPOSER_EMBEDDED_SPAN(imuposer_default_model);
#else
  return {};
#endif
}

}  // namespace imuposer
