// Hand-written motion files shared by the import tests, the CLI tests and the fuzz seeds
// (write_test_motions.cpp): a CMU-named BVH skeleton, a Bandai-Namco-style BVH and an HDM05-like ASF/AMC pair,
// authored here.
#pragma once
#include <Eigen/Geometry>

#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace imuposer::test {

// A T-pose skeleton with CMU-BVH (cgspeed) names (23 joints), in centimetres, Z up, facing −Y.
inline std::string cmu_bvh_hierarchy() {
  return R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 95
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg { OFFSET 9 0 -5 CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg { OFFSET 0 0 -42 CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot { OFFSET 0 0 -40 CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftToeBase { OFFSET 0 -13 -6 CHANNELS 3 Zrotation Xrotation Yrotation
          End Site { OFFSET 0 -4 0 } } } } }
  JOINT RightUpLeg { OFFSET -9 0 -5 CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightLeg { OFFSET 0 0 -42 CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightFoot { OFFSET 0 0 -40 CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightToeBase { OFFSET 0 -13 -6 CHANNELS 3 Zrotation Xrotation Yrotation
          End Site { OFFSET 0 -4 0 } } } } }
  JOINT LowerBack { OFFSET 0 0 10 CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Spine { OFFSET 0 0 13 CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Spine1 { OFFSET 0 0 8 CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT Neck { OFFSET 0 0 20 CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT Head { OFFSET 0 0 10 CHANNELS 3 Zrotation Xrotation Yrotation
            End Site { OFFSET 0 0 15 } } }
        JOINT LeftShoulder { OFFSET 3 0 15 CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftArm { OFFSET 12 0 2 CHANNELS 3 Zrotation Xrotation Yrotation
            JOINT LeftForeArm { OFFSET 27 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
              JOINT LeftHand { OFFSET 25 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
                JOINT LeftHandIndex1 { OFFSET 8 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
                  End Site { OFFSET 3 0 0 } } } } } }
        JOINT RightShoulder { OFFSET -3 0 15 CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightArm { OFFSET -12 0 2 CHANNELS 3 Zrotation Xrotation Yrotation
            JOINT RightForeArm { OFFSET -27 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
              JOINT RightHand { OFFSET -25 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
                JOINT RightHandIndex1 { OFFSET -8 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
                  End Site { OFFSET -3 0 0 } } } } } } } } }
}
MOTION
)";
}
constexpr int kCmuChannels = 6 + 3 * 23;

// Frame rows: all zero except `set` (channel index → value).
inline std::string frame_rows(int frames, const std::vector<std::pair<int, double>>& set = {}) {
  std::string s;
  for (int f = 0; f < frames; ++f) {
    std::vector<double> v(kCmuChannels, 0.0);
    for (const auto& [i, x] : set) v[i] = x;
    v[0] = f * 1.0;  // walks 1 cm per frame along X
    for (int i = 0; i < kCmuChannels; ++i) s += (i ? " " : "") + std::to_string(v[i]);
    s += "\n";
  }
  return s;
}

inline std::string cmu_bvh(int frames, const std::string& rows, double frame_time = 0.01) {
  return cmu_bvh_hierarchy() + "Frames: " + std::to_string(frames) + "\nFrame Time: " + std::to_string(frame_time) +
         "\n" + rows;
}

