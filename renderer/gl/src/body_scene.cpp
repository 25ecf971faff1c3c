#include "imuposer/gl/body_scene.h"

#include <algorithm>

#include "imuposer/body/skinning.h"
#include "imuposer/gl/vertex_error.h"

namespace imuposer {
namespace {

// The image-right direction of each view's camera (see frame_view).
Eigen::RowVector3d right_axis(View view) {
  return view == View::side ? Eigen::RowVector3d(0, 0, -1) : Eigen::RowVector3d(1, 0, 0);
}

// Both posed, and the prediction's colours by its root-aligned per-vertex error through `map` over [lo, hi].
struct ErrorPair {
  Vertices predicted, truth;
  Eigen::MatrixX3f colours;
};
ErrorPair skin_error_pair(const BodyModel& body, const Pose& predicted, const Pose& truth, ColourMap map, double lo,
                          double hi) {
  const Skinner skinner(body);
  ErrorPair e;
  GlobalPose pg, tg;
  skinner.skin(predicted, e.predicted, pg);
  skinner.skin(truth, e.truth, tg);
  const Eigen::VectorXd err =
      vertex_error(e.predicted, pg.joints.row(0).transpose(), e.truth, tg.joints.row(0).transpose());
  e.colours = error_colours(err, map, lo, hi);
  return e;
}

}  // namespace

Scene compose_bodies(const BodyModel& body, const std::vector<Pose>& poses,
                     const std::vector<Eigen::MatrixX3f>& colours, View view, double aspect) {
  Scene scene;
  const Skinner skinner(body);
  const Eigen::RowVector3d right = right_axis(view);
  const double gap = 0.25;
  std::vector<double> widths;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SceneBody b;
    b.vertices = skinner.skin(poses[i]);
    b.faces = &body.faces;
    if (i < colours.size()) b.colours = colours[i];
    // Centre the body on x = z = 0, keeping its height.
    Eigen::RowVector3d centre = 0.5 * (b.vertices.colwise().minCoeff() + b.vertices.colwise().maxCoeff());
    centre.y() = 0;
    b.vertices.rowwise() -= centre;
    const Eigen::VectorXd along = b.vertices * right.transpose();
    widths.push_back(along.maxCoeff() - along.minCoeff());
    scene.bodies.push_back(std::move(b));
  }
  double total = gap * (static_cast<double>(widths.size()) - 1);
  for (double w : widths) total += w;
  double cursor = -0.5 * total;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    scene.bodies[i].vertices.rowwise() += (cursor + 0.5 * widths[i]) * right;
    cursor += widths[i] + gap;
  }
  scene.camera = frame_view(view, scene.bounds(), aspect);
  return scene;
}

Scene compose_error_pair(const BodyModel& body, const Pose& predicted, const Pose& truth, ColourMap map, double lo,
                         double hi, View view, double aspect) {
  return compose_bodies(body, {truth, predicted},
                        {Eigen::MatrixX3f(), skin_error_pair(body, predicted, truth, map, lo, hi).colours}, view,
                        aspect);
}

Scene compose_world_pair(const BodyModel& body, const Pose& predicted, const Pose& truth, ColourMap map, double lo,
                         double hi, View view, double aspect, double offset_m) {
  ErrorPair e = skin_error_pair(body, predicted, truth, map, lo, hi);
  const Eigen::RowVector3d right = right_axis(view);
  Scene scene;
  SceneBody t, p;
  t.vertices = std::move(e.truth);
  t.vertices.rowwise() -= offset_m * right;
  t.faces = &body.faces;
  p.vertices = std::move(e.predicted);
  p.vertices.rowwise() += offset_m * right;
  p.faces = &body.faces;
  p.colours = std::move(e.colours);
  scene.bodies.push_back(std::move(t));
  scene.bodies.push_back(std::move(p));
  scene.floor_world_tiles = true;
  scene.floor_y = std::min(0.0, scene.bounds().lo.y());
  scene.camera = frame_view(view, scene.bounds(), aspect);
  return scene;
}

}  // namespace imuposer
