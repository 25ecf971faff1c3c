#include "imuposer/scoring/metrics.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/skinning.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/motion/heading.h"

namespace imuposer {

const std::array<int, 9> kIgnoredJoints = {0, 7, 8, 10, 11, 20, 21, 22, 23};

namespace {

constexpr int J = kSmplJointCount;

std::string region_of_joint(int j) {
  switch (j) {
    case 1:
    case 2:
    case 4:
    case 5:
    case 7:
    case 8:
    case 10:
    case 11:
      return "legs";
    case 16:
    case 17:
    case 18:
    case 19:
    case 20:
    case 21:
    case 22:
    case 23:
      return "arms";
    case 12:
    case 15:
      return "head";
    default:
      return "torso";
  }
}
// "left_arm" … for the limb joints (arms from the shoulders, legs from the hips), "" for the rest.
std::string side_of_joint(int j) {
  switch (j) {
    case 1:
    case 4:
    case 7:
    case 10:
      return "left_leg";
    case 2:
    case 5:
    case 8:
    case 11:
      return "right_leg";
    case 16:
    case 18:
    case 20:
    case 22:
      return "left_arm";
    case 17:
    case 19:
    case 21:
    case 23:
      return "right_arm";
    default:
      return "";
  }
}

bool end_effector(int j) {
  return j == 7 || j == 8 || j == 20 || j == 21;
}

Pose scoring_pose(const Pose& p) {
  Pose q = p;
  for (const int j : kIgnoredJoints) q.rotations[j].setIdentity();
  q.translation.setZero();
  return q;
}

}  // namespace

PoseErrors pose_errors(const BodyModel& body, const Motion& predicted, const Motion& truth) {
  if (predicted.frame_count() != truth.frame_count())
    throw InputError("prediction has " + std::to_string(predicted.frame_count()) + " frames, the truth " +
                     std::to_string(truth.frame_count()));
  if (body.joint_count() != J) throw InputError("metrics need a 24-joint SMPL-layout body");
  PoseErrors e;
  const int n = truth.frame_count();
  e.frames = n;
  if (n == 0) return e;
  // Dominant joint of every vertex, for regions.
  std::vector<int> vertex_joint(body.vertex_count(), 0);
  {
    std::vector<double> best(body.vertex_count(), -1);
    for (int k = 0; k < body.skinning_weights.outerSize(); ++k)
      for (SparseRows::InnerIterator it(body.skinning_weights, k); it; ++it)
        if (it.value() > best[it.row()]) {
          best[it.row()] = it.value();
          vertex_joint[it.row()] = static_cast<int>(it.col());
        }
  }
  const Skinner skinner(body);
  const Vertices rest = body.rest_joints();
  std::map<std::string, double> jsum, vsum;
  std::map<std::string, long> jcount, vcount;
  std::vector<Vertices> pred_joints(n), truth_joints(n);
  GlobalPose gp, gt, full_p, full_t;
  Vertices vp, vt;
  std::array<double, kLocationCount> bone_sum{};  // device bone of location l: kSiteOrientationJoints[l]
  double pelvis_sum = 0, yaw_sum = 0;
  double rot = 0, jpe = 0, vpe = 0;
  e.frame_mpjpe_cm.resize(n);
  e.frame_mpjve_cm.resize(n);
  for (int f = 0; f < n; ++f) {
    const double jpe_before = jpe, vpe_before = vpe;
    const Pose p = scoring_pose(predicted.frames[f]), t = scoring_pose(truth.frames[f]);
    skinner.skin(p, vp, gp);
    skinner.skin(t, vt, gt);
    pred_joints[f] = gp.joints;
    truth_joints[f] = gt.joints;
    for (int j = 0; j < J; ++j) {
      rot += Eigen::AngleAxisd(gp.rotations[j].transpose() * gt.rotations[j]).angle();
      const double d = (gp.joints.row(j) - gt.joints.row(j)).norm();
      jpe += d;
      for (const std::string& r :
           {region_of_joint(j), std::string(end_effector(j) ? "end_effectors" : "other_joints"), side_of_joint(j)}) {
        if (r.empty()) continue;
        jsum[r] += d;
        ++jcount[r];
      }
    }
    for (Eigen::Index v = 0; v < vp.rows(); ++v) {
      const double d = (vp.row(v) - vt.row(v)).norm();
      vpe += d;
      const int j = vertex_joint[v];
      for (const std::string& r :
           {region_of_joint(j), std::string(end_effector(j) ? "end_effectors" : "other_joints"), side_of_joint(j)}) {
        if (r.empty()) continue;
        vsum[r] += d;
        ++vcount[r];
      }
    }
    forward_kinematics(body.parents, rest, predicted.frames[f], full_p);
    forward_kinematics(body.parents, rest, truth.frames[f], full_t);
    for (int l = 0; l < kLocationCount; ++l) {
      const int bone = kSiteOrientationJoints[l];
      bone_sum[l] += Eigen::AngleAxisd(full_p.rotations[bone].transpose() * full_t.rotations[bone]).angle();
    }
    pelvis_sum += Eigen::AngleAxisd(full_p.rotations[0].transpose() * full_t.rotations[0]).angle();
    yaw_sum += std::abs(std::remainder(facing_angle(predicted, f) - facing_angle(truth, f), 2 * std::numbers::pi));
    e.frame_mpjpe_cm[f] = (jpe - jpe_before) / J * 100.0;
    e.frame_mpjve_cm[f] = (vpe - vpe_before) / static_cast<double>(vp.rows()) * 100.0;
  }
  e.mpjre_deg = rot / (n * J) * 180.0 / std::numbers::pi;
  e.mpjpe_cm = jpe / (n * J) * 100.0;
  e.mpjve_cm = vpe / (static_cast<double>(n) * static_cast<double>(vp.rows())) * 100.0;
  for (const auto& [r, s] : jsum) e.region_mpjpe_cm[r] = s / jcount[r] * 100.0;
  for (const auto& [r, s] : vsum) e.region_mpjve_cm[r] = s / vcount[r] * 100.0;
  for (int l = 0; l < kLocationCount; ++l)
    e.bone_rotation_deg[kLocationNames[l]] = bone_sum[l] / n * 180.0 / std::numbers::pi;
  e.pelvis_rotation_deg = pelvis_sum / n * 180.0 / std::numbers::pi;
  e.pelvis_yaw_deg = yaw_sum / n * 180.0 / std::numbers::pi;
  if (n >= 4) {
    const double fps3 = std::pow(truth.fps > 0 ? truth.fps : 25.0, 3);
    auto jitter = [&](const std::vector<Vertices>& joints) {
      double jit = 0;
      for (int f = 3; f < n; ++f)
        for (int j = 0; j < J; ++j)
          jit += (joints[f].row(j) - 3 * joints[f - 1].row(j) + 3 * joints[f - 2].row(j) - joints[f - 3].row(j)).norm();
      return jit / ((n - 3) * J) * fps3 / 100.0;
    };
    e.jitter = jitter(pred_joints);
    e.truth_jitter = jitter(truth_joints);
  }
  return e;
}

PoseErrors mean_errors(const std::vector<PoseErrors>& parts) {
  PoseErrors m;
  for (const PoseErrors& p : parts) m.frames += p.frames;
  if (m.frames == 0) return m;
  // Keyed values are averaged over the parts that have the key (results written before a key existed
  // lack it), weighted by those parts' frames.
  auto keyed_mean = [&](std::map<std::string, double> PoseErrors::*field) {
    std::map<std::string, double> sum, weight;
    for (const PoseErrors& p : parts)
      for (const auto& [k, v] : p.*field) {
        sum[k] += static_cast<double>(p.frames) * v;
        weight[k] += static_cast<double>(p.frames);
      }
    (m.*field).clear();
    for (const auto& [k, v] : sum)
      if (weight[k] > 0) (m.*field)[k] = v / weight[k];
  };
  for (const PoseErrors& p : parts) {
    const double w = static_cast<double>(p.frames) / static_cast<double>(m.frames);
    m.mpjre_deg += w * p.mpjre_deg;
    m.mpjpe_cm += w * p.mpjpe_cm;
    m.mpjve_cm += w * p.mpjve_cm;
    m.jitter += w * p.jitter;
    m.truth_jitter += w * p.truth_jitter;
    m.pelvis_rotation_deg += w * p.pelvis_rotation_deg;
    m.pelvis_yaw_deg += w * p.pelvis_yaw_deg;
  }
  keyed_mean(&PoseErrors::region_mpjpe_cm);
  keyed_mean(&PoseErrors::region_mpjve_cm);
  keyed_mean(&PoseErrors::bone_rotation_deg);
  double var = 0;
  for (const PoseErrors& p : parts)
    var += static_cast<double>(p.frames) / static_cast<double>(m.frames) * (p.mpjve_cm - m.mpjve_cm) *
           (p.mpjve_cm - m.mpjve_cm);
  m.mpjve_cm_sd = std::sqrt(var);
  std::vector<RootErrors> roots;
  for (const PoseErrors& p : parts) roots.push_back(p.root);
  m.root = mean_root_errors(roots);
  return m;
}

}  // namespace imuposer
