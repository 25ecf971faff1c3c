#include "imuposer/body/pose_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {

class PoseFile : public ::testing::Test {
 protected:
  BodyModel body = load_default_body();
  std::string error_of(const std::string& text) {
    try {
      parse_pose_json(text, body, "pose.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(PoseFile, ReadsNamedJointsAndTranslation) {
  const Pose p = parse_pose_json(R"({"joints": {"left_elbow": [0, -1.2, 0]}, "translation": [1, 2, 3]})", body, "t");
  EXPECT_TRUE(p.rotations[18].isApprox(axis_angle_to_matrix(Eigen::Vector3d(0, -1.2, 0)), 1e-12));
  EXPECT_TRUE(p.rotations[0].isIdentity(0));
  EXPECT_EQ(p.translation, Eigen::Vector3d(1, 2, 3));
}

TEST_F(PoseFile, ReadsFullPosesNestedOrFlat) {
  std::string nested = "{\"pose\": [", flat = "{\"pose\": [";
  for (int j = 0; j < 24; ++j) {
    nested += std::string(j ? "," : "") + "[0.01, 0, " + std::to_string(0.01 * j) + "]";
    flat += std::string(j ? "," : "") + "0.01, 0, " + std::to_string(0.01 * j);
  }
  nested += "]}";
  flat += "]}";
  const Pose a = parse_pose_json(nested, body, "t"), b = parse_pose_json(flat, body, "t");
  for (int j = 0; j < 24; ++j) EXPECT_TRUE(a.rotations[j].isApprox(b.rotations[j], 1e-12));
  EXPECT_TRUE(a.rotations[23].isApprox(axis_angle_to_matrix(Eigen::Vector3d(0.01, 0, 0.23)), 1e-9));
}

TEST_F(PoseFile, BadPosesGiveOneLineErrors) {
  std::string j23 = "{\"pose\": [";
  for (int j = 0; j < 23; ++j) j23 += std::string(j ? "," : "") + "[0, 0, 0]";
  j23 += "]}";
  EXPECT_NE(error_of(j23).find("pose.json:pose: has 23 joints (expected 24 joints"), std::string::npos)
      << error_of(j23);
  EXPECT_NE(error_of(R"({"joints": {"left_elbo": [0, 0, 0]}})").find("unknown joint 'left_elbo'"), std::string::npos);
  EXPECT_NE(error_of(R"({"joints": {"head": [0, 0]}})").find("pose.json:joints:head: expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"joints": {"head": [0, 1e999, 0]}})").find("pose.json"), std::string::npos);
  EXPECT_NE(error_of(R"({"joints": {"head": [0, NaN, 0]}})").find("pose.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"translation": [0, 0, 0]})").find("expected a \"joints\" or \"pose\" field"),
            std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected a JSON object"), std::string::npos);
  EXPECT_THROW(read_pose_file("/nonexistent/pose.json", body), InputError);
}

TEST_F(PoseFile, TheSampleBentPoseLoads) {
  const Pose p = read_pose_file(std::string(IMUPOSER_SOURCE_DIR) + "/samples/poses/bent.json", body);
  EXPECT_FALSE(p.rotations[18].isIdentity(1e-6));
}

}  // namespace
}  // namespace imuposer
