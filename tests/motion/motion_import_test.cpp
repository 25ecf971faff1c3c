// BVH and ASF/AMC import and retargeting onto SMPL: parsers on hand-written files, every bad input the
// issue lists, and the open mocap data (T-poses become SMPL's rest pose, Reallusion bone directions
// and feet agree with the source).
#include "imuposer/motion/motion_import.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/skinning.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/motion/asf_amc_reader.h"
#include "imuposer/motion/bvh_reader.h"
#include "imuposer/motion/retarget.h"
#include "motion_test_files.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using test::cmu_bvh;
using test::error_of;
using test::frame_rows;
using test::small_amc;
using test::small_asf;

double angle_deg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

const BodyModel& body() {
  static const BodyModel b = load_body_or_default("");
  return b;
}

// SMPL joint positions of a motion frame on the default body.
Vertices smpl_joints(const Motion& m, int f) {
  GlobalPose g;
  forward_kinematics(body().parents, body().rest_joints(), m.frames[f], g);
  return g.joints;
}

// Every SMPL bone of frame f within `degrees` of its direction in the body's rest pose.
void expect_bones_near_rest(const Motion& m, int f, double degrees) {
  const Vertices rest = body().rest_joints();
  const Vertices j = smpl_joints(m, f);
  for (int c = 1; c < kSmplJointCount; ++c) {
    const int p = kSmplParents[c];
    EXPECT_LT(angle_deg(Vector3d(j.row(c) - j.row(p)), Vector3d(rest.row(c) - rest.row(p))), degrees)
        << kSmplJointNames[c];
  }
}

bool one_child(int j) {
  int n = 0;
  for (int c = 1; c < kSmplJointCount; ++c) n += kSmplParents[c] == j;
  return n == 1;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(BvhReader, ComposesChannelsInTheirListedOrder) {
  // One joint rotated by X then Z channels listed "Zrotation Xrotation": local = Rz · Rx.
  const std::string text =
      "HIERARCHY\nROOT a\n{\n OFFSET 1 2 3\n CHANNELS 5 Xposition Zposition Zrotation Xrotation Yposition\n"
      " JOINT b\n {\n  OFFSET 0 1 0\n  End Site\n  {\n   OFFSET 0 0 1\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: "
      "0.016667\n"
      "0 0 0 0 0\n10 20 90 90 30\n";
  const SkeletonClip c = parse_bvh(text, "t.bvh");
  EXPECT_EQ(c.fps, 60.0);  // 1 / 0.016667 rounded to the whole rate
  ASSERT_EQ(c.joints.size(), 3u);
  EXPECT_EQ(c.joints[2].name, "b/end");
  std::vector<Eigen::Matrix3d> r;
  std::vector<Vector3d> p;
  skeleton_pose(c, 1, r, p);
  EXPECT_NEAR((p[0] - Vector3d(11, 32, 23)).norm(), 0, 1e-12);  // offset + position channels
  // Rz(90)·Rx(90) maps +Y (b's offset) to: Rx(90)·y = z; Rz(90)·z = z.
  EXPECT_NEAR((p[1] - p[0] - Vector3d(0, 0, 1)).norm(), 0, 1e-9);
  // and b/end's +Z offset: Rx(90)·z = −y; Rz(90)·(−y) = +x.
  EXPECT_NEAR((p[2] - p[1] - Vector3d(1, 0, 0)).norm(), 0, 1e-9);
}

TEST(BvhReader, RejectsBadFilesWithTheirLine) {
  const std::string good = cmu_bvh(2, frame_rows(2));
  EXPECT_NO_THROW(parse_bvh(good, "g.bvh"));
  // Truncated inside the hierarchy, and inside the frames.
  EXPECT_NE(error_of([&] { parse_bvh(good.substr(0, good.find("JOINT Neck")), "t.bvh"); }).find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_bvh(cmu_bvh(3, frame_rows(2)), "t.bvh");
            }).find("'Frames: 3' but 2 frame lines follow (truncated?)"),
            std::string::npos);
  std::string cut = good.substr(0, good.size() - 30) + "\n";
  EXPECT_NE(error_of([&] { parse_bvh(cut, "t.bvh"); }).find("values, the hierarchy declares 75 channels"),
            std::string::npos);
  // Channel names and counts.
  std::string bad = good;
  bad.replace(bad.find("Zrotation Xrotation Yrotation"), 9, "Wrotation");
  EXPECT_NE(error_of([&] { parse_bvh(bad, "t.bvh"); }).find("unknown channel 'Wrotation'"), std::string::npos);
  bad = good;
  bad.replace(bad.find("CHANNELS 3"), 10, "CHANNELS 9");
  EXPECT_NE(error_of([&] { parse_bvh(bad, "t.bvh"); }).find("not a count from 0 to 6"), std::string::npos);
  bad = good;
  bad.replace(bad.find("JOINT Head"), 10, "JOINT Neck");
  EXPECT_NE(error_of([&] { parse_bvh(bad, "t.bvh"); }).find("joint 'Neck' appears twice"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_bvh(cmu_bvh(2, frame_rows(2), 0.0), "t.bvh"); }).find("Frame Time must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_bvh(cmu_bvh(2, frame_rows(2), 1e6), "t.bvh");
            }).find("Frame Time 1e+06 s: frame rate 1e-06 Hz is outside 1–1000 Hz"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_bvh("", "e.bvh"); }).find("e.bvh: truncated"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_bvh(std::string(2000, '{'), "b.bvh"); }).find("expected 'HIERARCHY'"),
            std::string::npos);
  // Deep nesting is refused, not a stack overflow.
  std::string deep = "HIERARCHY\nROOT r { OFFSET 0 0 0\n";
  for (int i = 0; i < 600; ++i) deep += "JOINT j" + std::to_string(i) + " { OFFSET 0 0 0\n";
  EXPECT_NE(error_of([&] { parse_bvh(deep, "d.bvh"); }).find("nested deeper than 512"), std::string::npos);
}

