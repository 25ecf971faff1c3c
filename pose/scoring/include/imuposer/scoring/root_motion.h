// Root motion (issue 31): where the body goes, not only how it bends.
//
// Contact points: the balls of the feet (SMPL joints left_foot 10 and right_foot 11), which stay put from
// mid-stance to push-off.
// Labels of a motion in world space (its own translation; training targets and the metrics' contacts):
//   floor    the clip's 5th percentile of both balls' heights (a mocap floor need not be at y = 0)
//   contact  a ball's speed (central difference) below kContactSpeed and its height above the floor below
//            kContactHeight (both low: a jump's apex is slow but high, a swing is low but fast)
//   velocity the root translation's backward difference × fps (the first frame: forward), turned into the
//            heading frame of that frame's pelvis (facing_angle, heading.h): v_world = R_y(θ) v_heading; a step
//            faster than kMaxRootSpeed is a cut in the recording, not motion (CMU's BVH files start with a
//            T-pose frame metres away from the take), and is labelled 0
// Fusion (RootTracker, per frame, causal: the same online and offline): the horizontal step is the contact
// ball's step undone (the foot stays put: Δq = −(b_k(t) − b_k(t−1)), b from forward kinematics of the
// predicted pose at the origin, k the likelier foot), blended by w = clamp((c_k − kFootLockFrom) / (1 −
// kFootLockFrom), 0, 1) with the regressed velocity's step R_y(θ) v / fps; the height puts the lowest foot vertex
// (vertices skinned mostly to the ankles and feet) on the floor y = 0. kFootLockFrom = 0.9 was chosen on the
// validation clips (docs/accuracy.md, "Root translation"): the foot step follows the predicted pose, whose feet
// jitter online, so pinning a foot pays only when the contact is near certain (online, 1/2/3 devices: from 0.5
// the 5 s drift was 33/28/28 % of standing still against 26/26/25 %; the velocity alone drifted 25/22/21 % but
// slid the feet 73/65/62 cm/s against 59/51/48).
#pragma once
#include <Eigen/Core>

#include <array>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/body/pose.h"
#include "imuposer/body/skinning.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer {

constexpr double kContactSpeed = 0.4;        // m/s
constexpr double kContactHeight = 0.06;      // m above the clip's floor
constexpr int kContactJoints[2] = {10, 11};  // left, right ball of the foot
constexpr double kMaxRootSpeed = 12.0;       // m/s: faster root steps are cuts (above)
constexpr double kFootLockFrom = 0.9;        // contact probability from which the foot step takes over (above)

// Per frame, whether the root's step into it (from the frame before) is a cut (above); frame 0: false.
std::vector<bool> root_cuts(const std::vector<Pose>& frames, double fps);
// The first frame after a motion's last cut (0 without one): where its take starts.
int take_start(const std::vector<Pose>& frames, double fps);
// Each frame's root translation.
std::vector<Eigen::Vector3d> root_positions(const Motion& motion);

// Each ball's world position per frame (metres).
struct FootTracks {
  std::vector<Eigen::Vector3d> ball[2];
};
// Forward kinematics of `frames` (local rotations + translation) on `body`'s rest skeleton.
FootTracks foot_tracks(const BodyModel& body, const std::vector<Pose>& frames);
// The floor under the tracks (above); 0 for no frames.
double floor_height(const FootTracks& tracks);
// Per frame, left and right contact (above), `fps` the tracks' rate; std::invalid_argument when the two tracks
// differ in length.
std::vector<std::array<bool, 2>> foot_contacts(const FootTracks& tracks, double fps);

// Frames × 5 (model_input.h's root layout; contacts 0 or 1) of a world-space motion at `fps`.
ModelMatrix root_motion_labels(const BodyModel& body, const std::vector<Pose>& frames, double fps);

// The vertices skinned mostly (weights > 0.5 together) to the ankles and feet (7, 8, 10, 11).
std::vector<int> foot_vertices(const BodyModel& body);

// The floor under a world-space motion's feet: the 5th percentile over frames of its lowest foot vertex (metres);
// 0 for no frames. World-mode videos stand the truth on y = 0 with it, as RootTracker stands the prediction.
double foot_floor(const BodyModel& body, const std::vector<Pose>& frames);

// Whether a motion travels at all: some frame's translation more than 1 mm from the first's (a pose-only model's
// predictions have none: world mode is for the others).
bool has_root_translation(const Motion& motion);

class RootTracker {
 public:
  explicit RootTracker(const BodyModel& body, double fps = kModelFps);
  // The next frame's root translation (world, metres; the first frame starts at x = z = 0) from its predicted
  // local rotations (`pose.translation` is not read) and its 5 root-motion outputs.
  Eigen::Vector3d step(const Pose& pose, const float* root_output);
  // The next frame starts a new run at the current position (no step from the frame before: after a gap).
  void restart();

 private:
  const BodyModel& body_;
  double fps_;
  Vertices rest_joints_;
  SubsetSkinner feet_;
  bool started_ = false;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 2> last_ball_;
  Vertices skinned_;
  GlobalPose global_;
};

// RootTracker over a whole sequence: `poses` (frames) and `root` (at least frames × 5) → each frame's translation;
// std::invalid_argument when `root` has fewer rows or another width.
std::vector<Eigen::Vector3d> track_root(const BodyModel& body, const std::vector<Pose>& poses, const ModelMatrix& root,
                                        double fps = kModelFps);

}  // namespace imuposer
