#include "imuposer/live_pose/live_poser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/scoring/root_motion.h"
#include "test_support.h"

namespace imuposer {
namespace {

// The app's message for one sample: a device at `bone` orientation (device axes along the bone) with
// world acceleration `a_world` (so the device frame's is S⁻¹ a).
std::string message(const char* slot, double t, const Eigen::Matrix3d& bone, const Eigen::Vector3d& a_world) {
  const Eigen::Quaterniond q(bone);
  const Eigen::Vector3d a = bone.transpose() * a_world;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s:%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", slot, 1.7e9 + t, t, a.x(),
                a.y(), a.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

double max_difference(const Pose& a, const Pose& b) {
  double d = 0;
  for (int j = 0; j < 24; ++j) d = std::max(d, (a.rotations[j] - b.rotations[j]).cwiseAbs().maxCoeff());
  return d;
}

// Streamed through packets, tracking and the per-tick window, the live poses are the online estimate
// of the same IMUs (MotionEstimator: online; refined too) — and once the watch leaves, the online
// estimate with the pocket alone (the window re-masked: nothing of the watch is left in it; compared
// unrefined, as refinement's warm start carries the earlier frames' corrections by design).
TEST(LivePoser, StreamedDevicesGiveTheOnlineEstimateAndALeavingDeviceLeavesNothing) {
  const PoseModel model = PoseModel::load_default();
  const Motion motion = test::walking_motion(180, 25, 0.4);
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int n = imu.frame_count(), leave = 130;
  const int lw = static_cast<int>(Location::lw), rp = static_cast<int>(Location::rp);
  const auto stream = [&](bool refine) {
    LivePoseOptions lo;
    lo.refine = refine;
    LivePoser live(model, lo);
    std::vector<LiveFrame> frames;
    for (int f = 0; f < n; ++f) {
      const double t = f / 25.0;
      if (f < leave)
        live.on_datagram(message("left;watch", t, imu.orientation[f][lw], imu.acceleration[f][lw]), t + 0.01);
      live.on_datagram(message("right;phone", t, imu.orientation[f][rp], imu.acceleration[f][rp]), t + 0.01);
      frames.push_back(live.tick(t + 0.01 + lo.delay_s));  // the sample at sensor time t, on the receiver clock
    }
    EXPECT_EQ(live.counters().ticks, n);
    EXPECT_EQ(live.counters().imu, leave + n);
    return frames;
  };
  const auto estimate = [&](bool refine, const char* set) {
    EstimateOptions eo;
    eo.online = true;
    eo.refine = refine;
    return MotionEstimator(model, eo).estimate(imu, parse_location_set(set), set);
  };
  const std::vector<LiveFrame> refined = stream(true), raw = stream(false);
  const Motion both = estimate(true, "lw_rp"), both_raw = estimate(false, "lw_rp"), pocket_raw = estimate(false, "rp");
  double worst_refined = 0, worst_raw = 0;
  // Its last sample is held (the next is usually in flight) until the tracker's 0.5 s timeout, then it is gone.
  int gone = leave;
  while (gone < n && raw[gone].locations.name() == "lw_rp") ++gone;
  EXPECT_GE(gone, leave + 10);
  EXPECT_LE(gone, leave + 13);
  for (int f = 0; f < n; ++f) {
    ASSERT_EQ(raw[f].locations.name(), f < gone ? "lw_rp" : "rp") << f;
    if (f >= leave && f < gone) continue;
    worst_raw = std::max(worst_raw, max_difference(raw[f].pose, (f < leave ? both_raw : pocket_raw).frames[f]));
    if (f < leave) worst_refined = std::max(worst_refined, max_difference(refined[f].pose, both.frames[f]));
  }
  EXPECT_LT(worst_raw, 1e-4);
  EXPECT_LT(worst_refined, 2e-3);
  // Which is a real test: the estimate with the watch is another one.
  EXPECT_GT(max_difference(both_raw.frames[gone + 5], pocket_raw.frames[gone + 5]), 1e-2);
}

// Root motion (issue 31): with root_body, each tick's pose carries the root the estimator tracks for the same
// IMUs (the root-motion network stepped one frame a tick, eigen_root_network.h, vs libtorch over the sequence:
// the same to float rounding), held while no device is present; without root_body, no translation.
TEST(LivePoser, TicksCarryTheEstimatorsRootWhileTheDevicesStay) {
  PoseModel model = PoseModel::load_default();
  if (!model.has_translation()) model.add_translation({16, 2}, 1);  // equality holds for any weights
  const Motion motion = test::walking_motion(150, 25, 0.4);
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int n = imu.frame_count(), lw = static_cast<int>(Location::lw), rp = static_cast<int>(Location::rp);
  const auto stream = [&](const BodyModel* body) {
    LivePoseOptions lo;
    lo.root_body = body;
    LivePoser live(model, lo);
    std::vector<LiveFrame> frames;
    for (int f = 0; f < n; ++f) {
      const double t = f / 25.0;
      live.on_datagram(message("left;watch", t, imu.orientation[f][lw], imu.acceleration[f][lw]), t + 0.01);
      live.on_datagram(message("right;phone", t, imu.orientation[f][rp], imu.acceleration[f][rp]), t + 0.01);
      frames.push_back(live.tick(t + 0.01));
    }
    frames.push_back(live.tick(n / 25.0 + 2.0));  // the devices gone: the rest pose, the root held
    return frames;
  };
  const std::vector<LiveFrame> with_root = stream(&test::default_body()), without = stream(nullptr);
  EstimateOptions eo;
  eo.online = true;
  eo.refine = true;
  eo.root_body = &test::default_body();
  const Motion est = MotionEstimator(model, eo).estimate(imu, parse_location_set("lw_rp"), "walk");
  double worst = 0;
  for (int f = 0; f < n; ++f) {
    worst = std::max(worst, (with_root[f].pose.translation - est.frames[f].translation).norm());
    EXPECT_EQ(without[f].pose.translation, Eigen::Vector3d::Zero()) << f;
  }
  EXPECT_LT(worst, 0.005);  // metres, over 6 s
  EXPECT_EQ(with_root.back().locations.name(), "none");
  EXPECT_EQ(with_root.back().pose.translation, with_root[n - 1].pose.translation);
  EXPECT_TRUE(has_root_translation(est));  // a real comparison: the root moves
  // Devices gone for a second and back: the root goes on from where it was, with no step across the gap.
  LivePoseOptions lo;
  lo.root_body = &test::default_body();
  LivePoser live(model, lo);
  std::vector<LiveFrame> gap;
  for (int f = 0; f < n; ++f) {
    const double t = f / 25.0 + (f >= 60 ? 1.0 : 0.0);
    if (f == 60)  // a second without datagrams first: its ticks, the devices timing out
      for (double s = 59 / 25.0 + 0.04; s < t - 0.02; s += 0.04) gap.push_back(live.tick(s + 0.01));
    live.on_datagram(message("left;watch", t, imu.orientation[f][lw], imu.acceleration[f][lw]), t + 0.01);
    live.on_datagram(message("right;phone", t, imu.orientation[f][rp], imu.acceleration[f][rp]), t + 0.01);
    gap.push_back(live.tick(t + 0.01));
  }
  const auto back =
      std::find_if(gap.begin() + 60, gap.end(), [](const LiveFrame& f) { return f.locations.name() == "none"; });
  ASSERT_NE(back, gap.end()) << "the devices never timed out";
  const auto again = std::find_if(back, gap.end(), [](const LiveFrame& f) { return f.locations.name() == "lw_rp"; });
  ASSERT_NE(again, gap.end());
  const Eigen::Vector3d before = std::prev(again)->pose.translation, after = again->pose.translation;
  EXPECT_DOUBLE_EQ(after.x(), before.x());
  EXPECT_DOUBLE_EQ(after.z(), before.z());
}

// The shipped model with fp16 recurrent weights (live --fp16): every joint's rotation within 0.1° of
// float32's, tick by tick, on a streamed walk with three devices.
TEST(LivePoser, Fp16RecurrentWeightsMoveNoJointMoreThanATenthOfADegree) {
  const PoseModel model = PoseModel::load_default();
  const Motion motion = test::walking_motion(150, 25, 0.4);
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int lw = static_cast<int>(Location::lw), rp = static_cast<int>(Location::rp);
  LivePoseOptions lo;
  LivePoseOptions half = lo;
  half.fp16_recurrent = true;
  LivePoser a(model, lo), b(model, half);
  double worst_deg = 0, mean_deg = 0;
  long n = 0;
  for (int f = 0; f < imu.frame_count(); ++f) {
    const double t = f / 25.0;
    for (LivePoser* live : {&a, &b}) {
      live->on_datagram(message("left;watch", t, imu.orientation[f][lw], imu.acceleration[f][lw]), t + 0.01);
      live->on_datagram(message("right;phone", t, imu.orientation[f][rp], imu.acceleration[f][rp]), t + 0.01);
    }
    const LiveFrame fa = a.tick(t + 0.01), fb = b.tick(t + 0.01);
    for (int j = 0; j < 24; ++j) {
      const double deg =
          Eigen::AngleAxisd(fa.pose.rotations[j].transpose() * fb.pose.rotations[j]).angle() * 180 / M_PI;
      worst_deg = std::max(worst_deg, deg);
      mean_deg += deg;
      ++n;
    }
  }
  mean_deg /= n;
  std::printf("fp16 recurrent weights: joint rotations move %.4f deg on average, %.4f deg at most\n", mean_deg,
              worst_deg);
  EXPECT_LT(worst_deg, 0.1);  // measured: 0.006°
  EXPECT_GT(worst_deg, 0);  // the fp16 path really ran
}

TEST(LivePoser, BadDatagramsAreCountedAndNoDeviceGivesTheRestPose) {
  LivePoser live(PoseModel::load_default());
  EXPECT_EQ(live.on_datagram("left;phone:1 2 nan 0 0 0 0 0 1", 0), PacketError::not_finite);
  EXPECT_EQ(live.on_datagram(std::string(2000, 'x'), 0), PacketError::too_long);
  EXPECT_EQ(live.on_datagram("stop", 0), PacketError::none);
  const LiveFrame f = live.tick(1.0);
  EXPECT_EQ(f.locations.bits, 0);
  EXPECT_TRUE(f.pose.rotations[0].isIdentity());
  EXPECT_EQ(live.counters().errors[static_cast<int>(PacketError::not_finite)], 1);
  EXPECT_EQ(live.counters().errors[static_cast<int>(PacketError::too_long)], 1);
  EXPECT_EQ(live.counters().ticks_without_devices, 1);
}

// Issue 28: one datagram whose acceleration overflows float32 (1e60) stopped `live` ("predict: frame 41 has a
// NaN or infinite IMU value"); a flood of 20,000 samples with sensor times 1 µs apart stalled the clock.
// Now the first is out_of_range and the flood past max_samples_per_tick is too_frequent: the poses stay
// finite and each device adds at most max_samples_per_tick samples a tick.
TEST(LivePoser, NoDatagramStopsItAndAFloodIsBoundedPerTick) {
  const PoseModel model = PoseModel::load_default();
  const Motion motion = test::walking_motion(60, 25, 0.4);
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int lw = static_cast<int>(Location::lw);
  LivePoseOptions lo;
  lo.refine = false;
  LivePoser live(model, lo);
  for (int f = 0; f < 50; ++f) {
    const double t = f / 25.0;
    live.on_datagram(message("left;watch", t, imu.orientation[f][lw], imu.acceleration[f][lw]), t + 0.01);
    if (f == 41)
      EXPECT_EQ(live.on_datagram(message("left;watch", t + 0.005, imu.orientation[f][lw], Eigen::Vector3d(1e60, 0, 0)),
                                 t + 0.011),
                PacketError::out_of_range);
    const LiveFrame fr = live.tick(t + 0.01);
    for (const Eigen::Matrix3d& R : fr.pose.rotations) ASSERT_TRUE(R.allFinite()) << "tick " << f;
  }
  EXPECT_EQ(live.counters().errors[static_cast<int>(PacketError::out_of_range)], 1);
  const double t0 = 2.0;
  long accepted = 0;
  for (int i = 0; i < 20000; ++i)
    if (live.on_datagram(message("left;watch", t0 + 1e-6 * i, imu.orientation[50][lw], imu.acceleration[50][lw]),
                         t0 + 0.01) == PacketError::none)
      ++accepted;
  EXPECT_EQ(accepted, lo.max_samples_per_tick);
  EXPECT_EQ(live.counters().errors[static_cast<int>(PacketError::too_frequent)], 20000 - lo.max_samples_per_tick);
  live.tick(t0 + 0.02);  // a new tick: the device may send again
  EXPECT_EQ(live.on_datagram(message("left;watch", t0 + 0.03, imu.orientation[51][lw], imu.acceleration[51][lw]),
                             t0 + 0.03),
            PacketError::none);
}

// Devices whose worlds are not the model's (each turned by its own A: what a phone's Z-up world is to
// the model's Y-up one, plus a heading): before calibration the live input is A·bone; after the user
// stands still in the rest pose and calibrate() runs, it is the bone's orientation in the model's world.
TEST(LivePoser, ReferenceCalibrationTakesEachDevicesWorldToTheModels) {
  const PoseModel model = PoseModel::load_default();
  Motion motion = test::walking_motion(150, 25, 0.4);
  for (int f = 0; f < 50; ++f) motion.frames[f] = identity_pose(24);  // 2 s still in the rest pose first
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int lw = static_cast<int>(Location::lw), rp = static_cast<int>(Location::rp);
  const Eigen::Matrix3d A_watch = (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()))
                                      .toRotationMatrix(),
                        A_phone = (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(-2.1, Eigen::Vector3d::UnitY()))
                                      .toRotationMatrix();
  LivePoseOptions lo;
  lo.refine = false;
  LivePoser live(model, lo);
  double before = 0, after = 0;
  for (int f = 0; f < imu.frame_count(); ++f) {
    const double t = f / 25.0;
    live.on_datagram(message("left;watch", t, A_watch * imu.orientation[f][lw], A_watch * imu.acceleration[f][lw]), t);
    live.on_datagram(message("right;phone", t, A_phone * imu.orientation[f][rp], A_phone * imu.acceleration[f][rp]), t);
    live.on_datagram("right;phone;status: screen=off proximity=near", t);
    if (f == 45) {
      double spread = -1;
      EXPECT_EQ(live.calibrate(t, &spread), 2);
      EXPECT_LT(spread, 0.5);  // degrees: it stood still
    }
    const LiveFrame fr = live.tick(t);
    if (f < 20 || f == 45) continue;
    ASSERT_EQ(fr.locations.name(), "lw_rp") << f;
    for (const int l : {lw, rp}) {
      const double e = (fr.orientation[l] - imu.orientation[f][l]).cwiseAbs().maxCoeff();
      (f < 45 ? before : after) = std::max(f < 45 ? before : after, e);
      if (f > 45) {
        const Eigen::Vector3d a = fr.acceleration[l] - imu.acceleration[f][l];
        EXPECT_LT(a.norm(), 1e-6 + 1e-6 * imu.acceleration[f][l].norm()) << f;
      }
    }
  }
  EXPECT_GT(before, 0.5);  // uncalibrated: the device's world, far from the model's
  EXPECT_LT(after, 1e-6);
}

// Devices worn at an angle (a mount offset O: the device frame is bone·O⁻¹) in their own worlds A: the
// reference calibration leaves the offset in the input; the two-step one (lying flat, then worn in the
// rest pose) takes it out.
TEST(LivePoser, TwoStepCalibrationTakesOutHowADeviceIsWorn) {
  const PoseModel model = PoseModel::load_default();
  Motion motion = test::walking_motion(175, 25, 0.4);
  for (int f = 0; f < 100; ++f) motion.frames[f] = identity_pose(24);  // 4 s: lying (2 s), then worn still
  const ImuSequence imu = synthesize_imus(test::default_body(), motion, 25);
  const int lw = static_cast<int>(Location::lw);
  const Eigen::Matrix3d A = (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix(),
                        O = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::Matrix3d D = LivePoser::lying_flat_orientation();
  EXPECT_NEAR(D.determinant(), 1, 1e-12);
  for (const bool two_step : {false, true}) {
    LivePoseOptions lo;
    lo.refine = false;
    LivePoser live(model, lo);
    double after = 0;
    for (int f = 0; f < imu.frame_count(); ++f) {
      const double t = f / 25.0;
      const Eigen::Matrix3d device = f < 50 ? D : Eigen::Matrix3d(imu.orientation[f][lw] * O.transpose());
      live.on_datagram(message("left;watch", t, A * device, A * imu.acceleration[f][lw]), t);
      if (f == 45 && two_step) {
        EXPECT_EQ(live.calibrate_lying(t), 1);
      }
      if (f == 95) {
        EXPECT_EQ(two_step ? live.calibrate_worn(t) : live.calibrate(t), 1);
      }
      const LiveFrame fr = live.tick(t);
      if (f > 100) after = std::max(after, (fr.orientation[lw] - imu.orientation[f][lw]).cwiseAbs().maxCoeff());
    }
    if (two_step)
      EXPECT_LT(after, 1e-6);
    else
      EXPECT_GT(after, 0.3);  // the offset stays in
  }
}

}  // namespace
}  // namespace imuposer