TEST(MotionImport, CmuBvhTposeBecomesTheRestPoseAndMovesWithTheSource) {
  const fs::path dir = test::scratch_dir();
  // Frame 0 is the T-pose; frames 1–3 flex the left knee by 60° (LeftLeg's X rotation, channel 6 + 3·1 + 1:
  // +60° about X turns the shin from −Z towards +Y, backwards for a skeleton facing −Y).
  std::string rows = frame_rows(1) + frame_rows(3, {{6 + 3 * 1 + 1, 60.0}});
  const fs::path p = write(dir, "walk.bvh", cmu_bvh(4, rows));
  MotionImportReport report;
  const Motion m = import_motion(p.string(), body(), {}, &report);
  EXPECT_EQ(report.format, "bvh");
  EXPECT_EQ(report.retarget.map, "cmu-bvh");
  EXPECT_EQ(report.retarget.rest, "first-frame");
  EXPECT_EQ(report.retarget.up, 'z');
  EXPECT_DOUBLE_EQ(report.retarget.metres_per_unit, 0.01);
  EXPECT_EQ(report.retarget.dropped_rest_frame, 1);
  ASSERT_EQ(m.frame_count(), 3);
  EXPECT_DOUBLE_EQ(m.fps, 100.0);
  // Knee bent by 60°: the SMPL shin is 60° from the thigh, the thigh still vertical, the right leg straight.
  const Vertices j = smpl_joints(m, 0);
  const Vector3d thigh = j.row(4) - j.row(1), shin = j.row(7) - j.row(4);
  EXPECT_NEAR(angle_deg(thigh, shin), 60.0, 0.5);
  EXPECT_NEAR(angle_deg(thigh, Vector3d(0, -1, 0)), 0.0, 1.0);
  EXPECT_NEAR(angle_deg(Vector3d(j.row(8) - j.row(5)), Vector3d(0, -1, 0)), 0.0, 1.0);
  // The shin swings backwards (−Z: SMPL faces +Z), as a knee does.
  EXPECT_LT(shin.z(), -0.1 * shin.norm());
  // The root moves 1 cm per frame along the source's X, scaled to the body's legs.
  EXPECT_NEAR((m.frames[1].translation - m.frames[0].translation).norm(), 0.01 * report.retarget.translation_scale,
              1e-9);
}

