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

// The torso frame of a pose: X from the right hip to the left, Y along the torso line (the hips'
// midpoint to `top`, the neck) made orthogonal to X, Z = X × Y (forward). None when degenerate.
std::optional<Matrix3d> torso_frame(const Vector3d& left_hip, const Vector3d& right_hip, const Vector3d& top) {
  const Vector3d x = left_hip - right_hip;
  Vector3d y = top - 0.5 * (left_hip + right_hip);
  if (x.norm() < kTiny) return std::nullopt;
  const Vector3d xn = x.normalized();
  y -= y.dot(xn) * xn;
  if (y.norm() < kTiny) return std::nullopt;
  Matrix3d f;
  f.col(0) = xn;
  f.col(1) = y.normalized();
  f.col(2) = xn.cross(f.col(1));
  return f;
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
  throw OptionError("rest", "\x1f " + text + ": expected auto, first-frame, zero-pose or none");
}

namespace {

// retarget_to_smpl's state and its steps, in the order run() takes them (see retarget.h).
class Retargeter {
 public:
  Retargeter(const SkeletonClip& clip, const RetargetMap& map, const BodyModel& body, const RetargetOptions& options)
      : clip_(clip), map_(map), options_(options), rest_joints_(body.rest_joints()), body_(body) {}

  Motion run(RetargetReport* report) {
    check_inputs();
    evaluate_source();
    read_up_option();
    detect_unit();
    choose_rest_and_world();
    to_world();
    smpl_global_rotations();
    detect_translation_scale();
    Motion motion = smpl_motion();
    if (report) fill_report(*report);
    return motion;
  }

 private:
  // Which source joint stands for each SMPL joint, and which frames hold only finite values.
  void check_inputs() {
    if (body_.joint_count() != J) throw InputError("retargeting needs a 24-joint SMPL-layout body");
    validate_retarget_map(map_, clip_);
    frames_ = clip_.frame_count();
    if (frames_ == 0) throw InputError(clip_.source + ": no frames");
    check_frame_rate(clip_.fps, clip_.source);
    for (int s = 0; s < J; ++s) {
      src_[s] = map_.joints[s].empty() ? -1 : clip_.joint_index(map_.joints[s]);
      mapped_[s] = src_[s] >= 0;
    }
    good_.resize(frames_);
    for (int f = 0; f < frames_; ++f)
      if ((good_[f] = clip_.frame_is_finite(f))) good_frames_.push_back(f);
    if (good_frames_.empty()) throw InputError(clip_.source + ": no frame has finite values");
  }

  // The mapped joints' global rotations and positions at every good frame and at the zero pose (file
  // units and axes), and the frames sampled for detection (at most ~64, evenly).
  void evaluate_source() {
    m_.rotations.resize(static_cast<std::size_t>(frames_) * J);
    m_.positions.resize(static_cast<std::size_t>(frames_) * J);
    for (const int f : good_frames_) evaluate(clip_, src_, f, &m_.rotations[f * J], &m_.positions[f * J]);
    evaluate(clip_, src_, -1, zero_rot_.data(), zero_pos_.data());
    for (std::size_t k = 0; k < good_frames_.size(); k += std::max<std::size_t>(1, good_frames_.size() / 64))
      sample_.push_back(good_frames_[k]);
  }

  const Vector3d& pos(int f, int s) const { return m_.positions[static_cast<std::size_t>(f) * J + s]; }
  const Matrix3d& grot(int f, int s) const { return m_.rotations[static_cast<std::size_t>(f) * J + s]; }
  Matrix3d& sg(int f, int j) { return smpl_[static_cast<std::size_t>(f) * J + j]; }
  Vector3d smpl_bone(int j, int c) const { return Vector3d(rest_joints_.row(c) - rest_joints_.row(j)); }

  void read_up_option() {
    if (options_.up == 'y')
      given_up_ = Matrix3d::Identity();
    else if (options_.up == 'z')
      given_up_ = Eigen::AngleAxisd(-std::numbers::pi / 2, Vector3d::UnitX()).toRotationMatrix();
    else if (options_.up != 0)
      throw OptionError("up", std::string("\x1f ") + options_.up + ": expected y or z");
    up_ = options_.up;
  }

