// A path's extension compared case-insensitively: "clip.BVH" is a BVH file, "out.MP4" an MP4.
#pragma once
#include <cctype>
#include <filesystem>
#include <string>

namespace imuposer {

// The extension of the path's last component, with its dot, in ASCII lower case ("" when none):
// "a/b.Tar.GZ" → ".gz", "a/.hidden" → "".
inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace imuposer