TEST(MotionImport, BadInputsGiveClearErrors) {
  const fs::path dir = test::scratch_dir();
  // Zero frames, and frames that are all NaN.
  EXPECT_NE(
      error_of([&] { import_motion(write(dir, "z.bvh", cmu_bvh(0, "")).string(), body()); }).find("z.bvh: no frames"),
      std::string::npos);
  std::string nan_rows = frame_rows(2);
  for (std::size_t k = nan_rows.find("0.000000"); k != std::string::npos; k = nan_rows.find("0.000000", k))
    nan_rows.replace(k, 8, "nan");
  EXPECT_NE(error_of([&] {
              import_motion(write(dir, "n.bvh", cmu_bvh(2, nan_rows)).string(), body());
            }).find("no frame has finite values"),
            std::string::npos);
  // An unknown joint in a user's map; a map that is not a map.
  const fs::path map = write(dir, "map.json", R"({"joints": {"pelvis": "Hips", "left_hip": "NoSuchJoint"}})");
  MotionImportOptions o;
  o.map = map.string();
  const fs::path clip = write(dir, "c.bvh", cmu_bvh(2, frame_rows(2)));
  EXPECT_NE(error_of([&] {
              import_motion(clip.string(), body(), o);
            }).find("names 'NoSuchJoint' for SMPL left_hip, which this skeleton does not have"),
            std::string::npos);
  o.map = write(dir, "bad.json", R"({"joints": {"hips": "Hips"}})").string();
  EXPECT_NE(error_of([&] { import_motion(clip.string(), body(), o); }).find("joints.hips: not an SMPL joint name"),
            std::string::npos);
  o.map = "no-such-map";
  EXPECT_NE(error_of([&] { import_motion(clip.string(), body(), o); }).find("no such shipped joint map"),
            std::string::npos);
  // A skeleton no shipped map fits.
  const std::string odd =
      "HIERARCHY\nROOT x\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 1\nFrame Time: "
      "0.1\n0 0 0\n";
  EXPECT_NE(error_of([&] {
              import_motion(write(dir, "odd.bvh", odd).string(), body());
            }).find("no shipped joint map fits this skeleton"),
            std::string::npos);
  // Unknown format, a missing file, an .asf given as motion.
  EXPECT_NE(
      error_of([&] { import_motion(write(dir, "a.fbx", "x").string(), body()); }).find("unknown motion format '.fbx'"),
      std::string::npos);
  EXPECT_NE(error_of([&] { import_motion((dir / "missing.bvh").string(), body()); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { import_motion(write(dir, "s.asf", "x").string(), body()); }).find("skeleton without motion"),
            std::string::npos);
}

TEST(MotionImport, NanFramesAreFilledInsideAndTrimmedAtTheEnds) {
  const fs::path dir = test::scratch_dir();
  std::string rows = frame_rows(6, {{6 + 3 * 1 + 1, -40.0}});
  // Frames 0 and 3 get a NaN value.
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = rows.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(rows.substr(a, b - a));
  for (const int f : {0, 3}) lines[f].replace(lines[f].rfind(' ') + 1, std::string::npos, "nan");
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  MotionImportReport r;
  const Motion m = import_motion(write(dir, "n.bvh", cmu_bvh(6, text)).string(), body(), {}, &r);
  EXPECT_EQ(r.retarget.trimmed_frames, 1);
  EXPECT_EQ(r.retarget.filled_frames, 1);
  ASSERT_EQ(m.frame_count(), 5);
  // The filled frame lies between its neighbours (the root walks 1 cm a frame).
  EXPECT_NEAR(m.frames[2].translation.x(), 0.5 * (m.frames[1].translation.x() + m.frames[3].translation.x()), 1e-9);
  for (const Pose& p : m.frames)
    for (const auto& R : p.rotations) EXPECT_TRUE(R.allFinite());
}

TEST(MotionImport, OneFrameClipImports) {
  const fs::path dir = test::scratch_dir();
  const Motion m = import_motion(write(dir, "one.bvh", cmu_bvh(1, frame_rows(1))).string(), body());
  EXPECT_EQ(m.frame_count(), 1);  // a lone T-pose frame is kept
}

TEST(AsfAmcReader, ReadsUnitsDofAndCrlf) {
  const fs::path dir = test::scratch_dir();
  write(dir, "HDM_xx.asf", small_asf());
  const fs::path amc = write(dir, "HDM_xx_test_001_120.amc", small_amc(3, -90));
  EXPECT_EQ(find_asf_for(amc.string()), (dir / "HDM_xx.asf").string());
  const SkeletonClip c = read_asf_amc((dir / "HDM_xx.asf").string(), amc.string(), 120);
  EXPECT_EQ(c.frame_count(), 3);
  EXPECT_NEAR(c.metres_per_unit, 0.0254 / 0.45, 1e-15);
  std::vector<Eigen::Matrix3d> r;
  std::vector<Vector3d> p;
  skeleton_pose(c, 0, r, p);
  // lfemur rx = −90°: the thigh (along −Y) turns to point forward (+Z).
  const Vector3d thigh = p[c.joint_index("ltibia")] - p[c.joint_index("lfemur")];
  EXPECT_NEAR(angle_deg(thigh, Vector3d(0, 0, 1)), 0, 1e-6);
  EXPECT_NEAR(thigh.norm(), 7.4, 1e-9);
  EXPECT_NEAR(p[0].y(), 17.0, 1e-12);
}

TEST(AsfAmcReader, RejectsBadFiles) {
  const fs::path dir = test::scratch_dir();
  const std::string asf = small_asf();
  const SkeletonClip skeleton = parse_asf(asf, "s.asf");
  auto amc_error = [&](const std::string& text) {
    return error_of([&] {
      SkeletonClip c = skeleton;
      parse_amc(text, "m.amc", c);
    });
  };
  const std::string good = small_amc(2);
  EXPECT_EQ(amc_error(good), "");
  // Truncated: the last frame stops part-way.
  EXPECT_NE(amc_error(good.substr(0, good.rfind("rtibia")))
                .find("m.amc:30: frame 2 lists 22 of 25 bones (no 'rfoot'; truncated?)"),
            std::string::npos);
  EXPECT_NE(amc_error(good.substr(0, good.size() - 4)).find("bone 'rtoes' has 0 values, its dof needs 1"),
            std::string::npos);
  std::string bad = good;
  bad.replace(bad.find("lowerback"), 9, "lowerbock");
  EXPECT_NE(amc_error(bad).find("bone 'lowerbock' has no dof in the ASF skeleton"), std::string::npos);
  bad = good;
  bad.replace(bad.find("ltibia 0"), 8, "ltibia 0 0");
  EXPECT_NE(amc_error(bad).find("bone 'ltibia' has 2 values, its dof needs 1"), std::string::npos);
  bad = good;
  bad.replace(bad.find("lowerneck"), 9, "upperneck");
  EXPECT_NE(amc_error(bad).find("bone 'upperneck' appears twice in frame 1"), std::string::npos);
  bad = good;
  bad.replace(bad.find("\r\n2\r\n"), 5, "\r\n5\r\n");
  EXPECT_NE(amc_error(bad).find("frames must be consecutive"), std::string::npos);
  EXPECT_NE(
      error_of([&] { parse_asf(asf.substr(0, asf.find(":hierarchy")), "s.asf"); }).find("no ':hierarchy' section"),
      std::string::npos);
  EXPECT_NE(
      error_of([&] { parse_asf(asf.substr(0, asf.find("  end\r\n")), "s.asf"); }).find("bone block without 'end'"),
      std::string::npos);
  std::string cyc = asf;
  cyc.replace(cyc.find("    upperneck head"), 18, "    upperneck lowerneck");
  EXPECT_NE(error_of([&] { parse_asf(cyc, "s.asf"); }).find("appears twice in the hierarchy"), std::string::npos);
  // fps 0, no .asf beside an .amc.
  write(dir, "HDM_xx.asf", asf);
  const fs::path amc = write(dir, "HDM_xx_a_001_120.amc", good);
  EXPECT_NE(error_of([&] {
              read_asf_amc((dir / "HDM_xx.asf").string(), amc.string(), 0);
            }).find("frame rate 0 Hz is outside 1–1000 Hz"),
            std::string::npos);
  const fs::path lone = test::scratch_dir() / "sub";
  fs::create_directories(lone);
  EXPECT_NE(error_of([&] { find_asf_for(write(lone, "x.amc", good).string()); }).find("name the skeleton file (asf)"),
            std::string::npos);
}

TEST(MotionImport, AmcZeroPoseBecomesTheRestPose) {
  const fs::path dir = test::scratch_dir();
  write(dir, "HDM_xx.asf", small_asf());
  MotionImportReport r;
  const Motion m = import_motion(write(dir, "HDM_xx_zero_001_120.amc", small_amc(2)).string(), body(), {}, &r);
  EXPECT_EQ(r.format, "asf/amc");
  EXPECT_EQ(r.retarget.map, "cmu-asf");
  EXPECT_EQ(r.retarget.rest, "first-frame");  // frame 0 is the zero pose here, a T-pose
  EXPECT_EQ(m.frame_count(), 1);
  EXPECT_DOUBLE_EQ(m.fps, 120.0);
  expect_bones_near_rest(m, 0, 10.0);
  EXPECT_EQ(motion_subject((dir / "HDM_xx_zero_001_120.amc").string()), "xx");
  EXPECT_EQ(motion_subject("/a/b/002_01.bvh"), "002");
  EXPECT_EQ(motion_subject("/a/b/walk.bvh"), "b");
}

// ---- the open data (../shared/data) ----

std::vector<fs::path> mocap_clips(const std::string& data) {
  std::vector<fs::path> clips;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(data) / "mocap")) {
    const std::string ext = e.path().extension().string();
    if (ext == ".bvh" || ext == ".amc") clips.push_back(e.path());
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

TEST(MocapData, EveryClipImports) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the mocap import check needs it";
  const auto clips = mocap_clips(data);
  ASSERT_GE(clips.size(), 61u + 287u);  // 61 CMU/iClone BVH, 287 HDM05 AMC (train and test)
  int frames = 0;
  for (const fs::path& p : clips) {
    SCOPED_TRACE(p.string());
    MotionImportReport r;
    Motion m;
    ASSERT_NO_THROW(m = import_motion(p.string(), body(), {}, &r));
    ASSERT_GE(m.frame_count(), 1);
    EXPECT_GT(m.fps, 0);
    for (const Pose& pose : m.frames) {
      ASSERT_TRUE(pose.translation.allFinite());
      for (const auto& R : pose.rotations)
        ASSERT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-9);
    }
    // Rest reference as documented: HDM05 from the ASF zero pose, the Reallusion files from positions.
    EXPECT_EQ(r.retarget.rest, p.extension() == ".amc" ? "zero-pose" : "none");
    frames += m.frame_count();
  }
  std::cout << "imported " << clips.size() << " clips, " << frames << " frames\n";
}