  // Up axis: the mean direction from the ankles' midpoint (or the pelvis) to the head (or neck,
  // spine3) over `poses`, turned onto +Y; no value when no axis dominates.
  std::optional<Matrix3d> detect_up(const std::vector<const Vector3d*>& poses, char& axis_name) const {
    using namespace smpl;
    const int top = mapped_[head] ? head : mapped_[neck] ? neck : mapped_[spine3] ? spine3 : -1;
    if (top < 0) return std::nullopt;
    Vector3d sum = Vector3d::Zero();
    for (const Vector3d* p : poses) {
      const Vector3d base =
          mapped_[left_ankle] && mapped_[right_ankle] ? Vector3d(0.5 * (p[left_ankle] + p[right_ankle])) : p[pelvis];
      const Vector3d d = p[top] - base;
      if (d.norm() > kTiny) sum += d.normalized();
    }
    Eigen::Index axis = 0;
    sum.cwiseAbs().maxCoeff(&axis);
    if (sum.norm() < kTiny || std::abs(sum[axis]) < 0.6 * sum.norm()) return std::nullopt;
    axis_name = "xyz"[axis];
    return rotation_between_directions(Vector3d::Unit(axis) * (sum[axis] > 0 ? 1.0 : -1.0), Vector3d::UnitY());
  }

  // Unit: the clip's, the option's, or from the largest joint spread (a person spans 0.5–3 m).
  void detect_unit() {
    unit_ = options_.metres_per_unit > 0 ? options_.metres_per_unit : clip_.metres_per_unit;
    if (unit_ > 0) return;
    double spread = 0;
    for (const int f : sample_)
      for (int a = 0; a < J; ++a)
        for (int b = a + 1; b < J; ++b)
          if (mapped_[a] && mapped_[b]) spread = std::max(spread, (pos(f, a) - pos(f, b)).norm());
    for (const double u : {1.0, 0.1, 0.01, 0.001})
      if (spread * u >= 0.5 && spread * u < 3.0) {
        unit_ = u;
        return;
      }
    throw OptionError("metres_per_unit", clip_.source + ": cannot tell the length unit (skeleton spans " +
                                             std::to_string(spread) +
                                             " file units); give the unit (\x1f m|dm|cm|mm|in or metres per unit)");
  }

  // The up turn followed by the heading turn that faces the pose `p` to +Z.
  Matrix3d facing_turn(const Matrix3d& up_turn, const Vector3d* p) const {
    using namespace smpl;
    Vector3d left = Vector3d::Zero();
    if (mapped_[left_hip] && mapped_[right_hip]) left += up_turn * (p[left_hip] - p[right_hip]);
    if (mapped_[left_shoulder] && mapped_[right_shoulder]) left += up_turn * (p[left_shoulder] - p[right_shoulder]);
    return Matrix3d(heading_to_face_z(left) * up_turn);
  }

  // Every mapped limb and spine bone of `p`, turned up and to face +Z, within 30° of SMPL's rest direction.
  bool is_tpose(const Matrix3d& up_turn, const Vector3d* p) const {
    const Matrix3d w = facing_turn(up_turn, p);
    int bones = 0;
    for (int c = 1; c < J; ++c) {
      const int j = kSmplParents[c];
      // Limb and spine bones only: branch offsets (pelvis → hips, spine3 → collars) differ by design
      // between skeletons.
      if (!mapped_[j] || !mapped_[c] || children_[j].size() != 1) continue;
      const Vector3d v = w * (p[c] - p[j]);
      if (v.norm() < kTiny || smpl_bone(j, c).norm() < kTiny) continue;
      if (angle_deg(v, smpl_bone(j, c)) > kTposeToleranceDeg) return false;
      ++bones;
    }
    return bones > 0;
  }

  // Takes `candidate` as the rest pose if it qualifies (`must`: it has to, else an error).
  bool try_rest(RetargetRest candidate, bool must) {
    const bool first = candidate == RetargetRest::kFirstFrame;
    if (first && !good_[0]) {
      if (must) throw OptionError("rest", clip_.source + ": \x1f first-frame, but frame 0 has non-finite values");
      return false;
    }
    const Vector3d* p = first ? &m_.positions[0] : zero_pos_.data();
    char axis = 'y';
    std::optional<Matrix3d> turn = given_up_ ? given_up_ : detect_up({p}, axis);
    if (!turn) {
      if (must)
        throw OptionError("up", clip_.source + ": cannot tell the up axis of the " + to_string(candidate) +
                                    " rest pose; give it (\x1f y|z)");
      return false;
    }
    if (!must && !is_tpose(*turn, p)) return false;
    rest_ = candidate;
    rest_rot_ = first ? &m_.rotations[0] : zero_rot_.data();
    world_ = facing_turn(*turn, p);
    if (!given_up_) up_ = axis;
    return true;
  }

