#include <gtest/gtest.h>

#include <fstream>

#include "imuposer/core/error.h"
#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"
#include "test_support.h"

namespace imuposer {
namespace {

Image gradient(int w, int h) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      im.at(x, y)[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      im.at(x, y)[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      im.at(x, y)[2] = 77;
    }
  return im;
}

TEST(ImageIo, PngRoundTripKeepsRowsTopFirstAndAlpha) {
  const auto dir = test::scratch_dir();
  const Image a = gradient(40, 30);
  write_png(a, (dir / "a.png").string());
  const Image b = read_png((dir / "a.png").string());
  EXPECT_EQ(b.channels, 3);
  EXPECT_EQ(b.pixels, a.pixels);
  EXPECT_EQ(b.at(0, 29)[1], 255);  // the last row is the bottom
  Image rgba = a.with_channels(4);
  rgba.at(3, 4)[3] = 10;
  write_png(rgba, (dir / "b.png").string());
  const Image c = read_png((dir / "b.png").string());
  EXPECT_EQ(c.channels, 4);
  EXPECT_EQ(c.at(3, 4)[3], 10);
}

TEST(ImageIo, CorruptOrMissingPngsAreNamed) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "bad.png") << "\x89PNG garbage";
  EXPECT_NE(test::error_of([&] { read_png((dir / "bad.png").string()); }).find("bad.png: not a readable image"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] { read_png((dir / "none.png").string()); }).find("none.png: no such file"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              write_png(gradient(20, 20), (dir / "no" / "x.png").string());
            }).find("folder does not exist"),
            std::string::npos);
}

TEST(ImageDiff, CountsPixelsOverTheThreshold) {
  const Image a = gradient(20, 10);
  Image b = a;
  EXPECT_EQ(compare_images(a, b, 0).differing, 0);
  b.at(5, 5)[0] = static_cast<std::uint8_t>(b.at(5, 5)[0] ^ 0x80);
  b.at(6, 5)[2] = static_cast<std::uint8_t>(b.at(6, 5)[2] + 10);
  const ImageDiff d = compare_images(a, b, 24);
  EXPECT_EQ(d.differing, 1);
  EXPECT_DOUBLE_EQ(d.fraction, 1.0 / 200);
  EXPECT_EQ(d.largest, 128);
  EXPECT_TRUE(d.within({24, 0.005}));
  EXPECT_FALSE(d.within({24, 0.001}));
  const Image pic = difference_image(a, b, 24);
  EXPECT_EQ(pic.at(5, 5)[1], 0);
  EXPECT_GT(pic.at(5, 5)[0], 200);
  EXPECT_THROW(compare_images(a, gradient(10, 20), 0), std::invalid_argument);
}

}  // namespace
}  // namespace imuposer
