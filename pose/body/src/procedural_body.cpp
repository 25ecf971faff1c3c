#include "imuposer/body/procedural_body.h"

#include <cmath>

#include "imuposer/body/implicit_body.h"
#include "imuposer/body/imu_site_placement.h"
#include "imuposer/body/joint_regressor_fit.h"
#include "imuposer/body/skinning_weights_diffusion.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/body/surface_nets.h"

namespace imuposer {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kPelvisHeight = 0.97;  // rest pelvis above the soles, metres

// Left-side joint positions relative to the pelvis (right side mirrors x). Proportions of a
// 1.70 m adult: shoulder joints 0.36 m apart, upper arm 0.26 m, forearm 0.25 m, thigh 0.41 m, shin 0.40 m.
// Arm joints lie on one line along +X and leg joints on one vertical, exactly the rest pose that
// align_to_smpl_rest_pose gives other bodies, so a pose means the same on all of them.
V3 rel(int j) {
  switch (j) {
    case 0:
      return {0, 0, 0};
    case 1:
      return {0.09, -0.08, 0.0};  // hip
    case 3:
      return {0, 0.11, -0.015};  // spine1
    case 4:
      return {0.09, -0.49, 0.0};  // knee
    case 6:
      return {0, 0.24, -0.01};  // spine2
    case 7:
      return {0.09, -0.89, 0.0};  // ankle
    case 9:
      return {0, 0.31, 0.0};  // spine3
    case 10:
      return {0.10, -0.95, 0.135};  // foot (toe base)
    case 12:
      return {0, 0.50, -0.015};  // neck
    case 13:
      return {0.075, 0.43, -0.015};  // collar
    case 15:
      return {0, 0.575, 0.01};  // head
    case 16:
      return {0.18, 0.45, -0.02};  // shoulder
    case 18:
      return {0.44, 0.45, -0.02};  // elbow
    case 20:
      return {0.69, 0.45, -0.02};  // wrist
    case 22:
      return {0.775, 0.45, -0.02};  // hand (knuckles)
    default:
      break;
  }
  // Right side: mirror of the left joint.
  static constexpr int kLeftOf[] = {0,  1,  1,  3,  4,  4,  6,  7,  7,  9,  10, 10,
                                    12, 13, 13, 15, 16, 16, 18, 18, 20, 20, 22, 22};
  V3 p = rel(kLeftOf[j]);
  p.x() = -p.x();
  return p;
}

// A point relative to the pelvis, mirrored for side s (+1 left, −1 right), in world coordinates.
V3 at(double x, double y, double z, double s = 1) {
  return {s * x, kPelvisHeight + y, z};
}

ImplicitBody mannequin_volumes(const Vertices& J) {
  using B = BodyVolume;
  ImplicitBody body;
  enum Group { kTorso, kHead };
  body.group_blend = {0.045, 0.02};
  auto& v = body.volumes;
  auto j = [&](int k) { return V3(J.row(k).transpose()); };
  auto grouped = [](BodyVolume b, int g) {
    b.group = g;
    return b;
  };
  // Torso: pelvis, abdomen, lower chest, chest, blended wide into one smooth trunk.
  v.push_back(grouped(B::ellipsoid(at(0, -0.03, 0.0), {0.158, 0.112, 0.108}, 0), kTorso));
  v.push_back(grouped(B::ellipsoid(at(0, 0.12, 0.005), {0.130, 0.120, 0.094}, 3), kTorso));
  v.push_back(grouped(B::ellipsoid(at(0, 0.245, 0.0), {0.140, 0.110, 0.100}, 6), kTorso));
  v.push_back(grouped(B::ellipsoid(at(0, 0.355, -0.005), {0.155, 0.110, 0.103}, 9), kTorso));
  // Neck and head (skull, jaw, a nose so the facing direction reads).
  v.push_back(B::cone(at(0, 0.43, -0.02), at(0, 0.60, 0.005), 0.056, 0.048, 12));
  v.push_back(grouped(B::ellipsoid(at(0, 0.648, 0.012), {0.076, 0.098, 0.092}, 15), kHead));
  v.push_back(grouped(B::ellipsoid(at(0, 0.595, 0.045), {0.058, 0.048, 0.058}, 15), kHead));
  v.push_back(grouped(B::ellipsoid(at(0, 0.64, 0.098), {0.013, 0.022, 0.018}, 15), kHead));
  for (const double s : {1.0, -1.0}) {
    const int L = s > 0 ? 0 : 1;  // 0 left, 1 right: SMPL alternates left/right joint ids
    // Shoulder girdle and deltoid.
    v.push_back(B::cone(at(0.03, 0.425, -0.02, s), at(0.165, 0.445, -0.02, s), 0.058, 0.052, 13 + L));
    v.push_back(B::ellipsoid(at(0.185, 0.448, -0.02, s), {0.060, 0.056, 0.056}, 16 + L));
    // Arm: upper arm, forearm (tapering to the wrist), palm, fingers, thumb.
    v.push_back(B::cone(j(16 + L), j(18 + L), 0.047, 0.036, 16 + L));
    v.push_back(B::cone(j(18 + L), j(20 + L), 0.037, 0.025, 18 + L));
    v.push_back(B::ellipsoid(j(20 + L) + V3(s * 0.045, -0.002, 0.0), {0.046, 0.021, 0.042}, 20 + L));
    v.push_back(B::ellipsoid(j(22 + L) + V3(s * 0.036, -0.004, -0.002), {0.044, 0.017, 0.039}, 22 + L));
    v.push_back(
        B::cone(j(20 + L) + V3(s * 0.02, -0.006, 0.03), j(20 + L) + V3(s * 0.055, -0.01, 0.07), 0.012, 0.0095, 20 + L));
    // Leg: thigh, shin with calf, foot with heel, toes.
    v.push_back(B::cone(j(1 + L) + V3(0, 0.03, 0), j(4 + L), 0.082, 0.053, 1 + L));
    v.push_back(B::cone(j(4 + L), j(7 + L), 0.052, 0.034, 4 + L));
    v.push_back(B::ellipsoid(j(4 + L) + V3(0, -0.12, -0.022), {0.048, 0.11, 0.052}, 4 + L));
    v.push_back(B::ellipsoid(at(0.095, -0.935, 0.06, s), {0.042, 0.035, 0.10}, 7 + L));
    v.push_back(B::ellipsoid(at(0.09, -0.935, -0.02, s), {0.036, 0.034, 0.038}, 7 + L));
    v.push_back(B::ellipsoid(j(10 + L) + V3(0, -0.0, 0.035), {0.043, 0.022, 0.042}, 10 + L));
  }
  return body;
}

// Moves each vertex onto the zero set along the field's gradient (Newton steps).
void project_to_surface(const ImplicitBody& body, Vertices& V) {
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    V3 p = V.row(i).transpose();
    for (int it = 0; it < 4; ++it) {
      const double f = body.value(p);
      const V3 g = body.gradient(p);
      if (g.squaredNorm() < 1e-12 || std::abs(f) < 1e-7) break;
      p -= f * g / g.squaredNorm();
    }
    V.row(i) = p.transpose();
  }
}