  // The rest reference and the world turn (up, and for a rest pose the heading that faces it to +Z).
  // A candidate rest pose decides its own up axis, so that clips spent lying down still find theirs.
  void choose_rest_and_world() {
    rest_ = options_.rest;
    bool have_rest = false;
    if (rest_ == RetargetRest::kAuto)
      have_rest = try_rest(RetargetRest::kFirstFrame, false) || try_rest(RetargetRest::kZeroPose, false);
    else if (rest_ != RetargetRest::kNone)
      have_rest = try_rest(rest_, true);
    if (have_rest) return;
    rest_ = RetargetRest::kNone;
    std::vector<const Vector3d*> poses;
    for (const int f : sample_) poses.push_back(&m_.positions[static_cast<std::size_t>(f) * J]);
    char axis = 'y';
    const std::optional<Matrix3d> turn = given_up_ ? given_up_ : detect_up(poses, axis);
    if (!turn)
      throw OptionError("up", clip_.source + ": cannot tell the up axis from the skeleton; give it (\x1f y|z)");
    world_ = *turn;
    if (!given_up_) up_ = axis;
  }

  // World-frame source rotations and positions (metres), in place, and the rest pose's rotations.
  void to_world() {
    for (const int f : good_frames_)
      for (int s = 0; s < J; ++s) {
        Matrix3d& r = m_.rotations[static_cast<std::size_t>(f) * J + s];
        Vector3d& p = m_.positions[static_cast<std::size_t>(f) * J + s];
        r = world_ * r;
        p = unit_ * (world_ * p);
      }
    for (int s = 0; s < J; ++s)
      rest_world_[s] = rest_ == RetargetRest::kFirstFrame ? m_.rotations[s] : Matrix3d(world_ * zero_rot_[s]);
  }

  // C_j (retarget.h): with a rest pose G_j(rest)⁻¹; without one the mean over the clip of the turn from
  // the source's rotation onto R_j (the child-branch fit, or the parent's frame turned onto the bone).
  Matrix3d calibration(int j) {
    if (rest_rot_) return rest_world_[j].transpose();
    const int p = kSmplParents[j];
    const bool one_child = children_[j].size() == 1 && mapped_[children_[j][0]];
    std::vector<Matrix3d> offsets;
    offsets.reserve(good_frames_.size());
    for (const int f : good_frames_) {
      const Matrix3d parent = p < 0 ? Matrix3d::Identity() : sg(f, p);
      Matrix3d ref = parent;
      if (children_[j].size() > 1) {
        std::vector<Vector3d> from, to;
        for (const int k : children_[j]) {
          if (!mapped_[k]) continue;
          const Vector3d v = pos(f, k) - pos(f, j);
          if (v.norm() < kTiny || smpl_bone(j, k).norm() < kTiny) continue;
          from.push_back(smpl_bone(j, k));
          to.push_back(v);
        }
        if (from.size() >= 2) ref = fit_rotation(from, to);
      } else if (one_child) {
        const int c = children_[j][0];
        const Vector3d v = pos(f, c) - pos(f, j);
        if (v.norm() > kTiny) ref = rotation_between_directions(parent * smpl_bone(j, c), v) * parent;
      }
      offsets.push_back(grot(f, j).transpose() * ref);
    }
    return mean_rotation(offsets);
  }