TEST(MocapData, MakeHumanTposeBecomesTheRestPose) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the MakeHuman T-pose check needs it";
  MotionImportReport r;
  const Motion m = import_motion(data + "/makehuman/tpose.bvh", body(), {}, &r);
  EXPECT_EQ(r.retarget.map, "makehuman-default");
  EXPECT_EQ(r.retarget.rest, "first-frame");
  EXPECT_EQ(r.retarget.up, 'z');
  EXPECT_DOUBLE_EQ(r.retarget.metres_per_unit, 0.1);  // decimetres
  ASSERT_EQ(m.frame_count(), 1);
  expect_bones_near_rest(m, 0, 10.0);
  // The other MakeHuman skeleton imports too.
  const Motion walk = import_motion(data + "/makehuman/walk1.bvh", body(), {}, &r);
  EXPECT_EQ(r.retarget.map, "makehuman-classic");
  EXPECT_EQ(walk.frame_count(), 14);
}

TEST(MocapData, Hdm05ZeroPoseIsTheRestPoseExceptItsSpreadLegs) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the HDM05 zero-pose check needs it";
  // One all-zero frame on HDM_bd.asf: the ASF zero pose.
  const std::string asf = data + "/mocap/hdm05/train/HDM_bd.asf";
  SkeletonClip zero = read_asf_amc(asf, data + "/mocap/hdm05/train/HDM_bd_squat1Reps_001_120.amc", 120);
  std::fill(zero.values.begin(), zero.values.end(), 0.0);
  RetargetReport r;
  const Motion m = retarget_to_smpl(zero, shipped_retarget_map("cmu-asf"), body(), {}, &r);
  EXPECT_EQ(r.rest, "first-frame");  // frame 0 is the zero pose here
  const Vertices rest = body().rest_joints();
  const Vertices j = smpl_joints(m, 0);
  for (int c = 1; c < kSmplJointCount; ++c) {
    const int p = kSmplParents[c];
    const double a = angle_deg(Vector3d(j.row(c) - j.row(p)), Vector3d(rest.row(c) - rest.row(p)));
    // HDM05's ASF defines femur and tibia 20° out from vertical (direction ±0.342, −0.940): the imported
    // legs keep the source's direction, since its standing frames undo those 20° (checked below).
    if (c == 4 || c == 5 || c == 7 || c == 8)
      EXPECT_NEAR(a, 20.0, 1.5) << kSmplJointNames[c];
    else
      EXPECT_LT(a, 10.0) << kSmplJointNames[c];
  }
  // A standing frame (the squat clip's first): legs near vertical in the source and in SMPL alike.
  // Heading aside (the import turns the T-pose to face +Z), the angle to vertical is the same, and the
  // legs are nowhere near the ASF's 20° spread.
  const std::string squat_path = data + "/mocap/hdm05/train/HDM_bd_squat1Reps_001_120.amc";
  const Motion squat = import_motion(squat_path, body());
  const SkeletonClip source = read_asf_amc(asf, squat_path, 120);
  std::vector<Eigen::Matrix3d> gr;
  std::vector<Vector3d> gp;
  skeleton_pose(source, 0, gr, gp);
  const Vertices s = smpl_joints(squat, 0);
  for (const auto& [hip, knee, femur, tibia] :
       {std::tuple{1, 4, "lfemur", "ltibia"}, std::tuple{2, 5, "rfemur", "rtibia"}}) {
    const double smpl_angle = angle_deg(Vector3d(s.row(knee) - s.row(hip)), Vector3d(0, -1, 0));
    const double source_angle =
        angle_deg(gp[source.joint_index(tibia)] - gp[source.joint_index(femur)], Vector3d(0, -1, 0));
    EXPECT_NEAR(smpl_angle, source_angle, 1.0) << kSmplJointNames[knee];
    EXPECT_LT(source_angle, 17.0) << femur;
  }
}

