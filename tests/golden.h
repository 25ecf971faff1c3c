// Golden images, one way for every image test (after Filament's updateOrCompare): compare `image`
// with tests/golden/NAME.png within a tolerance, or, with IMUPOSER_UPDATE_GOLDENS=1 (and `allow_update`),
// rewrite the golden instead — reviewers then see the new image in the diff. On a mismatch the image
// and a difference picture go to BUILD/golden-results/NAME[-VARIANT](.diff).png.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"

namespace imuposer::test {

// A pixel differs when a channel is off by more than 24/255; at most 0.2 % may differ.
inline const ImageDiffTolerance kGoldenTolerance{24, 0.002};

inline std::filesystem::path golden_path(const std::string& name) {
  return std::filesystem::path(IMUPOSER_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
}

// `variant` only names the failure files (e.g. the GL back end); `allow_update`: false for a second
// renderer that must match the same golden rather than rewrite it.
inline void update_or_compare(const Image& image, const std::string& name,
                              const ImageDiffTolerance& tolerance = kGoldenTolerance, const std::string& variant = "",
                              bool allow_update = true) {
  namespace fs = std::filesystem;
  const fs::path golden = golden_path(name);
  if (allow_update && std::getenv("IMUPOSER_UPDATE_GOLDENS") != nullptr) {
    write_png(image, golden.string());
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing: run with IMUPOSER_UPDATE_GOLDENS=1";
  const Image want = read_png(golden.string());
  ASSERT_EQ(want.width, image.width) << name;
  ASSERT_EQ(want.height, image.height) << name;
  ASSERT_EQ(want.channels, image.channels) << name;
  const ImageDiff d = compare_images(image, want, tolerance.threshold);
  if (d.within(tolerance)) return;
  const fs::path out = fs::path(IMUPOSER_BINARY_DIR) / "golden-results";
  fs::create_directories(out);
  const std::string stem = (out / (variant.empty() ? name : name + "-" + variant)).string();
  write_png(image, stem + ".png");
  write_png(difference_image(image, want, tolerance.threshold), stem + ".diff.png");
  ADD_FAILURE() << name << (variant.empty() ? "" : " (" + variant + ")") << ": " << d.fraction * 100
                << " % of pixels differ (largest " << d.largest << "); see " << stem << ".png and .diff.png";
}

}  // namespace imuposer::test