// HDM05-like ASF with CMU names: the skeleton of the real files, shortened to what SMPL needs.
inline std::string small_asf() {
  std::string s =
      "# test\r\n:version 1.10\r\n:name VICON\r\n:units\r\n  mass 1.0\r\n  length 0.45\r\n  angle deg\r\n"
      ":root\r\n   order TX TY TZ RX RY RZ\r\n   axis XYZ\r\n   position 0 0 0\r\n   orientation 0 0 "
      "0\r\n:bonedata\r\n";
  int id = 1;
  auto bone = [&](const std::string& name, const std::string& dir, double len, const std::string& dof) {
    s += "  begin\r\n     id " + std::to_string(id++) + "\r\n     name " + name + "\r\n     direction " + dir +
         "\r\n     length " + std::to_string(len) + "\r\n     axis 0 0 0 XYZ\r\n" +
         (dof.empty() ? "" : "    dof " + dof + "\r\n    limits (-180 180)\r\n") + "  end\r\n";
  };
  for (const char* side : {"l", "r"}) {
    const std::string x = side[0] == 'l' ? "1" : "-1";
    bone(std::string(side) + "hipjoint", x + " -1 0", 1.7, "");
    bone(std::string(side) + "femur", "0 -1 0", 7.4, "rx ry rz");
    bone(std::string(side) + "tibia", "0 -1 0", 7.0, "rx");
    bone(std::string(side) + "foot", "0 -0.4 1", 2.3, "rx rz");
    bone(std::string(side) + "toes", "0 0 1", 1.2, "rx");
    bone(std::string(side) + "clavicle", x + " 0.3 0", 3.5, "ry rz");
    bone(std::string(side) + "humerus", x + " 0 0", 5.0, "rx ry rz");
    bone(std::string(side) + "radius", x + " 0 0", 3.0, "rx");
    bone(std::string(side) + "wrist", x + " 0 0", 1.5, "ry");
    bone(std::string(side) + "hand", x + " 0 0", 1.2, "rx rz");
  }
  bone("lowerback", "0 1 0", 2.2, "rx ry rz");
  bone("upperback", "0 1 0", 2.2, "rx ry rz");
  bone("thorax", "0 1 0", 2.2, "rx ry rz");
  bone("lowerneck", "0 1 0", 1.7, "rx ry rz");
  bone("upperneck", "0 1 0", 1.7, "rx ry rz");
  bone("head", "0 1 0", 1.8, "rx ry rz");
  s += ":hierarchy\r\n  begin\r\n    root lhipjoint rhipjoint lowerback\r\n";
  for (const char* x : {"l", "r"}) {
    const std::string c(x);
    s += "    " + c + "hipjoint " + c + "femur\r\n    " + c + "femur " + c + "tibia\r\n    " + c + "tibia " + c +
         "foot\r\n    " + c + "foot " + c + "toes\r\n    " + c + "clavicle " + c + "humerus\r\n    " + c + "humerus " +
         c + "radius\r\n    " + c + "radius " + c + "wrist\r\n    " + c + "wrist " + c + "hand\r\n";
  }
  s += "    lowerback upperback\r\n    upperback thorax\r\n    thorax lowerneck lclavicle rclavicle\r\n    lowerneck "
       "upperneck\r\n    upperneck head\r\n  end\r\n";
  return s;
}

// AMC frames: every dof bone zero except `lfemur_rx` on the left femur; root at height 17 units.
inline std::string small_amc(int frames, double lfemur_rx = 0) {
  std::string s = "#!OML:ASF HDM_xx.asf\r\n:FULLY-SPECIFIED\r\n:DEGREES\r\n";
  for (int f = 1; f <= frames; ++f) {
    s += std::to_string(f) +
         "\r\nroot 0 17 0 0 0 0\r\nlowerback 0 0 0\r\nupperback 0 0 0\r\nthorax 0 0 0\r\nlowerneck 0 0 0\r\nupperneck "
         "0 0 0\r\nhead 0 0 0\r\n";
    for (const char* x : {"l", "r"}) {
      const std::string c(x);
      s += c + "clavicle 0 0\r\n" + c + "humerus 0 0 0\r\n" + c + "radius 0\r\n" + c + "wrist 0\r\n" + c +
           "hand 0 0\r\n" + c + "femur " + std::to_string(c == "l" ? lfemur_rx : 0.0) + " 0 0\r\n" + c + "tibia 0\r\n" +
           c + "foot 0 0\r\n" + c + "toes 0\r\n";
    }
  }
  return s;
}