// How closely a retargeted motion follows its source, over every frame: bone directions of the SMPL
// joints with one child (both ends mapped; branch offsets such as pelvis → hips differ by rig design),
// the drift of each IMU site joint's global rotation from its source joint's (relative to frame 0),
// and the body's lowest vertex (lowest over the clip, and the highest per-frame lowest).
struct SourceAgreement {
  double worst_bone = 0, worst_site_turn = 0, lowest = HUGE_VAL, highest_low = -HUGE_VAL;
};

SourceAgreement agreement_with_source(const SkeletonClip& clip, const RetargetMap& map, const Motion& m) {
  EXPECT_EQ(m.frame_count(), clip.frame_count());
  std::array<int, kSmplJointCount> src{};
  for (int s = 0; s < kSmplJointCount; ++s) src[s] = map.joints[s].empty() ? -1 : clip.joint_index(map.joints[s]);
  Skinner skinner(body());
  GlobalPose g;
  SourceAgreement a;
  std::array<Eigen::Matrix3d, kSiteCount> offset0;
  std::vector<Eigen::Matrix3d> gr;
  std::vector<Vector3d> gp;
  for (int f = 0; f < std::min(m.frame_count(), clip.frame_count()); ++f) {
    skeleton_pose(clip, f, gr, gp);
    const Vertices j = smpl_joints(m, f);
    for (int c = 1; c < kSmplJointCount; ++c) {
      const int p = kSmplParents[c];
      if (!one_child(p) || src[c] < 0 || src[p] < 0) continue;
      a.worst_bone = std::max(a.worst_bone, angle_deg(Vector3d(j.row(c) - j.row(p)), gp[src[c]] - gp[src[p]]));
    }
    forward_kinematics(body().parents, body().rest_joints(), m.frames[f], g);
    for (int k = 0; k < kSiteCount; ++k) {
      const int s = kSiteOrientationJoints[k];
      const Eigen::Matrix3d offset = gr[src[s]].transpose() * g.rotations[s];
      if (f == 0) offset0[k] = offset;
      a.worst_site_turn = std::max(
          a.worst_site_turn, Eigen::AngleAxisd(offset0[k].transpose() * offset).angle() * 180.0 / std::numbers::pi);
    }
    const double low = skinner.skin(m.frames[f]).col(1).minCoeff();
    a.lowest = std::min(a.lowest, low);
    a.highest_low = std::max(a.highest_low, low);
  }
  return a;
}