  // SMPL global rotations, joint by joint (parents first), every good frame: B_j = G_j(t) · C_j, then
  // the bone-direction turn for the joints that take it; unmapped joints follow their parent.
  void smpl_global_rotations() {
    smpl_.assign(static_cast<std::size_t>(frames_) * J, Matrix3d::Identity());
    for (int j = 0; j < J; ++j) {
      const int p = kSmplParents[j];
      if (!mapped_[j]) {
        for (const int f : good_frames_) sg(f, j) = p < 0 ? Matrix3d::Identity() : sg(f, p);
        continue;
      }
      const bool one_child = children_[j].size() == 1 && mapped_[children_[j][0]];
      const bool turn = one_child && (!rest_rot_ || kLimbJoint[j]);
      const int c = one_child ? children_[j][0] : -1;
      const Matrix3d calibrated = calibration(j);
      for (const int f : good_frames_) {
        Matrix3d g = grot(f, j) * calibrated;
        if (turn) {
          const Vector3d v = pos(f, c) - pos(f, j);
          if (v.norm() > kTiny && smpl_bone(j, c).norm() > kTiny)
            g = rotation_between_directions(g * smpl_bone(j, c), v) * g;
        }
        sg(f, j) = g;
      }
      if (j == smpl::pelvis) align_pelvis_to_torso();
    }
  }

  // The pelvis's orientation, per clip: the source's root rotation (through its rest pose or C_0) says
  // how the pelvis moves, but its constant offset from the body is each capture's own (where markers sat
  // at calibration, how deep a rig puts its spine joints): measured on HDM05 and CMU, the pelvis stood
  // −19° … +25° pitched against the torso line from actor to actor, which a network reading IMUs cannot
  // learn. So the pelvis is turned by one rotation per clip, the mean over its upright frames (torso
  // line within 25° of vertical; all frames if none is) of the turn from the pelvis onto the torso frame
  // (torso_frame: hips and neck) as SMPL's rest pose has it. Later joints' global rotations are their
  // own, so only the pelvis (and the hips' and spine's local rotations) change. Run as soon as the pelvis
  // is set, before its children: without a rest pose their calibration starts from the pelvis's frame.
  void align_pelvis_to_torso() {
    using namespace smpl;
    const int top = mapped_[neck] ? neck : mapped_[spine3] ? spine3 : -1;
    if (top < 0 || !mapped_[left_hip] || !mapped_[right_hip]) return;
    const Vector3d r0 = rest_joints_.row(left_hip), r1 = rest_joints_.row(right_hip), rt = rest_joints_.row(top);
    const std::optional<Matrix3d> rest_torso = torso_frame(r0, r1, rt);
    if (!rest_torso) return;
    const double upright = std::cos(25.0 * std::numbers::pi / 180.0);
    std::vector<Matrix3d> upright_offsets, all_offsets;
    for (const int f : good_frames_) {
      const std::optional<Matrix3d> torso = torso_frame(pos(f, left_hip), pos(f, right_hip), pos(f, top));
      if (!torso) continue;  // hips on one point, or the neck on their line
      const Matrix3d offset = sg(f, pelvis).transpose() * *torso * rest_torso->transpose();
      all_offsets.push_back(offset);
      if (torso->col(1).y() >= upright) upright_offsets.push_back(offset);
    }
    if (all_offsets.empty()) return;
    pelvis_offset_ = mean_rotation(upright_offsets.empty() ? all_offsets : upright_offsets);
    for (const int f : good_frames_) sg(f, pelvis) = sg(f, pelvis) * pelvis_offset_;
  }

  // Root translation scale: the body's leg length over the source's (first good frame).
  void detect_translation_scale() {
    using namespace smpl;
    scale_ = 1;
    for (const int k : {left_hip, left_knee, left_ankle, right_hip, right_knee, right_ankle})
      if (!mapped_[k]) return;
    const int f = good_frames_[0];
    auto source_leg = [&](int hip, int knee, int ankle) {
      return (pos(f, knee) - pos(f, hip)).norm() + (pos(f, ankle) - pos(f, knee)).norm();
    };
    auto body_leg = [&](int hip, int knee, int ankle) {
      return (rest_joints_.row(knee) - rest_joints_.row(hip)).norm() +
             (rest_joints_.row(ankle) - rest_joints_.row(knee)).norm();
    };
    const double source =
        0.5 * (source_leg(left_hip, left_knee, left_ankle) + source_leg(right_hip, right_knee, right_ankle));
    const double target =
        0.5 * (body_leg(left_hip, left_knee, left_ankle) + body_leg(right_hip, right_knee, right_ankle));
    if (source > kTiny) scale_ = target / source;
  }

