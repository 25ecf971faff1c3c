#include "imuposer/motion/retarget.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/motion/motion.h"

namespace imuposer {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr int J = kSmplJointCount;
constexpr double kTposeToleranceDeg = 30;
constexpr double kTiny = 1e-9;
// Joints whose bone (to their one child) is turned onto the source's direction when retargeting from a
// rest pose: the limbs, so that hands, feet and the IMU sites land where the source's do. The spine,
// neck and head keep B_j = G_j(t) · G_j(rest)⁻¹: a source's straight T-pose spine stands for SMPL's
// curved rest spine (rigs put spine joints at different depths, so their directions do not compare).
// Without a rest pose every joint with one child is turned.
constexpr std::array<bool, kSmplJointCount> kLimbJoint = {false, true,  true,  false, true,  true, false, true,
                                                          true,  false, false, false, false, true, true,  false,
                                                          true,  true,  true,  true,  true,  true, false, false};

// Source joints standing for each SMPL joint, evaluated at every frame (file units and axes).
struct Mapped {
  std::vector<Matrix3d> rotations;  // frame-major, F × 24 (identity where unmapped)
  std::vector<Vector3d> positions;
};

void evaluate(const SkeletonClip& clip, const std::array<int, J>& src, int frame, Matrix3d* rot, Vector3d* pos) {
  thread_local std::vector<Matrix3d> r;
  thread_local std::vector<Vector3d> p;
  skeleton_pose(clip, frame, r, p);
  for (int s = 0; s < J; ++s) {
    rot[s] = src[s] >= 0 ? r[src[s]] : Matrix3d::Identity();
    pos[s] = src[s] >= 0 ? p[src[s]] : Vector3d::Zero();
  }
}

std::array<std::vector<int>, J> smpl_children() {
  std::array<std::vector<int>, J> c;
  for (int j = 1; j < J; ++j) c[kSmplParents[j]].push_back(j);
  return c;
}

// Rotation R minimising Σ |R a_k − b_k|² over unit directions (Kabsch/Wahba, proper rotation).
Matrix3d fit_rotation(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to) {
  Matrix3d m = Matrix3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) m += to[k].normalized() * from[k].normalized().transpose();
  Eigen::JacobiSVD<Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d d = Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Mean of rotations (sign-aligned quaternion average, normalized).
Matrix3d mean_rotation(const std::vector<Matrix3d>& rs) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Vector4d first = Eigen::Vector4d::Zero();
  for (const Matrix3d& r : rs) {
    Eigen::Vector4d q = matrix_to_quaternion(r);
    if (first.isZero()) first = q;
    if (q.dot(first) < 0) q = -q;
    sum += q;
  }
  return sum.norm() > kTiny ? quaternion_to_matrix(sum) : Matrix3d::Identity();
}

double angle_deg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Rotation about +Y taking the horizontal part of `left` onto +X (identity when it has none).
Matrix3d heading_to_face_z(const Vector3d& left) {
  const Vector3d h(left.x(), 0, left.z());
  if (h.norm() < kTiny) return Matrix3d::Identity();
  return Eigen::AngleAxisd(std::atan2(h.z(), h.x()), Vector3d::UnitY()).toRotationMatrix();
}

}  // namespace

std::string to_string(RetargetRest rest) {
  switch (rest) {
    case RetargetRest::kAuto:
      return "auto";
    case RetargetRest::kFirstFrame:
      return "first-frame";
    case RetargetRest::kZeroPose:
      return "zero-pose";
    case RetargetRest::kNone:
      return "none";
  }
  return "auto";
}

RetargetRest parse_retarget_rest(const std::string& text) {
  for (const RetargetRest r :
       {RetargetRest::kAuto, RetargetRest::kFirstFrame, RetargetRest::kZeroPose, RetargetRest::kNone})
    if (to_string(r) == text) return r;
  throw OptionError("rest", "{} " + text + ": expected auto, first-frame, zero-pose or none");
}