TEST(MocapData, ReallusionWalkFollowsTheSourceBonesAndFloor) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: the Reallusion walk check needs it";
  const std::string path = data + "/mocap/cmu-iclone/002_01.bvh";  // subject 2, trial 1: "walk"
  const SkeletonClip clip = read_bvh(path);
  const RetargetMap map = shipped_retarget_map("reallusion-cc");
  RetargetReport r;
  const Motion m = retarget_to_smpl(clip, map, body(), {}, &r);
  EXPECT_EQ(r.rest, "none");
  const SourceAgreement a = agreement_with_source(clip, map, m);
  EXPECT_LT(a.worst_bone, 10.0);
  // IMU orientations follow the source's bone rotations: SMPL's global rotation of each site joint
  // stays a fixed offset from the source joint's (up to the small turn that aligns bone directions).
  EXPECT_LT(a.worst_site_turn, 5.0);
  // Feet on the floor: never more than 5 cm below it, and down to within 5 cm of it at every step.
  EXPECT_GT(a.lowest, -0.05);
  EXPECT_LT(a.highest_low, 0.05);
  std::cout << "worst bone direction " << a.worst_bone << "°, worst site-orientation drift " << a.worst_site_turn
            << "°, lowest vertex " << a.lowest << " m, highest lowest vertex " << a.highest_low << " m\n";
}

