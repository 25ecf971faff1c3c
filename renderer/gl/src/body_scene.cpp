#include "imuposer/gl/body_scene.h"

#include "imuposer/body/skinning.h"
#include "imuposer/gl/vertex_error.h"

namespace imuposer {
namespace {

// The image-right direction of each view's camera (see frame_view).
Eigen::RowVector3d right_axis(View view) {
  return view == View::side ? Eigen::RowVector3d(0, 0, -1) : Eigen::RowVector3d(1, 0, 0);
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
  const Skinner skinner(body);
  Vertices pv, tv;
  GlobalPose pg, tg;
  skinner.skin(predicted, pv, pg);
  skinner.skin(truth, tv, tg);
  const Eigen::VectorXd err = vertex_error(pv, pg.joints.row(0).transpose(), tv, tg.joints.row(0).transpose());
  return compose_bodies(body, {truth, predicted}, {Eigen::MatrixX3f(), error_colours(err, map, lo, hi)}, view, aspect);
}

}  // namespace imuposer
