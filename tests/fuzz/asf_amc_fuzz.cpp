// libFuzzer target: arbitrary bytes as an ASF skeleton and an AMC motion, separated by the first NUL
// byte (no NUL: all ASF, no motion), parsed and retarget onto the default body with the CMU map.
// Every input must import or throw InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/motion/asf_amc_reader.h"
#include "imuposer/motion/retarget.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const imuposer::BodyModel body = imuposer::load_body_or_default("");
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  try {
    imuposer::SkeletonClip clip = imuposer::parse_asf(all.substr(0, nul), "fuzz.asf");
    if (nul == std::string_view::npos) return 0;
    imuposer::parse_amc(all.substr(nul + 1), "fuzz.amc", clip);
    clip.fps = 120;
    imuposer::retarget_to_smpl(clip, imuposer::shipped_retarget_map("cmu-asf"), body);
  } catch (const imuposer::InputError&) {
  }
  return 0;
}