TEST(BvhReader, PositionChannelsHoldingTheWholeLocalPositionReplaceTheOffset) {
  const std::vector<std::vector<Vector3d>> frames = {test::bandai_standing(), test::bandai_standing(90, 10)};
  for (const bool deltas : {false, true}) {
    SCOPED_TRACE(deltas ? "deltas on the OFFSET" : "whole local positions");
    const SkeletonClip clip = parse_bvh(test::bandai_style_bvh(frames, deltas), "bandai.bvh");
    ASSERT_EQ(clip.frame_count(), 2);
    EXPECT_EQ(clip.joints[1].translation_replaces_offset, !deltas);
    EXPECT_FALSE(clip.joints[0].translation_replaces_offset);  // the root's channels are always added
    std::vector<Eigen::Matrix3d> gr;
    std::vector<Vector3d> gp;
    for (int f = 0; f < 2; ++f) {
      skeleton_pose(clip, f, gr, gp);
      for (std::size_t j = 0; j < test::bandai_joint_names().size(); ++j) {
        const int i = clip.joint_index(test::bandai_joint_names()[j]);
        EXPECT_LT((gp[i] - frames[f][j]).norm(), 1e-3) << "frame " << f << " " << test::bandai_joint_names()[j];
      }
    }
  }
}

TEST(MotionImport, BandaiStyleBvhIsDetectedAndFollowsTheSourceBones) {
  const fs::path dir = test::scratch_dir();
  const std::vector<std::vector<Vector3d>> frames = {test::bandai_standing(), test::bandai_standing(45),
                                                     test::bandai_standing(90, 10)};
  const fs::path p = write(dir, "bandai.bvh", test::bandai_style_bvh(frames));
  MotionImportReport report;
  const Motion m = import_motion(p.string(), body(), {}, &report);
  EXPECT_EQ(report.retarget.map, "bandai-namco");
  EXPECT_EQ(report.retarget.rest, "none");
  EXPECT_EQ(report.retarget.up, 'y');
  EXPECT_DOUBLE_EQ(report.retarget.metres_per_unit, 0.01);
  ASSERT_EQ(m.frame_count(), 3);
  const SkeletonClip clip = read_bvh(p.string());
  const SourceAgreement a = agreement_with_source(clip, shipped_retarget_map("bandai-namco"), m);
  EXPECT_LT(a.worst_bone, 5.0);
  EXPECT_NEAR(a.lowest, 0.0, 0.03);  // standing on the floor
  // The elbow's bend is the source's: 0°, 45°, 90° between the left upper arm and forearm.
  for (int f = 0; f < 3; ++f) {
    const Vertices j = smpl_joints(m, f);
    EXPECT_NEAR(angle_deg(Vector3d(j.row(18) - j.row(16)), Vector3d(j.row(20) - j.row(18))), 45.0 * f, 5.0)
        << "frame " << f;
  }
  // The body moves 10 cm forward (+Z: it faces +Z), scaled to the body's legs.
  EXPECT_NEAR(m.frames[2].translation.z() - m.frames[0].translation.z(), 0.10 * report.retarget.translation_scale,
              1e-3);
}

