// Video files: H.264/MP4 encode → libav decode round trip (frames, size, timestamps, pixels), odd
// sizes, faststart, options and bad input; PNG sequences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "imuposer/core/image_io.h"
#include "imuposer/core/text_file.h"
#include "imuposer/video/video_reader.h"
#include "imuposer/video/video_writer.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

// A moving gradient with a bright square whose position encodes the frame number.
Image test_frame(int w, int h, int t) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.at(x, y);
      p[0] = static_cast<std::uint8_t>((x * 255) / w);
      p[1] = static_cast<std::uint8_t>((y * 255) / h);
      p[2] = static_cast<std::uint8_t>((t * 20) % 256);
      if (x / 16 == t % (w / 16) && y < 16) p[0] = p[1] = p[2] = 255;
    }
  return im;
}

using test::mean_abs_difference;

TEST(Video, Mp4RoundTripKeepsFramesSizeTimestampsAndPixels) {
  const fs::path dir = test::scratch_dir();
  const std::string path = (dir / "clip.mp4").string();
  const int frames = 30, w = 160, h = 96;
  {
    VideoWriter v(path, w, h, {25.0, 18, "veryfast"});
    for (int t = 0; t < frames; ++t) v.write(test_frame(w, h, t));
    v.finish();
  }
  std::vector<Image> decoded;
  const VideoInfo info = read_video(path, [&](const Image& im) { decoded.push_back(im); });
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pixel_format, "yuv420p");
  EXPECT_EQ(info.width, w);
  EXPECT_EQ(info.height, h);
  EXPECT_EQ(info.frames, frames);
  EXPECT_NEAR(info.fps, 25.0, 1e-9);
  EXPECT_NEAR(info.duration_s, frames / 25.0, 1e-3);
  ASSERT_EQ(info.timestamps_s.size(), static_cast<std::size_t>(frames));
  for (int t = 0; t < frames; ++t) EXPECT_NEAR(info.timestamps_s[t], t / 25.0, 1e-6) << t;
  EXPECT_TRUE(info.index_before_data);  // faststart
  ASSERT_EQ(decoded.size(), static_cast<std::size_t>(frames));
  for (int t : {0, 13, frames - 1}) EXPECT_LT(mean_abs_difference(decoded[t], test_frame(w, h, t)), 3.0) << t;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
  // The header-only probe agrees with decoding, and refuses a cut file (a box overruns it).
  const VideoInfo probed = probe_video(path);
  EXPECT_EQ(probed.frames, frames);
  EXPECT_EQ(probed.width, w);
  EXPECT_EQ(probed.codec, "h264");
  EXPECT_TRUE(probed.index_before_data);
  fs::copy_file(path, dir / "cut.mp4");
  fs::resize_file(dir / "cut.mp4", fs::file_size(path) - 100);
  EXPECT_NE(error_of([&] { probe_video((dir / "cut.mp4").string()); }).find("cut.mp4: damaged MP4"), std::string::npos);
}

TEST(Video, OddSizesArePaddedToEven) {
  const fs::path dir = test::scratch_dir();
  const std::string path = (dir / "odd.mp4").string();
  VideoWriter v(path, 101, 57);
  EXPECT_EQ(v.encoded_width(), 102);
  EXPECT_EQ(v.encoded_height(), 58);
  for (int t = 0; t < 3; ++t) v.write(test_frame(101, 57, t));
  v.finish();
  Image first;
  const VideoInfo info = read_video(path, [&](const Image& im) {
    if (first.width == 0) first = im;
  });
  EXPECT_EQ(info.width, 102);
  EXPECT_EQ(info.height, 58);
  EXPECT_EQ(info.frames, 3);
  // The padding repeats the last column.
  EXPECT_NEAR(first.at(101, 20)[0], first.at(100, 20)[0], 8);
}

