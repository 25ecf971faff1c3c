#include "imuposer/body/body_family.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"

namespace imuposer {
namespace {

// Each joint's main child (the one its bone points at), −1 for the chain's ends.
constexpr std::array<int, kSmplJointCount> kMainChild = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12, -1, -1,
                                                         15, 16, 17, -1, 18, 19, 20, 21, 22, 23, -1, -1};

bool is_arm(int j) { return j >= smpl::left_elbow; }
bool is_leg(int j) {
  return j == smpl::left_knee || j == smpl::right_knee || j == smpl::left_ankle || j == smpl::right_ankle ||
         j == smpl::left_foot || j == smpl::right_foot;
}

}  // namespace

const char* body_family_name(BodyFamily family) {
  switch (family) {
    case BodyFamily::fixed: return "fixed";
    case BodyFamily::proportions: return "proportions";
    case BodyFamily::shapes: return "shapes";
  }
  return "fixed";
}

BodyFamily parse_body_family(const std::string& name) {
  for (BodyFamily f : {BodyFamily::fixed, BodyFamily::proportions, BodyFamily::shapes})
    if (name == body_family_name(f)) return f;
  throw OptionError("bodies", "\x1f '" + name + "': expected fixed, proportions or shapes");
}

BodyProportions draw_proportions(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BodyProportions p;
  p.stature = 0.90 + 0.20 * u(rng);
  p.arm = 0.96 + 0.08 * u(rng);
  p.leg = 0.96 + 0.08 * u(rng);
  p.girth = 0.88 + 0.33 * u(rng);
  return p;
}

BodyModel proportioned_body(const BodyModel& body, const BodyProportions& s) {
  if (body.joint_count() != kSmplJointCount) throw InputError("body proportions need a body with SMPL's 24 joints");
  const Vertices joints = body.rest_joints();
  auto length_factor = [&](int j) { return s.stature * (is_arm(j) ? s.arm : is_leg(j) ? s.leg : 1.0); };
  Vertices moved = joints;
  for (int j = 1; j < kSmplJointCount; ++j) {
    const int p = body.parents[static_cast<std::size_t>(j)];
    moved.row(j) = moved.row(p) + length_factor(j) * (joints.row(j) - joints.row(p));
  }
  // A_j: along the bone of joint j (towards its main child, or from its parent at a chain's end) by
  // that segment's length factor, across it by stature × girth.
  std::array<Eigen::Matrix3d, kSmplJointCount> scale;
  for (int j = 0; j < kSmplJointCount; ++j) {
    const int c = kMainChild[static_cast<std::size_t>(j)];
    const int p = body.parents[static_cast<std::size_t>(j)];
    Eigen::Vector3d d = c >= 0 ? Eigen::Vector3d((joints.row(c) - joints.row(j)).transpose())
                               : Eigen::Vector3d((joints.row(j) - joints.row(p)).transpose());
    d.normalize();
    const double along = length_factor(c >= 0 ? c : j), across = s.stature * s.girth;
    scale[static_cast<std::size_t>(j)] = along * d * d.transpose() + across * (Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  BodyModel out = body;
  for (int v = 0; v < body.vertex_count(); ++v) {
    const Eigen::Vector3d x = body.v_template.row(v).transpose();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (SparseRows::InnerIterator it(body.skinning_weights, v); it; ++it) {
      const int j = static_cast<int>(it.col());
      y += it.value() * (moved.row(j).transpose() + scale[static_cast<std::size_t>(j)] * (x - joints.row(j).transpose()));
    }
    out.v_template.row(v) = y.transpose();
  }
  // Its feet stay where the body's were (the pelvis rises with longer legs).
  out.v_template.col(1).array() += body.v_template.col(1).minCoeff() - out.v_template.col(1).minCoeff();
  // Shape and pose blend shapes are offsets of the body as given: scaled by its overall size.
  out.shape_dirs *= s.stature;
  out.pose_dirs *= s.stature;
  return out;
}

Eigen::VectorXd draw_shape(const BodyModel& body, std::mt19937_64& rng) {
  const int n = body.shape_count();
  if (n == 0) throw InputError("--bodies shapes: the body '" + body.name + "' has no shape blend shapes (betas)");
  Eigen::VectorXd betas = Eigen::VectorXd::Zero(n);
  const bool makehuman = std::any_of(body.shape_names.begin(), body.shape_names.end(),
                                     [](const std::string& s) { return s.find("universal-") != std::string::npos; });
  if (!makehuman) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int b = 0; b < 10; ++b) {
      const double x = std::clamp(normal(rng), -2.0, 2.0);
      if (b < n) betas[b] = x;
    }
    return betas;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double gender = u(rng), muscle = u(rng), weight = u(rng), height = 2 * u(rng) - 1;
  auto level = [](double x, const std::string& name, const std::string& what) {
    if (name.find("min" + what) != std::string::npos) return std::max(0.0, 1 - 2 * x);
    if (name.find("max" + what) != std::string::npos) return std::max(0.0, 2 * x - 1);
    return 1 - std::abs(2 * x - 1);  // average
  };
  for (int b = 0; b < n; ++b) {
    const std::string& name = body.shape_names[static_cast<std::size_t>(b)];
    const std::string file = name.substr(name.find_last_of('/') + 1);
    const bool male = file.rfind("male-", 0) == 0 || file.find("-male-") != std::string::npos;
    const double g = male ? gender : 1 - gender;
    if (name.find("universal-") != std::string::npos) {
      betas[b] = g * level(muscle, name, "muscle") * level(weight, name, "weight");
    } else if (name.find("maxheight") != std::string::npos) {
      betas[b] = g * std::max(0.0, height);
    } else if (name.find("minheight") != std::string::npos) {
      betas[b] = g * std::max(0.0, -height);
    }
  }
  return betas;
}

double leg_length_ratio(const BodyModel& body, const Eigen::VectorXd& betas) {
  const Vertices mean = body.rest_joints(), shaped = body.rest_joints(betas);
  auto leg = [](const Vertices& j) {
    return (j.row(smpl::left_hip) - j.row(smpl::left_ankle)).norm() +
           (j.row(smpl::right_hip) - j.row(smpl::right_ankle)).norm();
  };
  return leg(shaped) / leg(mean);
}

}  // namespace imuposer
