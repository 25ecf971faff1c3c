#include "imuposer/figures/comparison_video.h"

#include <cmath>

#include "encode_queue.h"
#include "imuposer/core/error.h"
#include "imuposer/figures/compositor.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/scoring/root_motion.h"

namespace imuposer {
namespace {

// The horizontal point the world mode's camera follows at frame f: the truth's root; the origin otherwise.
Eigen::Vector3d followed(const Motion& truth, int f, const ComparisonOptions& o) {
  if (!o.world) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d& t = truth.frames[static_cast<std::size_t>(f)].translation;
  return {t.x(), 0, t.z()};
}

// A camera for the whole sequence: `view`'s framing of the union of the pair's bounds over up to 32
// evenly spaced frames (world mode: relative to the followed point, which camera_at adds back per frame).
Camera sequence_camera(const BodyModel& body, const Motion& truth, const Motion& predicted, const ComparisonOptions& o,
                       View view, double aspect) {
  const int n = truth.frame_count(), samples = std::min(n, 32);
  Bounds all{Eigen::Vector3d::Constant(HUGE_VAL), Eigen::Vector3d::Constant(-HUGE_VAL)};
  for (int k = 0; k < samples; ++k) {
    const int f = samples == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(k) * (n - 1) / (samples - 1)));
    const Bounds b = comparison_scene(body, truth.frames[f], predicted.frames[f], o, view, aspect).bounds();
    const Eigen::Vector3d c = followed(truth, f, o);
    all.lo = all.lo.cwiseMin(b.lo - c);
    all.hi = all.hi.cwiseMax(b.hi - c);
  }
  return frame_view(view, all, aspect);
}

Camera camera_at(const Camera& base, const Motion& truth, int f, const ComparisonOptions& o) {
  Camera c = base;
  const Eigen::Vector3d d = followed(truth, f, o);
  c.eye += d;
  c.target += d;
  return c;
}

}  // namespace

void place_in_world(const BodyModel& body, Motion& truth, Motion& predicted) {
  if (truth.frames.empty() || predicted.frames.empty()) return;
  const double floor = foot_floor(body, truth.frames);
  for (Pose& p : truth.frames) p.translation.y() -= floor;
  // Met at the truth's first frame after its last cut (root_motion.h: CMU's leading T-pose frame stands metres
  // from the take), else at frame 0.
  const auto k = static_cast<std::size_t>(
      std::min(take_start(truth.frames, truth.fps), static_cast<int>(predicted.frames.size()) - 1));
  Eigen::Vector3d shift = truth.frames[k].translation - predicted.frames[k].translation;
  shift.y() = 0;
  for (Pose& p : predicted.frames) p.translation += shift;
}

PathPair world_paths(const Motion& truth, const Motion& predicted) {
  PathPair paths;
  const int start = take_start(truth.frames, truth.fps);
  for (std::size_t f = 0; f < truth.frames.size() && f < predicted.frames.size(); ++f) {
    const Eigen::Vector3d& t = truth.frames[std::max(f, static_cast<std::size_t>(start))].translation;
    const Eigen::Vector3d& p = predicted.frames[f].translation;
    paths.truth.emplace_back(t.x(), t.z());
    paths.predicted.emplace_back(p.x(), p.z());
  }
  return paths;
}

Scene comparison_scene(const BodyModel& body, const Pose& truth, const Pose& predicted, const ComparisonOptions& o,
                       View view, double aspect) {
  if (o.world) return compose_world_pair(body, predicted, truth, o.colour_map, 0, o.error_max_m, view, aspect);
  Pose shown = predicted;
  shown.translation = truth.translation;
  return compose_error_pair(body, shown, truth, o.colour_map, 0, o.error_max_m, view, aspect);
}

PoseErrors write_comparison_video(const BodyModel& body, const Motion& truth_in, const Motion& predicted_in,
                                  const ComparisonOptions& o, const std::string& out,
                                  const std::function<void(int, int)>& progress,
                                  const std::function<void(int, const Image&)>& on_frame) {
  Motion truth = truth_in, predicted = predicted_in;
  if (o.world) place_in_world(body, truth, predicted);
  if (truth.frame_count() != predicted.frame_count())
    throw InputError("the truth has " + std::to_string(truth.frame_count()) + " frames, the prediction " +
                     std::to_string(predicted.frame_count()) + " (same length and rate needed)");
  if (std::abs(truth.fps - predicted.fps) > 1e-6)
    throw InputError("the truth is at " + std::to_string(truth.fps) + " fps, the prediction at " +
                     std::to_string(predicted.fps));
  if (truth.frame_count() == 0) throw InputError("no frames to render");
  check_image_size(o.width, o.height);
  const PoseErrors errors = pose_errors(body, predicted, truth);
  const int rows = o.second_row ? 2 : 1;
  const int row_h = o.height / rows;
  std::vector<View> views{o.view};
  if (o.second_row) views.push_back(*o.second_row);
  Renderer renderer(o.gl, {o.width, row_h, o.anti_aliasing});
  const double aspect = static_cast<double>(o.width) / row_h;
  std::vector<Camera> cameras;
  for (const View v : views) cameras.push_back(sequence_camera(body, truth, predicted, o, v, aspect));
  VideoOptions vo = o.video;
  vo.fps = truth.fps;
  VideoWriter writer(out, o.width, o.height, vo);
  Compositor compositor(o.width, o.height);
  FrameOverlay overlay;
  overlay.combination = o.combination;
  overlay.title = o.title;
  overlay.devices = overlay_devices(o.combination);
  overlay.colour_map = o.colour_map;
  overlay.error_max_m = o.error_max_m;
  overlay.frames = truth.frame_count();
  if (o.world) {
    PathPair paths = world_paths(truth, predicted);
    overlay.truth_path = std::move(paths.truth);
    overlay.predicted_path = std::move(paths.predicted);
  }
  Image frame(o.width, o.height, 4), row;
  EncodeQueue queue(writer, 2);
  for (int f = 0; f < truth.frame_count(); ++f) {
    for (int r = 0; r < rows; ++r) {
      Scene scene = comparison_scene(body, truth.frames[f], predicted.frames[f], o, views[r], aspect);
      scene.camera = camera_at(cameras[r], truth, f, o);
      renderer.render(scene, rows == 1 ? frame : row);
      if (rows > 1)
        std::copy(row.pixels.begin(), row.pixels.end(),
                  frame.pixels.begin() + static_cast<std::ptrdiff_t>(r) * row.pixels.size());
    }
    overlay.frame = f;
    overlay.time_s = f / truth.fps;
    overlay.mpjve_cm = errors.frame_mpjve_cm[f];
    overlay.mpjpe_cm = errors.frame_mpjpe_cm[f];
    compositor.draw(frame, overlay);
    if (on_frame) on_frame(f, frame);
    queue.push(frame);
    if (progress) progress(f + 1, truth.frame_count());
  }
  queue.close();
  writer.finish();
  return errors;
}

}  // namespace imuposer
