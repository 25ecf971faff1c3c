#include "imuposer/body/makehuman_import.h"

#include <gtest/gtest.h>

#include "imuposer/body/skinning.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"
#include "test_support.h"

namespace imuposer {
namespace {

std::string makehuman_dir() {
  const std::string d = test::shared_data_dir();
  return d.empty() ? d : d + "/makehuman";
}

class MakeHuman : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!makehuman_dir().empty()) body_ = new BodyModel(import_makehuman(makehuman_dir()));
  }
  static void TearDownTestSuite() { delete body_; }
  void SetUp() override {
    if (!body_) GTEST_SKIP() << "shared data absent (" IMUPOSER_SHARED_DATA_DIR "/makehuman): MakeHuman tests skipped";
  }
  static BodyModel* body_;
};
BodyModel* MakeHuman::body_ = nullptr;

TEST_F(MakeHuman, ConvertsToTwentyFourJointsOfAdultHeight) {
  const BodyModel& b = *body_;
  EXPECT_EQ(b.joint_count(), 24);
  EXPECT_GT(b.height(), 1.5);
  EXPECT_LT(b.height(), 1.95);
  EXPECT_GT(b.vertex_count(), 13000);  // the `body` group only, no helpers
  EXPECT_LT(b.vertex_count(), 14000);
  for (int v = 0; v < b.vertex_count(); ++v)
    EXPECT_NEAR(Eigen::RowVectorXd(b.skinning_weights.row(v)).sum(), 1.0, 1e-9);
  EXPECT_GE(b.shape_count(), 4);
  EXPECT_EQ(b.shape_names.size(), static_cast<std::size_t>(b.shape_count()));
}

TEST_F(MakeHuman, StandsInSmplsRestPose) {
  const Vertices J = body_->rest_joints();
  for (int side = 0; side < 2; ++side) {
    // Arms horizontal and straight: shoulder, elbow, wrist, hand at one height along ±X.
    for (int j : {18, 20, 22}) EXPECT_NEAR(J(j + side, 1), J(16 + side, 1), 0.01) << kSmplJointNames[j + side];
    for (int j : {18, 20, 22}) EXPECT_NEAR(J(j + side, 2), J(16 + side, 2), 0.01) << kSmplJointNames[j + side];
    // Legs straight down.
    for (int j : {4, 7}) EXPECT_NEAR(J(j + side, 0), J(1 + side, 0), 0.01) << kSmplJointNames[j + side];
  }
  EXPECT_GT(J(20, 0), 0.5);      // left is +X
  EXPECT_GT(J(10, 2), J(7, 2));  // toes point forward (+Z)
}

TEST_F(MakeHuman, ElbowBendMovesOnlyTheForearmAndHandSide) {
  const BodyModel& b = *body_;
  Pose p = identity_pose(24);
  p.rotations[18] = axis_angle_to_matrix(Eigen::Vector3d(0, -1.2, 0));
  const Vertices v = Skinner(b).skin(p);
  const Vertices J = b.rest_joints();
  int moved = 0;
  for (int i = 0; i < b.vertex_count(); ++i)
    if ((v.row(i) - b.v_template.row(i)).norm() > 1e-6) {
      ++moved;
      EXPECT_GT(b.v_template(i, 0), J(16, 0)) << "vertex " << i << " moved but is not on the left arm";
    }
  EXPECT_GT(moved, 300);
}

TEST_F(MakeHuman, ShapeTargetsChangeTheBody) {
  Eigen::VectorXd betas = Eigen::VectorXd::Zero(body_->shape_count());
  int tall = -1;
  for (int k = 0; k < body_->shape_count(); ++k)
    if (body_->shape_names[k].find("maxheight") != std::string::npos) tall = k;
  ASSERT_GE(tall, 0);
  betas[tall] = 1.0;
  const Vertices v = body_->shaped_vertices(betas);
  EXPECT_GT(v.col(1).maxCoeff() - v.col(1).minCoeff(), body_->height() + 0.03);
}

TEST(MakeHumanErrors, MissingFolderOrFilesAreNamed) {
  const auto dir = test::scratch_dir();
  try {
    import_makehuman((dir / "absent").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent: no such folder"), std::string::npos);
  }
  try {
    import_makehuman(dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base.obj: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace imuposer
