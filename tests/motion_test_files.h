// Hand-written motion files shared by the import tests, the CLI tests and the fuzz seeds
// (write_test_motions.cpp): a CMU-named BVH skeleton and an HDM05-like ASF/AMC pair, authored here.
#pragma once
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
  return cmu_bvh_hierarchy() + "Frames: " + std::to_string(frames) + "\nFrame Time: " + std::to_string(frame_time) + "\n" + rows;
}

// HDM05-like ASF with CMU names: the skeleton of the real files, shortened to what SMPL needs.
inline std::string small_asf() {
  std::string s = "# test\r\n:version 1.10\r\n:name VICON\r\n:units\r\n  mass 1.0\r\n  length 0.45\r\n  angle deg\r\n"
                  ":root\r\n   order TX TY TZ RX RY RZ\r\n   axis XYZ\r\n   position 0 0 0\r\n   orientation 0 0 0\r\n:bonedata\r\n";
  int id = 1;
  auto bone = [&](const std::string& name, const std::string& dir, double len, const std::string& dof) {
    s += "  begin\r\n     id " + std::to_string(id++) + "\r\n     name " + name + "\r\n     direction " + dir + "\r\n     length " +
         std::to_string(len) + "\r\n     axis 0 0 0 XYZ\r\n" + (dof.empty() ? "" : "    dof " + dof + "\r\n    limits (-180 180)\r\n") + "  end\r\n";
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
    s += "    " + c + "hipjoint " + c + "femur\r\n    " + c + "femur " + c + "tibia\r\n    " + c + "tibia " + c + "foot\r\n    " + c +
         "foot " + c + "toes\r\n    " + c + "clavicle " + c + "humerus\r\n    " + c + "humerus " + c + "radius\r\n    " + c +
         "radius " + c + "wrist\r\n    " + c + "wrist " + c + "hand\r\n";
  }
  s += "    lowerback upperback\r\n    upperback thorax\r\n    thorax lowerneck lclavicle rclavicle\r\n    lowerneck upperneck\r\n    upperneck head\r\n  end\r\n";
  return s;
}

// AMC frames: every dof bone zero except `lfemur_rx` on the left femur; root at height 17 units.
inline std::string small_amc(int frames, double lfemur_rx = 0) {
  std::string s = "#!OML:ASF HDM_xx.asf\r\n:FULLY-SPECIFIED\r\n:DEGREES\r\n";
  for (int f = 1; f <= frames; ++f) {
    s += std::to_string(f) + "\r\nroot 0 17 0 0 0 0\r\nlowerback 0 0 0\r\nupperback 0 0 0\r\nthorax 0 0 0\r\nlowerneck 0 0 0\r\nupperneck 0 0 0\r\nhead 0 0 0\r\n";
    for (const char* x : {"l", "r"}) {
      const std::string c(x);
      s += c + "clavicle 0 0\r\n" + c + "humerus 0 0 0\r\n" + c + "radius 0\r\n" + c + "wrist 0\r\n" + c + "hand 0 0\r\n" + c + "femur " +
           std::to_string(c == "l" ? lfemur_rx : 0.0) + " 0 0\r\n" + c + "tibia 0\r\n" + c + "foot 0 0\r\n" + c + "toes 0\r\n";
    }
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
