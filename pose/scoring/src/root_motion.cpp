#include "imuposer/scoring/root_motion.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/motion/heading.h"

namespace imuposer {

namespace {
Eigen::Matrix3d turn_y(double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
}  // namespace

FootTracks foot_tracks(const BodyModel& body, const std::vector<Pose>& frames) {
  FootTracks t;
  const Vertices rest = body.rest_joints();
  GlobalPose g;
  for (const Pose& p : frames) {
    forward_kinematics(body.parents, rest, p, g);
    for (int k = 0; k < 2; ++k) t.ball[k].push_back(g.joints.row(kContactJoints[k]).transpose());
  }
  return t;
}

double floor_height(const FootTracks& t) {
  std::vector<double> h;
  for (const auto& b : t.ball)
    for (const Eigen::Vector3d& p : b) h.push_back(p.y());
  if (h.empty()) return 0;
  const auto at = h.begin() + static_cast<long>(0.05 * static_cast<double>(h.size() - 1));
  std::nth_element(h.begin(), at, h.end());
  return *at;
}

std::vector<std::array<bool, 2>> foot_contacts(const FootTracks& t, double fps) {
  const std::size_t n = t.ball[0].size();
  if (t.ball[1].size() != n) throw std::invalid_argument("foot_contacts: the two feet's tracks differ in length");
  const double floor = floor_height(t);
  std::vector<std::array<bool, 2>> c(n, {false, false});
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 2; ++k) {
      const std::vector<Eigen::Vector3d>& b = t.ball[k];
      const std::size_t a = f == 0 ? 0 : f - 1, z = f + 1 < n ? f + 1 : f;
      const double speed = z > a ? (b[z] - b[a]).norm() * fps / static_cast<double>(z - a) : 0.0;
      c[f][static_cast<std::size_t>(k)] = speed < kContactSpeed && b[f].y() - floor < kContactHeight;
    }
  return c;
}

std::vector<bool> root_cuts(const std::vector<Pose>& frames, double fps) {
  std::vector<bool> cut(frames.size(), false);
  for (std::size_t f = 1; f < frames.size(); ++f)
    cut[f] = (frames[f].translation - frames[f - 1].translation).norm() * fps > kMaxRootSpeed;
  return cut;
}

int take_start(const std::vector<Pose>& frames, double fps) {
  const std::vector<bool> cut = root_cuts(frames, fps);
  int start = 0;
  for (std::size_t f = 0; f < cut.size(); ++f)
    if (cut[f]) start = static_cast<int>(f);
  return start;
}

std::vector<Eigen::Vector3d> root_positions(const Motion& motion) {
  std::vector<Eigen::Vector3d> t;
  t.reserve(motion.frames.size());
  for (const Pose& p : motion.frames) t.push_back(p.translation);
  return t;
}

ModelMatrix root_motion_labels(const BodyModel& body, const std::vector<Pose>& frames, double fps) {
  const auto n = static_cast<Eigen::Index>(frames.size());
  ModelMatrix out = ModelMatrix::Zero(n, kRootOutputWidth);
  const std::vector<std::array<bool, 2>> contact = foot_contacts(foot_tracks(body, frames), fps);
  const std::vector<bool> cut = root_cuts(frames, fps);
  for (Eigen::Index f = 0; f < n; ++f) {
    out(f, 0) = contact[static_cast<std::size_t>(f)][0] ? 1.0f : 0.0f;
    out(f, 1) = contact[static_cast<std::size_t>(f)][1] ? 1.0f : 0.0f;
    if (n < 2) continue;
    const Eigen::Index a = f == 0 ? 0 : f - 1, b = f == 0 ? 1 : f;
    if (cut[static_cast<std::size_t>(b)]) continue;
    const Eigen::Vector3d v =
        (frames[static_cast<std::size_t>(b)].translation - frames[static_cast<std::size_t>(a)].translation) * fps;
    const Eigen::Vector3d h = turn_y(-facing_angle(frames[static_cast<std::size_t>(f)].rotations[0])) * v;
    for (int c = 0; c < 3; ++c) out(f, 2 + c) = static_cast<float>(h[c]);
  }
  return out;
}

std::vector<int> foot_vertices(const BodyModel& body) {
  std::vector<double> w(static_cast<std::size_t>(body.vertex_count()), 0.0);
  for (int k = 0; k < body.skinning_weights.outerSize(); ++k)
    for (SparseRows::InnerIterator it(body.skinning_weights, k); it; ++it)
      if (it.col() == 7 || it.col() == 8 || it.col() == 10 || it.col() == 11)
        w[static_cast<std::size_t>(it.row())] += it.value();
  std::vector<int> ids;
  for (std::size_t v = 0; v < w.size(); ++v)
    if (w[v] > 0.5) ids.push_back(static_cast<int>(v));
  return ids;
}

double foot_floor(const BodyModel& body, const std::vector<Pose>& frames) {
  if (frames.empty()) return 0;
  const SubsetSkinner feet(body, foot_vertices(body));
  Vertices v;
  GlobalPose g;
  std::vector<double> low;
  for (const Pose& p : frames) {
    feet.skin(p, v, g);
    low.push_back(v.rows() > 0 ? v.col(1).minCoeff() : p.translation.y());
  }
  const auto at = low.begin() + static_cast<long>(0.05 * static_cast<double>(low.size() - 1));
  std::nth_element(low.begin(), at, low.end());
  return *at;
}

bool has_root_translation(const Motion& m) {
  for (const Pose& p : m.frames)
    if ((p.translation - m.frames[0].translation).norm() > 1e-3) return true;
  return false;
}

RootTracker::RootTracker(const BodyModel& body, double fps)
    : body_(body), fps_(fps), rest_joints_(body.rest_joints()), feet_(body, foot_vertices(body)) {}

void RootTracker::restart() {
  started_ = false;
}

Eigen::Vector3d RootTracker::step(const Pose& pose, const float* r) {
  Pose at_origin = pose;
  at_origin.translation.setZero();
  feet_.skin(at_origin, skinned_, global_);
  std::array<Eigen::Vector3d, 2> ball;
  for (int k = 0; k < 2; ++k) ball[static_cast<std::size_t>(k)] = global_.joints.row(kContactJoints[k]).transpose();
  if (started_) {
    const int k = r[1] > r[0] ? 1 : 0;
    const double w = std::clamp((static_cast<double>(r[k]) - kFootLockFrom) / (1.0 - kFootLockFrom), 0.0, 1.0);
    Eigen::Vector3d foot_step = -(ball[static_cast<std::size_t>(k)] - last_ball_[static_cast<std::size_t>(k)]);
    const Eigen::Vector3d v(r[2], r[3], r[4]);
    Eigen::Vector3d velocity_step = turn_y(facing_angle(global_.rotations[0])) * v / fps_;
    Eigen::Vector3d d = w * foot_step + (1 - w) * velocity_step;
    position_.x() += d.x();
    position_.z() += d.z();
  }
  started_ = true;
  last_ball_ = ball;
  position_.y() = skinned_.rows() > 0 ? -skinned_.col(1).minCoeff() : 0.0;
  return position_;
}

std::vector<Eigen::Vector3d> track_root(const BodyModel& body, const std::vector<Pose>& poses, const ModelMatrix& root,
                                        double fps) {
  if (root.cols() != kRootOutputWidth || root.rows() < static_cast<Eigen::Index>(poses.size()))
    throw std::invalid_argument("track_root: " + std::to_string(poses.size()) + " poses but root outputs " +
                                std::to_string(root.rows()) + " x " + std::to_string(root.cols()));
  RootTracker tracker(body, fps);
  std::vector<Eigen::Vector3d> out;
  out.reserve(poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f)
    out.push_back(tracker.step(poses[f], root.row(static_cast<Eigen::Index>(f)).data()));
  return out;
}

}  // namespace imuposer
