// Video output: H.264 in MP4 through libav (libavcodec's libx264 + libavformat), yuv420p, for
// browsers and paper supplements; or a PNG sequence. Frames are written in order at a fixed rate:
// frame i has presentation time i / fps exactly (time base 1/fps).
//
// Odd sizes: yuv420p needs even width and height, so an odd dimension is padded by one pixel that
// repeats the last column/row (the video is then ceil-to-even of the frames' size).
// The MP4 is written with `faststart` (the index before the data, so a browser plays it while it
// loads) to a temporary name next to the output and renamed when `finish` succeeds; a writer
// destroyed without `finish` (an error, an interrupt) leaves no output and no temporary file.
#pragma once
#include <memory>
#include <string>

#include "imuposer/core/image.h"

namespace imuposer {

struct VideoOptions {
  double fps = 25.0;
  int crf = 20;                     // x264 constant rate factor: 0 (lossless) … 51; lower is better
  std::string preset = "veryfast";  // x264 preset: ultrafast … veryslow
};

// InputError "WHAT: crf must be 0–51 (got N)" / "WHAT: unknown x264 preset 'P' (ultrafast … veryslow)"
// / "WHAT: fps must be in (0, 1000]": what the encoder accepts, checkable before any work is done.
void check_video_options(const VideoOptions& options, const std::string& what);

class VideoWriter {
 public:
  // `path` ending in .mp4: H.264/MP4; anything else but another video or image extension (.avi, .mov,
  // .mkv, .webm, .gif, .m4v, .mpg, .mpeg, .png, .jpg: refused) is a folder for frame_000000.png, …,
  // staged in a hidden folder inside it and moved in by finish().
  // Throws InputError naming the path for an unwritable place, and for bad options (fps ≤ 0, crf out of
  // range, unknown preset, a size below 2 × 2).
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // An RGB or RGBA image of the size given at construction (alpha is dropped).
  void write(const Image& frame);
  // Flushes the encoder, writes the index and renames the file into place. InputError on a write
  // failure (e.g. a full disk), naming the path; nothing is left behind then.
  void finish();

  int frames_written() const;
  int encoded_width() const;  // the size in the file (even for MP4)
  int encoded_height() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace imuposer
