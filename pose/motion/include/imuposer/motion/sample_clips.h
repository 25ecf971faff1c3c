// The real motion-capture sample clips (samples/mocap/*.npz: AMASS schema, float32, 60 Hz; HDM05 and
// CMU clips of people never trained on — samples/README.md), compiled in so that `demo` needs no asset
// path at run time.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/motion/motion.h"

namespace imuposer {

// {(file stem, npz bytes)}, sorted by name.
const std::vector<std::pair<std::string, std::span<const std::uint8_t>>>& sample_clip_files();
// Each clip read as a motion, in that order. InputError naming the clip if one is damaged.
std::vector<std::pair<std::string, Motion>> sample_clips();

}  // namespace imuposer
