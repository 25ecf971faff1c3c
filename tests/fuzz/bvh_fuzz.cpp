// libFuzzer target: arbitrary bytes as a BVH file, parsed and (when a shipped joint map fits)
// retargeted onto the default body. Every input must import or throw InputError; a crash, leak,
// sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/motion/bvh_reader.h"
#include "imuposer/motion/retarget.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const imuposer::BodyModel body = imuposer::load_body_or_default("");
  try {
    const imuposer::SkeletonClip clip =
        imuposer::parse_bvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
    imuposer::retarget_to_smpl(clip, imuposer::choose_retarget_map(clip, ""), body);
  } catch (const imuposer::InputError&) {
  }
  return 0;
}