// Two rigs of one standing person, one with its first spine joint 4 cm further back (rigs put spine
// joints at different depths; with marker calibration, such offsets put HDM05's and CMU's actors at
// −19° … +25° of pelvis pitch): the pelvis follows the hips and the neck, so both give the same pelvis, upright as
// SMPL's rest, although the deep rig's own pelvis → spine bone leans 20° back.
TEST(MotionImport, PelvisFollowsTheTorsoWhereverARigPutsItsSpineJoints) {
  const fs::path dir = test::scratch_dir();
  std::vector<Eigen::Matrix3d> pelvis;
  std::vector<double> offset;
  for (const double depth : {0.0, -4.0}) {
    std::vector<std::vector<Vector3d>> frames = {test::bandai_standing(), test::bandai_standing(45)};
    for (auto& w : frames) w[2].z() += depth;  // "Spine", 11 cm above "Hips"
    const fs::path p =
        write(dir, "rig" + std::to_string(static_cast<int>(-depth)) + ".bvh", test::bandai_style_bvh(frames));
    MotionImportReport report;
    const Motion m = import_motion(p.string(), body(), {}, &report);
    ASSERT_EQ(m.frame_count(), 2);
    pelvis.push_back(m.frames[0].rotations[0]);
    offset.push_back(report.retarget.pelvis_offset_deg);
    // Facing +Z and upright: within the ~3° between SMPL's rest torso line (hips' midpoint → neck) and
    // the source's vertical one.
    EXPECT_LT(Eigen::AngleAxisd(pelvis.back()).angle() * 180.0 / std::numbers::pi, 4.0) << "spine depth " << depth;
  }
  EXPECT_LT(Eigen::AngleAxisd(pelvis[0].transpose() * pelvis[1]).angle() * 180.0 / std::numbers::pi, 1.0);
  EXPECT_GT(offset[1], offset[0] + 2.0);  // the deep rig's source-derived pelvis needed the larger turn
}

// Bandai-Namco dataset-2 (unpacked by scripts/setup.sh into build/data/): a walk, a run, a wave and a raise
// follow their source's bones with the feet on the floor.
TEST(MocapData, BandaiNamcoClipsFollowTheSourceBonesAndFloor) {
  const fs::path dir = fs::path(IMUPOSER_SOURCE_DIR) / "build/data/dataset/Bandai-Namco-Research-Motiondataset-2/data";
  if (!fs::is_directory(dir))
    GTEST_SKIP() << dir << " is absent: scripts/setup.sh unpacks ../shared/data/mocap/bandai-namco-2 there";
  // The highest per-frame lowest vertex: a foot within 5 cm of the floor on every frame, except for the
  // run's flight phases (both feet off the ground: up to 20 cm).
  const std::vector<std::pair<std::string, double>> clips = {{"dataset-2_walk_normal_001", 0.05},
                                                             {"dataset-2_run_active_001", 0.20},
                                                             {"dataset-2_wave-left-hand_normal_001", 0.05},
                                                             {"dataset-2_raise-up-both-hands_normal_001", 0.05}};
  for (const auto& [name, highest_low] : clips) {
    SCOPED_TRACE(name);
    const SkeletonClip clip = read_bvh((dir / (name + ".bvh")).string());
    MotionImportReport r;
    const Motion m = import_motion((dir / (name + ".bvh")).string(), body(), {}, &r);
    EXPECT_EQ(r.retarget.map, "bandai-namco");
    EXPECT_EQ(r.retarget.rest, "none");
    EXPECT_DOUBLE_EQ(r.retarget.metres_per_unit, 0.01);
    const SourceAgreement a = agreement_with_source(clip, shipped_retarget_map("bandai-namco"), m);
    EXPECT_LT(a.worst_bone, 10.0);
    EXPECT_LT(a.worst_site_turn, 5.0);
    EXPECT_GT(a.lowest, -0.05);
    EXPECT_LT(a.highest_low, highest_low);
    std::cout << name << ": worst bone direction " << a.worst_bone << "°, site drift " << a.worst_site_turn
              << "°, lowest vertex " << a.lowest << " m, highest lowest vertex " << a.highest_low << " m\n";
  }
}

}  // namespace
}  // namespace imuposer
