// Decoding a video file with libav (any container and codec libav reads): what tests and
// `imuposer report` use to check an output — frame count, size, timestamps, pixels.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "imuposer/core/image.h"

namespace imuposer {

struct VideoInfo {
  std::string codec;         // e.g. "h264"
  std::string pixel_format;  // e.g. "yuv420p"
  int width = 0, height = 0;
  int frames = 0;                    // decoded frames
  double fps = 0;                    // the stream's average frame rate
  double duration_s = 0;             // the container's duration
  std::vector<double> timestamps_s;  // presentation time of each decoded frame
  bool index_before_data = false;    // MP4: `moov` precedes `mdat` (faststart)
};

// Decodes every frame; `frame` (optional) receives each as RGB. Throws InputError naming the file
// when it cannot be opened or decoded.
VideoInfo read_video(const std::string& path, const std::function<void(const Image&)>& frame = {});

// The container's and stream's headers only, no decoding (fast): codec, size, pixel format, the
// frame count the container declares (`frames`), fps, duration, moov-before-mdat. For .mp4, first
// checks that the top-level boxes fill the file exactly. InputError naming the file otherwise; what
// `report` uses to tell a finished video from a damaged one.
VideoInfo probe_video(const std::string& path);

}  // namespace imuposer