TEST(Video, PngSequence) {
  const fs::path dir = test::scratch_dir() / "frames";
  VideoWriter v(dir.string(), 40, 30);
  for (int t = 0; t < 4; ++t) v.write(test_frame(40, 30, t));
  v.finish();
  EXPECT_EQ(v.frames_written(), 4);
  const Image back = read_png((dir / "frame_000003.png").string());
  EXPECT_EQ(mean_abs_difference(back, test_frame(40, 30, 3)), 0.0);
  EXPECT_FALSE(fs::exists(dir / "frame_000004.png"));

  // A shorter sequence into the same folder replaces it whole (no frames of the first left beyond it);
  // one abandoned before finish() (a failure, or a kill) leaves the earlier sequence as it was.
  {
    VideoWriter abandoned(dir.string(), 40, 30);
    abandoned.write(test_frame(40, 30, 7));
  }
  EXPECT_EQ(mean_abs_difference(read_png((dir / "frame_000000.png").string()), test_frame(40, 30, 0)), 0.0);
  VideoWriter shorter(dir.string(), 40, 30);
  for (int t = 5; t < 7; ++t) shorter.write(test_frame(40, 30, t));
  EXPECT_EQ(mean_abs_difference(read_png((dir / "frame_000000.png").string()), test_frame(40, 30, 0)), 0.0);
  shorter.finish();
  EXPECT_EQ(mean_abs_difference(read_png((dir / "frame_000001.png").string()), test_frame(40, 30, 6)), 0.0);
  EXPECT_FALSE(fs::exists(dir / "frame_000002.png"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"frame_000000.png", "frame_000001.png"}));  // no staging left
}

TEST(Video, BadInputAndAbandonedWritersLeaveNothing) {
  const fs::path dir = test::scratch_dir();
  const std::string path = (dir / "x.mp4").string();
  EXPECT_NE(error_of([&] {
              VideoWriter(path, 64, 64, {25, 60, "veryfast"});
            }).find("crf must be 0–51"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              VideoWriter(path, 64, 64, {25, 20, "warp"});
            }).find("unknown x264 preset 'warp'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { VideoWriter(path, 64, 64, {0, 20, "veryfast"}); }).find("fps must be"), std::string::npos);
  EXPECT_NE(error_of([&] { VideoWriter((dir / "none" / "x.mp4").string(), 64, 64); }).find("no such folder"),
            std::string::npos);
  {
    VideoWriter v(path, 64, 64);
    EXPECT_NE(error_of([&] { v.write(test_frame(32, 64, 0)); }).find("frame 0 is 32×64×3, the video is 64×64"),
              std::string::npos);
    v.write(test_frame(64, 64, 0));
  }  // destroyed without finish: no output, no temporary
  EXPECT_FALSE(fs::exists(path));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
  EXPECT_NE(error_of([&] { read_video((dir / "missing.mp4").string()); }).find("missing.mp4: cannot open as a video"),
            std::string::npos);
  {
    VideoWriter v((dir / "new_frames").string(), 40, 30);
    v.write(test_frame(40, 30, 0));
  }  // abandoned: the frame folder it created goes too
  EXPECT_FALSE(fs::exists(dir / "new_frames"));
}

// What runs killed mid-write (kill -9: no destructor) leave — a half MP4, a PNG staging folder — is
// removed by the next writer of the same output once untouched for 10 minutes; a fresh one stays
// (it may be a live writer's on a host whose flocks this one cannot see).
TEST(Video, KilledRunsTemporariesAreRemovedByTheNextWriter) {
  const fs::path dir = test::scratch_dir();
  const std::string mp4 = (dir / "clip.mp4").string();
  const fs::path frames = dir / "frames";
  fs::create_directories(frames);
  const std::string old_mp4 = temporary_path_for(mp4), fresh_mp4 = temporary_path_for(mp4);
  const std::string old_staging = temporary_path_for((frames / "frames").string());
  std::ofstream(old_mp4) << "half";
  std::ofstream(fresh_mp4) << "half";
  fs::create_directories(old_staging);
  std::ofstream(fs::path(old_staging) / "frame_000000.png") << "half";
  const auto twenty_minutes_ago = fs::file_time_type::clock::now() - std::chrono::minutes(20);
  fs::last_write_time(old_mp4, twenty_minutes_ago);
  fs::last_write_time(old_staging, twenty_minutes_ago);

  VideoWriter v(mp4, 64, 64);
  v.write(test_frame(64, 64, 0));
  v.finish();
  EXPECT_FALSE(fs::exists(old_mp4));
  EXPECT_TRUE(fs::exists(fresh_mp4));
  VideoWriter p(frames.string(), 40, 30);
  p.write(test_frame(40, 30, 0));
  p.finish();
  EXPECT_FALSE(fs::exists(old_staging));
  EXPECT_TRUE(fs::exists(frames / "frame_000000.png"));
}

}  // namespace
}  // namespace imuposer