Motion retarget_to_smpl(const SkeletonClip& clip, const RetargetMap& map, const BodyModel& body,
                        const RetargetOptions& options, RetargetReport* report) {
  if (body.joint_count() != J) throw InputError("retargeting needs a 24-joint SMPL-layout body");
  validate_retarget_map(map, clip);
  const int F = clip.frame_count();
  if (F == 0) throw InputError(clip.source + ": no frames");
  check_frame_rate(clip.fps, clip.source);
  std::array<int, J> src{};
  std::array<bool, J> mapped{};
  for (int s = 0; s < J; ++s) {
    src[s] = map.joints[s].empty() ? -1 : clip.joint_index(map.joints[s]);
    mapped[s] = src[s] >= 0;
  }
  const auto children = smpl_children();

  std::vector<char> good(F);
  std::vector<int> good_frames;
  for (int f = 0; f < F; ++f)
    if ((good[f] = clip.frame_is_finite(f))) good_frames.push_back(f);
  if (good_frames.empty()) throw InputError(clip.source + ": no frame has finite values");

  Mapped m;
  m.rotations.resize(static_cast<std::size_t>(F) * J);
  m.positions.resize(static_cast<std::size_t>(F) * J);
  for (const int f : good_frames) evaluate(clip, src, f, &m.rotations[f * J], &m.positions[f * J]);
  std::array<Matrix3d, J> zero_rot;
  std::array<Vector3d, J> zero_pos;
  evaluate(clip, src, -1, zero_rot.data(), zero_pos.data());
  const auto pos = [&](int f, int s) -> const Vector3d& { return m.positions[static_cast<std::size_t>(f) * J + s]; };

  // Frames sampled for detection (at most ~64, evenly).
  std::vector<int> sample;
  for (std::size_t k = 0; k < good_frames.size(); k += std::max<std::size_t>(1, good_frames.size() / 64))
    sample.push_back(good_frames[k]);

  // Up axis: the mean direction from the ankles' midpoint (or the pelvis) to the head (or neck,
  // spine3) over `frames`, turned onto +Y; no value when no axis dominates.
  using namespace smpl;
  const int top = mapped[head] ? head : mapped[neck] ? neck : mapped[spine3] ? spine3 : -1;
  auto detect_up = [&](const std::vector<const Vector3d*>& poses, char& axis_name) -> std::optional<Matrix3d> {
    if (top < 0) return std::nullopt;
    Vector3d sum = Vector3d::Zero();
    for (const Vector3d* p : poses) {
      const Vector3d base =
          mapped[left_ankle] && mapped[right_ankle] ? Vector3d(0.5 * (p[left_ankle] + p[right_ankle])) : p[pelvis];
      const Vector3d d = p[top] - base;
      if (d.norm() > kTiny) sum += d.normalized();
    }
    Eigen::Index axis = 0;
    sum.cwiseAbs().maxCoeff(&axis);
    if (sum.norm() < kTiny || std::abs(sum[axis]) < 0.6 * sum.norm()) return std::nullopt;
    axis_name = "xyz"[axis];
    return rotation_between_directions(Vector3d::Unit(axis) * (sum[axis] > 0 ? 1.0 : -1.0), Vector3d::UnitY());
  };
  std::optional<Matrix3d> given_up;
  if (options.up == 'y')
    given_up = Matrix3d::Identity();
  else if (options.up == 'z')
    given_up = Eigen::AngleAxisd(-std::numbers::pi / 2, Vector3d::UnitX()).toRotationMatrix();
  else if (options.up != 0)
    throw OptionError("up", std::string("{} ") + options.up + ": expected y or z");
  char up = options.up;

  // Unit: the clip's, the option's, or from the largest joint spread (a person spans 0.5–3 m).
  double unit = options.metres_per_unit > 0 ? options.metres_per_unit : clip.metres_per_unit;
  if (!(unit > 0)) {
    double spread = 0;
    for (const int f : sample)
      for (int a = 0; a < J; ++a)
        for (int b = a + 1; b < J; ++b)
          if (mapped[a] && mapped[b]) spread = std::max(spread, (pos(f, a) - pos(f, b)).norm());
    for (const double u : {1.0, 0.1, 0.01, 0.001})
      if (spread * u >= 0.5 && spread * u < 3.0) {
        unit = u;
        break;
      }
    if (!(unit > 0))
      throw OptionError("metres_per_unit", clip.source + ": cannot tell the length unit (skeleton spans " + std::to_string(spread) +
                       " file units); give the unit ({} m|dm|cm|mm|in or metres per unit)");
  }

  const Vertices rest_joints = body.rest_joints();
  auto smpl_bone = [&](int j, int c) { return Vector3d(rest_joints.row(c) - rest_joints.row(j)); };

  // Candidate rest poses and the T-pose test (after the up turn and a heading turn to face +Z).
  auto facing_turn = [&](const Matrix3d& up_turn, const Vector3d* p) {
    Vector3d left = Vector3d::Zero();
    if (mapped[left_hip] && mapped[right_hip]) left += up_turn * (p[left_hip] - p[right_hip]);
    if (mapped[left_shoulder] && mapped[right_shoulder]) left += up_turn * (p[left_shoulder] - p[right_shoulder]);
    return Matrix3d(heading_to_face_z(left) * up_turn);
  };
  auto is_tpose = [&](const Matrix3d& up_turn, const Vector3d* p) {
    const Matrix3d w = facing_turn(up_turn, p);
    int bones = 0;
    for (int c = 1; c < J; ++c) {
      const int j = kSmplParents[c];
      // Limb and spine bones only: branch offsets (pelvis → hips, spine3 → collars) differ by design
      // between skeletons.
      if (!mapped[j] || !mapped[c] || children[j].size() != 1) continue;
      const Vector3d v = w * (p[c] - p[j]);
      if (v.norm() < kTiny || smpl_bone(j, c).norm() < kTiny) continue;
      if (angle_deg(v, smpl_bone(j, c)) > kTposeToleranceDeg) return false;
      ++bones;
    }
    return bones > 0;
  };
  // The rest reference and the world turn (up, and for a rest pose the heading that faces it to +Z).
  // A candidate rest pose decides its own up axis, so that clips spent lying down still find theirs.
  RetargetRest rest = options.rest;
  const Matrix3d* rest_rot = nullptr;
  Matrix3d world = Matrix3d::Identity();
  auto try_rest = [&](RetargetRest candidate, bool must) {
    const bool first = candidate == RetargetRest::kFirstFrame;
    if (first && !good[0]) {
      if (must) throw OptionError("rest", clip.source + ": {} first-frame, but frame 0 has non-finite values");
      return false;
    }
    const Vector3d* p = first ? &m.positions[0] : zero_pos.data();
    char axis = 'y';
    std::optional<Matrix3d> turn = given_up ? given_up : detect_up({p}, axis);
    if (!turn) {
      if (must)
        throw OptionError("up", clip.source + ": cannot tell the up axis of the " + to_string(candidate) +
                                    " rest pose; give it ({} y|z)");
      return false;
    }
    if (!must && !is_tpose(*turn, p)) return false;
    rest = candidate;
    rest_rot = first ? &m.rotations[0] : zero_rot.data();
    world = facing_turn(*turn, p);
    if (!given_up) up = axis;
    return true;
  };
  bool have_rest = false;
  if (rest == RetargetRest::kAuto)
    have_rest = try_rest(RetargetRest::kFirstFrame, false) || try_rest(RetargetRest::kZeroPose, false);
  else if (rest != RetargetRest::kNone)
    have_rest = try_rest(rest, true);
  if (!have_rest) {
    rest = RetargetRest::kNone;
    std::vector<const Vector3d*> poses;
    for (const int f : sample) poses.push_back(&m.positions[static_cast<std::size_t>(f) * J]);
    char axis = 'y';
    const std::optional<Matrix3d> turn = given_up ? given_up : detect_up(poses, axis);
    if (!turn) throw OptionError("up", clip.source + ": cannot tell the up axis from the skeleton; give it ({} y|z)");
    world = *turn;
    if (!given_up) up = axis;
  }

  // World-frame source rotations and positions (metres), in place.
  for (const int f : good_frames)
    for (int s = 0; s < J; ++s) {
      Matrix3d& r = m.rotations[static_cast<std::size_t>(f) * J + s];
      Vector3d& p = m.positions[static_cast<std::size_t>(f) * J + s];
      r = world * r;
      p = unit * (world * p);
    }
  std::array<Matrix3d, J> rest_world;
  for (int s = 0; s < J; ++s)
    rest_world[s] = rest == RetargetRest::kFirstFrame ? m.rotations[s] : Matrix3d(world * zero_rot[s]);
  const auto grot = [&](int f, int s) -> const Matrix3d& { return m.rotations[static_cast<std::size_t>(f) * J + s]; };
  const auto wpos = [&](int f, int s) -> const Vector3d& { return m.positions[static_cast<std::size_t>(f) * J + s]; };

  // SMPL global rotations, joint by joint (parents first), every good frame.
  std::vector<Matrix3d> smpl(static_cast<std::size_t>(F) * J, Matrix3d::Identity());
  const auto sg = [&](int f, int j) -> Matrix3d& { return smpl[static_cast<std::size_t>(f) * J + j]; };
  for (int j = 0; j < J; ++j) {
    const int p = kSmplParents[j];
    const bool one_child = children[j].size() == 1 && mapped[children[j][0]];
    const bool turn = one_child && (!rest_rot || kLimbJoint[j]);
    const int c = one_child ? children[j][0] : -1;
    if (!mapped[j]) {
      for (const int f : good_frames) sg(f, j) = p < 0 ? Matrix3d::Identity() : sg(f, p);
      continue;
    }
    Matrix3d calibration;
    if (rest_rot) {
      calibration = rest_world[j].transpose();
    } else {
      std::vector<Matrix3d> offsets;
      offsets.reserve(good_frames.size());
      for (const int f : good_frames) {
        const Matrix3d parent = p < 0 ? Matrix3d::Identity() : sg(f, p);
        Matrix3d ref = parent;
        if (children[j].size() > 1) {
          std::vector<Vector3d> from, to;
          for (const int k : children[j]) {
            if (!mapped[k]) continue;
            const Vector3d v = wpos(f, k) - wpos(f, j);
            if (v.norm() < kTiny || smpl_bone(j, k).norm() < kTiny) continue;
            from.push_back(smpl_bone(j, k));
            to.push_back(v);
          }
          if (from.size() >= 2) ref = fit_rotation(from, to);
        } else if (one_child) {
          const Vector3d v = wpos(f, c) - wpos(f, j);
          if (v.norm() > kTiny) ref = rotation_between_directions(parent * smpl_bone(j, c), v) * parent;
        }
        offsets.push_back(grot(f, j).transpose() * ref);
      }
      calibration = mean_rotation(offsets);
    }
    for (const int f : good_frames) {
      Matrix3d g = grot(f, j) * calibration;
      if (turn) {
        const Vector3d v = wpos(f, c) - wpos(f, j);
        if (v.norm() > kTiny && smpl_bone(j, c).norm() > kTiny)
          g = rotation_between_directions(g * smpl_bone(j, c), v) * g;
      }
      sg(f, j) = g;
    }
  }

  // Root translation: scaled pelvis trajectory.
  auto leg = [&](const Vertices& jp, int hip, int knee, int ankle) {
    return (jp.row(knee) - jp.row(hip)).norm() + (jp.row(ankle) - jp.row(knee)).norm();
  };
  double scale = 1;
  if (mapped[left_hip] && mapped[left_knee] && mapped[left_ankle] && mapped[right_hip] && mapped[right_knee] &&
      mapped[right_ankle]) {
    const int f = good_frames[0];
    const double source_leg =
        0.5 * ((wpos(f, left_knee) - wpos(f, left_hip)).norm() + (wpos(f, left_ankle) - wpos(f, left_knee)).norm() +
               (wpos(f, right_knee) - wpos(f, right_hip)).norm() + (wpos(f, right_ankle) - wpos(f, right_knee)).norm());
    const double body_leg = 0.5 * (leg(rest_joints, left_hip, left_knee, left_ankle) +
                                   leg(rest_joints, right_hip, right_knee, right_ankle));
    if (source_leg > kTiny) scale = body_leg / source_leg;
  }

  Motion motion;
  motion.fps = clip.fps;
  std::vector<Pose> frames(F);
  for (const int f : good_frames) {
    Pose& pose = frames[f];
    pose.rotations.resize(J);
    for (int j = 0; j < J; ++j) {
      const int p = kSmplParents[j];
      pose.rotations[j] = p < 0 ? sg(f, j) : Matrix3d(sg(f, p).transpose() * sg(f, j));
    }
    pose.translation = scale * wpos(f, 0) - Vector3d(rest_joints.row(0));
  }
  // Floor: lift so that the lowest ankle/toe joint over the clip is as high as the source's.
  {
    double source_low = HUGE_VAL, smpl_low = HUGE_VAL;
    GlobalPose gp;
    for (const int f : good_frames) {
      forward_kinematics(body.parents, rest_joints, frames[f], gp);
      for (const int k : {left_ankle, right_ankle, left_foot, right_foot}) {
        if (!mapped[k]) continue;
        source_low = std::min(source_low, scale * wpos(f, k).y());
        smpl_low = std::min(smpl_low, gp.joints(k, 1));
      }
    }
    if (std::isfinite(source_low) && std::isfinite(smpl_low))
      for (const int f : good_frames) frames[f].translation.y() += source_low - smpl_low;
  }

  // Bad frames: fill inside, trim at the ends; drop a leading T-pose frame.
  const int first = good_frames.front(), last = good_frames.back();
  int filled = 0;
  for (int f = first, prev = first; f <= last; ++f) {
    if (good[f]) {
      prev = f;
      continue;
    }
    int next = f;
    while (!good[next]) ++next;
    const double t = static_cast<double>(f - prev) / (next - prev);
    Pose& pose = frames[f];
    pose.rotations.resize(J);
    for (int j = 0; j < J; ++j) pose.rotations[j] = slerp(frames[prev].rotations[j], frames[next].rotations[j], t);
    pose.translation = (1 - t) * frames[prev].translation + t * frames[next].translation;
    ++filled;
  }
  int begin = first;
  const bool drop_rest = rest == RetargetRest::kFirstFrame && first == 0 && last > 0;
  if (drop_rest) begin = 1;
  motion.frames.assign(frames.begin() + begin, frames.begin() + last + 1);

  if (report) {
    report->map = map.name;
    report->rest = to_string(rest);
    report->up = up;
    report->metres_per_unit = unit;
    report->translation_scale = scale;
    report->source_frames = F;
    report->dropped_rest_frame = drop_rest ? 1 : 0;
    report->filled_frames = filled;
    report->trimmed_frames = first + (F - 1 - last);
  }
  return motion;
}

}  // namespace imuposer