  // Local rotations and the scaled root translation of every good frame, lifted so that the lowest
  // ankle/toe joint over the clip is as high as the source's; bad frames filled inside and trimmed at
  // the ends; a leading T-pose frame dropped.
  Motion smpl_motion() {
    using namespace smpl;
    std::vector<Pose> frames(frames_);
    for (const int f : good_frames_) {
      Pose& pose = frames[f];
      pose.rotations.resize(J);
      for (int j = 0; j < J; ++j) {
        const int p = kSmplParents[j];
        pose.rotations[j] = p < 0 ? sg(f, j) : Matrix3d(sg(f, p).transpose() * sg(f, j));
      }
      pose.translation = scale_ * pos(f, 0) - Vector3d(rest_joints_.row(0));
    }
    double source_low = HUGE_VAL, smpl_low = HUGE_VAL;
    GlobalPose gp;
    for (const int f : good_frames_) {
      forward_kinematics(body_.parents, rest_joints_, frames[f], gp);
      for (const int k : {left_ankle, right_ankle, left_foot, right_foot}) {
        if (!mapped_[k]) continue;
        source_low = std::min(source_low, scale_ * pos(f, k).y());
        smpl_low = std::min(smpl_low, gp.joints(k, 1));
      }
    }
    if (std::isfinite(source_low) && std::isfinite(smpl_low))
      for (const int f : good_frames_) frames[f].translation.y() += source_low - smpl_low;

    const int first = good_frames_.front(), last = good_frames_.back();
    for (int f = first, prev = first; f <= last; ++f) {
      if (good_[f]) {
        prev = f;
        continue;
      }
      int next = f;
      while (!good_[next]) ++next;
      const double t = static_cast<double>(f - prev) / (next - prev);
      Pose& pose = frames[f];
      pose.rotations.resize(J);
      for (int j = 0; j < J; ++j) pose.rotations[j] = slerp(frames[prev].rotations[j], frames[next].rotations[j], t);
      pose.translation = (1 - t) * frames[prev].translation + t * frames[next].translation;
      ++filled_;
    }
    drop_rest_ = rest_ == RetargetRest::kFirstFrame && first == 0 && last > 0;
    Motion motion;
    motion.fps = clip_.fps;
    motion.frames.assign(frames.begin() + (drop_rest_ ? 1 : first), frames.begin() + last + 1);
    return motion;
  }

  void fill_report(RetargetReport& r) const {
    r.map = map_.name;
    r.rest = to_string(rest_);
    r.up = up_;
    r.metres_per_unit = unit_;
    r.translation_scale = scale_;
    r.source_frames = frames_;
    r.dropped_rest_frame = drop_rest_ ? 1 : 0;
    r.filled_frames = filled_;
    r.trimmed_frames = good_frames_.front() + (frames_ - 1 - good_frames_.back());
    r.pelvis_offset_deg = Eigen::AngleAxisd(pelvis_offset_).angle() * 180.0 / std::numbers::pi;
  }

  const SkeletonClip& clip_;
  const RetargetMap& map_;
  const RetargetOptions& options_;
  const Vertices rest_joints_;
  const BodyModel& body_;
  const std::array<std::vector<int>, J> children_ = smpl_children();
  int frames_ = 0;
  std::array<int, J> src_{};
  std::array<bool, J> mapped_{};
  std::vector<char> good_;
  std::vector<int> good_frames_, sample_;
  Mapped m_;
  std::array<Matrix3d, J> zero_rot_;
  std::array<Vector3d, J> zero_pos_;
  std::optional<Matrix3d> given_up_;
  char up_ = 0;
  double unit_ = 0, scale_ = 1;
  RetargetRest rest_ = RetargetRest::kAuto;
  const Matrix3d* rest_rot_ = nullptr;
  Matrix3d world_ = Matrix3d::Identity();
  std::array<Matrix3d, J> rest_world_;
  std::vector<Matrix3d> smpl_;  // SMPL global rotations, frame-major F × 24
  int filled_ = 0;
  bool drop_rest_ = false;
  Matrix3d pelvis_offset_ = Matrix3d::Identity();
};

}  // namespace

Motion retarget_to_smpl(const SkeletonClip& clip, const RetargetMap& map, const BodyModel& body,
                        const RetargetOptions& options, RetargetReport* report) {
  return Retargeter(clip, map, body, options).run(report);
}

}  // namespace imuposer