// Tangential Laplacian smoothing (even triangle sizes without shrinking), then re-projection.
void relax(const ImplicitBody& body, const Faces& F, Vertices& V, int iterations) {
  const auto nb = vertex_neighbours(static_cast<int>(V.rows()), F);
  for (int it = 0; it < iterations; ++it) {
    Vertices next = V;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      if (nb[i].empty()) continue;
      V3 mean = V3::Zero();
      for (int u : nb[i]) mean += V.row(u).transpose();
      mean /= static_cast<double>(nb[i].size());
      const V3 p = V.row(i).transpose();
      const V3 n = body.gradient(p).normalized();
      V3 d = mean - p;
      d -= d.dot(n) * n;
      next.row(i) = (p + 0.5 * d).transpose();
    }
    V.swap(next);
    project_to_surface(body, V);
  }
}

}  // namespace

Vertices procedural_rest_joints() {
  Vertices J(kSmplJointCount, 3);
  for (int j = 0; j < kSmplJointCount; ++j) J.row(j) = (rel(j) + V3(0, kPelvisHeight, 0)).transpose();
  return J;
}

BodyModel generate_procedural_body(const ProceduralBodyOptions& opt) {
  const Vertices J = procedural_rest_joints();
  const ImplicitBody shape = mannequin_volumes(J);
  BodyModel b;
  b.name = "imuposer-procedural";
  b.licence = "CC0-1.0 (generated by imuposer's own code)";
  // The grid is symmetric about x = 0, so both sides of the body are sampled alike.
  const double half_width = opt.grid_spacing * std::ceil(1.0 / opt.grid_spacing);
  surface_nets([&](const V3& p) { return shape.value(p); }, V3(-half_width, -0.06, -0.25), V3(half_width, 1.85, 0.30),
               opt.grid_spacing, b.v_template, b.faces);
  project_to_surface(shape, b.v_template);
  relax(shape, b.faces, b.v_template, opt.relax_iterations);

  std::vector<int> joint_of(b.v_template.rows());
  for (Eigen::Index i = 0; i < b.v_template.rows(); ++i)
    joint_of[i] = shape.volumes[shape.nearest_volume(b.v_template.row(i).transpose())].joint;
  b.skinning_weights =
      diffuse_skinning_weights(b.v_template, b.faces, joint_of, kSmplJointCount, opt.weight_iterations);
  b.parents.assign(kSmplParents.begin(), kSmplParents.end());
  b.joint_names.assign(kSmplJointNames.begin(), kSmplJointNames.end());
  b.joint_regressor = fit_joint_regressor(b.v_template, b.skinning_weights, b.parents, J);

  b.sites = place_imu_sites(b.v_template, J);
  return b;
}

}  // namespace imuposer