// A BVH in Bandai-Namco's conventions (assets/maps/bandai-namco.json): root joint_Root at the origin,
// every joint with 6 channels (Xposition Yposition Zposition Zrotation Xrotation Yrotation), the
// position channels holding the joint's whole local position (= its OFFSET), every bone along its
// joint's local +X, centimetres, Y up, no T-pose frame. `world(f)` gives frame f's joint positions
// (cm, in the order of bandai_joint_names(), then the five end sites: head, hands, toes); each
// joint's global rotation is the smallest turn of +X onto its bone. `deltas`: write the position
// channels as deltas on the OFFSET instead (MakeHuman's convention; zero at rest).
inline const std::vector<std::string>& bandai_joint_names() {
  static const std::vector<std::string> names = {
      "joint_Root", "Hips",       "Spine",      "Chest",      "Neck",       "Head",       "Shoulder_L", "UpperArm_L",
      "LowerArm_L", "Hand_L",     "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L", "LowerLeg_L",
      "Foot_L",     "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
  return names;
}
// Parent of each joint (−1 root) and of each end site (indices 22–26 → Head, Hand_L, Hand_R, Toes_L, Toes_R).
inline const std::vector<int>& bandai_parents() {
  static const std::vector<int> p = {-1, 0, 1, 2, 3, 4, 3, 6, 7, 8, 3, 10, 11, 12, 1, 14, 15, 16, 1, 18, 19, 20,
                                     5,  9, 13, 17, 21};
  return p;
}
// A standing pose facing +Z (the person's left at +X), arms down, cm; `bend` turns the left forearm
// forward by that many degrees about the elbow, `forward` moves the whole body along +Z.
inline std::vector<Eigen::Vector3d> bandai_standing(double bend = 0, double forward = 0) {
  using V = Eigen::Vector3d;
  std::vector<V> w = {{0, 0, 0},     {0, 95, 0},      {0, 106, 0},    {0, 121, 0},   {0, 140, 0},   {0, 150, 0},
                      {3, 136, 0},   {17, 135, 0},    {20, 107, 0},   {22, 82, 0},   {-3, 136, 0},  {-17, 135, 0},
                      {-20, 107, 0}, {-22, 82, 0},    {9, 91, 0},     {9.5, 50, 1},  {10, 9, 0},    {10, 2, 12},
                      {-9, 91, 0},   {-9.5, 50, 1},   {-10, 9, 0},    {-10, 2, 12},  {0, 166, 1},   {23, 72, 0},
                      {-23, 72, 0},  {10, 1, 19},     {-10, 1, 19}};
  const Eigen::Matrix3d r = Eigen::AngleAxisd(-bend * std::numbers::pi / 180, V::UnitX()).toRotationMatrix();
  for (const int j : {9, 23}) w[j] = w[8] + r * (w[j] - w[8]);  // the hand and its end site about the elbow
  for (std::size_t j = 1; j < w.size(); ++j) w[j].z() += forward;
  return w;
}
inline std::string bandai_style_bvh(const std::vector<std::vector<Eigen::Vector3d>>& frames, bool deltas = false) {
  const auto& names = bandai_joint_names();
  const auto& parent = bandai_parents();
  const int n = static_cast<int>(names.size());
  // The bone of joint j runs to its first child (joint or end site).
  auto child = [&](int j) {
    for (std::size_t c = 0; c < parent.size(); ++c)
      if (parent[c] == j) return static_cast<int>(c);
    return -1;
  };
  auto rotations = [&](const std::vector<Eigen::Vector3d>& w) {
    std::vector<Eigen::Matrix3d> g(n, Eigen::Matrix3d::Identity());
    for (int j = 1; j < n; ++j)
      g[j] = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), w[child(j)] - w[j]).toRotationMatrix();
    return g;
  };
  auto local_offset = [&](const std::vector<Eigen::Vector3d>& w, const std::vector<Eigen::Matrix3d>& g, int c) {
    const int p = parent[c];
    return Eigen::Vector3d(g[p].transpose() * (w[c] - w[p]));
  };
  const std::vector<Eigen::Matrix3d> g0 = rotations(frames[0]);
  auto vec = [](const Eigen::Vector3d& v) {
    char b[96];
    std::snprintf(b, sizeof b, "%.6f %.6f %.6f", v.x(), v.y(), v.z());
    return std::string(b);
  };
  std::string s = "HIERARCHY\n";
  std::function<void(int, int)> emit = [&](int j, int depth) {
    const std::string ind(depth, '\t');
    const bool end = j >= n;
    s += ind + (end ? std::string("End Site") : (j == 0 ? "ROOT " : "JOINT ") + names[j]) + "\n" + ind + "{\n";
    s += ind + "\tOFFSET " + (j == 0 ? vec(Eigen::Vector3d::Zero()) : vec(local_offset(frames[0], g0, j))) + "\n";
    if (!end) s += ind + "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    for (std::size_t c = 0; c < parent.size(); ++c)
      if (parent[c] == j) emit(static_cast<int>(c), depth + 1);
    s += ind + "}\n";
  };
  emit(0, 0);
  s += "MOTION\nFrames: " + std::to_string(frames.size()) + "\nFrame Time: 0.033333\n";
  for (const auto& w : frames) {
    const std::vector<Eigen::Matrix3d> g = rotations(w);
    std::string row;
    for (int j = 0; j < n; ++j) {
      Eigen::Vector3d position = j == 0 ? Eigen::Vector3d::Zero() : local_offset(w, g, j);
      if (deltas && j > 0) position -= local_offset(frames[0], g0, j);
      const Eigen::Matrix3d local = j == 0 ? g[0] : Eigen::Matrix3d(g[parent[j]].transpose() * g[j]);
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1) * 180.0 / std::numbers::pi;  // Rz·Rx·Ry
      row += vec(position) + " " + vec(zxy) + " ";
    }
    row.back() = '\n';
    s += row;
  }
  return s;
}

// The CLI tests' and fuzzers' BVH: the T-pose frame, then a posed frame with one NaN value, at 60 Hz.
inline std::string cmu_tpose_bvh() {
  std::string posed = frame_rows(1, {{7, 60.0}, {3, 10.0}});
  posed.replace(posed.rfind(' ') + 1, std::string::npos, "nan\n");
  return cmu_bvh(2, frame_rows(1) + posed, 0.016667);
}

}  // namespace imuposer::test
