// Tests: the model input layout, masks and IMU round trip.
#include "imuposer/scoring/model_input.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "test_support.h"

namespace imuposer {
namespace {

using test::error_of;

ModelMatrix random_input(int frames, unsigned seed) {
  std::srand(seed);
  return ModelMatrix::Random(frames, kModelInputWidth);
}

TEST(ModelInput, MaskingZeroesExactlyTheAbsentLocations) {
  const ImuSequence imu = synthesize_imus(test::default_body(), test::walking_motion(60, 60, 0), kModelFps);
  const ModelMatrix all = model_input(imu, parse_location_set("lw_rw_lp_rp_h"));
  const LocationSet some = parse_location_set("lw_rp_h");
  const ModelMatrix masked = model_input(imu, some);
  ModelMatrix masked_after = all;
  mask_model_input(masked_after, some);
  EXPECT_EQ(masked, masked_after);
  for (int l = 0; l < kLocationCount; ++l) {
    const bool present = some.has(static_cast<Location>(l));
    for (const auto& [first, width] : {std::pair{3 * l, 3}, std::pair{15 + 9 * l, 9}}) {
      const auto block = masked.middleCols(first, width);
      if (present) {
        EXPECT_EQ(block, all.middleCols(first, width)) << l;
        EXPECT_GT(block.cwiseAbs().maxCoeff(), 0.0f) << l;
      } else {
        EXPECT_EQ(block.cwiseAbs().maxCoeff(), 0.0f) << l;
      }
    }
  }
  // Layout: accelerations divided by 30, orientations row-major.
  EXPECT_NEAR(all(10, 3 * 4 + 1), imu.acceleration[10][4][1] / 30.0, 1e-6);
  EXPECT_NEAR(all(10, 15 + 9 * 2 + 3 * 1 + 2), imu.orientation[10][2](1, 2), 1e-6);
}

TEST(ModelInput, ImuRoundTrip) {
  const ModelMatrix in = random_input(7, 5);
  const ImuSequence imu = imu_from_model_input(in, 30.0);
  EXPECT_EQ(imu.frame_count(), 7);
  EXPECT_DOUBLE_EQ(imu.acceleration[3][2].y(), in(3, 7) * 30.0);
  EXPECT_DOUBLE_EQ(imu.orientation[6][4](1, 2), in(6, 15 + 36 + 5));
  EXPECT_LT((model_input(imu, parse_location_set("lw_rw_lp_rp_h"), 30.0) - in).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ModelInput, BadInputIsRefused) {
  ModelMatrix wide(3, 61);
  wide.setZero();
  EXPECT_NE(error_of([&] {
              check_model_input(wide, "x.npz");
            }).find("x.npz: IMU input has 61 values per frame, the model takes 60"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
