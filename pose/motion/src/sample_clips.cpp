#include "imuposer/motion/sample_clips.h"

namespace imuposer {

std::vector<std::pair<std::string, Motion>> sample_clips() {
  std::vector<std::pair<std::string, Motion>> clips;
  for (const auto& [name, bytes] : sample_clip_files()) {
    const std::string what = "samples/mocap/" + name + ".npz";
    clips.emplace_back(name, amass_motion_from_archive(read_npz_bytes(bytes, what), what));
  }
  return clips;
}

}  // namespace imuposer
