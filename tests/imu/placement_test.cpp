#include "imuposer/imu/placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "imuposer/core/error.h"

#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {

// Every draw stays in its location's bounds (offset along and across the limb, twist about it, tilt
// across it) and a seed repeats its placements.
TEST(Placement, DrawsStayInTheirBoundsAndRepeatPerSeed) {
  const PlacementModel m = PlacementModel::defaults();
  std::mt19937_64 rng(11), again(11);
  std::array<double, kLocationCount> max_along{}, max_twist{};
  for (int i = 0; i < 3000; ++i) {
    const Placement p = draw_placement(m, rng), q = draw_placement(m, again);
    for (int l = 0; l < kLocationCount; ++l) {
      ASSERT_EQ(p.offset[l], q.offset[l]);
      ASSERT_EQ(p.mount[l], q.mount[l]);
      const PlacementBounds& b = m.bounds[l];
      const Eigen::Vector3d axis = limb_axis(static_cast<Location>(l));
      const double along = p.offset[l].dot(axis);
      const Eigen::Vector3d across = p.offset[l] - along * axis;
      EXPECT_LE(std::abs(along), b.along_m + 1e-12);
      EXPECT_LE(across.cwiseAbs().maxCoeff(), b.across_m + 1e-12);
      // The mount turns the limb axis by at most the tilt; its angle is at most twist + tilt·√2.
      const double axis_turn = std::acos(std::clamp((p.mount[l] * axis).dot(axis), -1.0, 1.0)) * 180 / M_PI;
      EXPECT_LE(axis_turn, b.tilt_deg * std::sqrt(2.0) + 1e-6);
      EXPECT_LE(rotation_angle_between(p.mount[l], Eigen::Matrix3d::Identity()) * 180 / M_PI,
                b.twist_deg + b.tilt_deg * std::sqrt(2.0) + 1e-6);
      max_along[l] = std::max(max_along[l], std::abs(along) / b.along_m);
      max_twist[l] = std::max(max_twist[l], rotation_angle_between(p.mount[l], Eigen::Matrix3d::Identity()) * 180 /
                                                M_PI / b.twist_deg);
    }
  }
  for (int l = 0; l < kLocationCount; ++l) {
    EXPECT_GT(max_along[l], 0.99);  // the draws span the bounds
    EXPECT_GT(max_twist[l], 0.95);
  }
  EXPECT_EQ(limb_axis(Location::lw), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(limb_axis(Location::rp), Eigen::Vector3d(0, -1, 0));
}

// A forearm spinning about its own axis at ω: a device r off the axis feels the centripetal ω² r as the
// synthesis measures it (second difference and 5-sample average at 25 Hz: × 0.984 at ω = 3 rad/s; to
// 1e-6), its orientation is the bone's turned by the mount; a zero placement changes nothing.
TEST(Placement, TheLeverArmAddsTheCentripetalAccelerationAndTheMountTurnsTheDevice) {
  ImuSequence s;
  s.fps = 25;
  const double w = 3.0, r = 0.02;
  for (int i = 0; i < 100; ++i) {
    std::array<Eigen::Vector3d, kLocationCount> a;
    std::array<Eigen::Matrix3d, kLocationCount> o;
    for (int l = 0; l < kLocationCount; ++l) {
      a[l].setZero();
      o[l] = axis_angle_to_matrix(Eigen::Vector3d(w * i / s.fps, 0, 0));
    }
    s.acceleration.push_back(a);
    s.orientation.push_back(o);
  }
  const ImuSequence before = s;
  Placement none;
  for (int l = 0; l < kLocationCount; ++l) {
    none.offset[l].setZero();
    none.mount[l].setIdentity();
  }
  ImuSequence same = s;
  apply_placement(same, none);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(same.acceleration[i][0], before.acceleration[i][0]);
    EXPECT_EQ(same.orientation[i][0], before.orientation[i][0]);
  }
  Placement p = none;
  p.offset[0] = Eigen::Vector3d(0.03, r, 0);  // along the axis (no effect on a spin about it) and across it
  p.mount[0] = axis_angle_to_matrix(Eigen::Vector3d(0.2, 0, 0));
  apply_placement(s, p);
  for (int i = 5; i < 95; ++i) {
    const double h = w / s.fps;
    const double measured = w * w * r * (2 * (1 - std::cos(h)) / (h * h)) * (1 + 2 * std::cos(h) + 2 * std::cos(2 * h)) / 5;
    EXPECT_NEAR(s.acceleration[i][0].norm(), measured, 1e-6 * measured);
    EXPECT_NEAR(s.acceleration[i][0].x(), 0.0, 1e-9);
    EXPECT_LT(rotation_angle_between(s.orientation[i][0], before.orientation[i][0] * p.mount[0]), 1e-12);
    EXPECT_EQ(s.acceleration[i][1], before.acceleration[i][1]);  // other locations keep theirs
  }
}

}  // namespace
}  // namespace imuposer

namespace imuposer {
namespace {

// A JSON file overrides the bounds it names (here: no rotations, offsets only) and keeps the others;
// unknown locations or fields and negative values are one error naming the file and the field.
TEST(Placement, JsonBoundsOverrideTheDefaultsAndBadOnesAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "imuposer-test-placement-json";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  const PlacementModel m = PlacementModel::from_json_file(write("ok.json", R"({"lw": {"twist_deg": 0, "tilt_deg": 0}})"));
  EXPECT_EQ(m.bounds[0].twist_deg, 0.0);
  EXPECT_EQ(m.bounds[0].along_m, PlacementModel::defaults().bounds[0].along_m);
  EXPECT_EQ(m.bounds[1].twist_deg, PlacementModel::defaults().bounds[1].twist_deg);
  auto error = [&](const std::string& text) {
    try {
      PlacementModel::from_json_file(write("bad.json", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(R"({"knee": {}})").find("bad.json:knee: unknown location"), std::string::npos);
  EXPECT_NE(error(R"({"lw": {"twist": 1}})").find("bad.json:lw.twist: unknown placement bound"), std::string::npos);
  EXPECT_NE(error(R"({"lw": {"along_m": -1}})").find("bad.json:lw.along_m: expected a number"), std::string::npos);
  EXPECT_NE(error("[1]").find("expected an object"), std::string::npos);
  EXPECT_NE(error("{").find("not valid JSON"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace imuposer
