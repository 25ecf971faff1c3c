// A comparison video of one (sequence, combination): per frame the ground truth beside the
// prediction coloured by per-vertex error (renderer), optionally a second row from another view,
// the overlay of compositor.h, encoded by video_writer.h (MP4 or a PNG folder). The camera is fixed
// for the whole sequence (framed on the union of sampled frames), so the framing does not breathe.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/figures/figures.h"
#include "imuposer/gl/camera.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/gl/gl_context.h"
#include "imuposer/gl/renderer.h"
#include "imuposer/gl/scene.h"
#include "imuposer/motion/motion.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/video/video_writer.h"

namespace imuposer {

struct ComparisonOptions {
  int width = 1280, height = 720;
  GlBackend gl = GlBackend::automatic;
  AntiAliasing anti_aliasing = AntiAliasing::fxaa;
  View view = View::front;
  std::optional<View> second_row;  // another view below (each row half the height)
  ColourMap colour_map = ColourMap::white_red;
  double error_max_m = 0.5;  // the colour map's top: typical per-vertex errors (5–30 cm) stay distinguishable
  std::string combination;  // shown with its pictogram when it names a location set
  std::string title;        // the sequence's name, shown bottom left (empty: none)
  VideoOptions video;       // fps is taken from the motions
  // World mode (issue 31; for predictions that carry a root translation): each body at its own root
  // (compose_world_pair), the prediction started at the truth's first position and the truth stood on y = 0
  // (foot_floor, root_motion.h), the camera following the truth horizontally over a floor whose checker is
  // fixed to the world, and a top-view path inset (compositor.h). Off: both root-centred, as before.
  bool world = false;
};

// The world mode's motions: `predicted` moved horizontally to meet the truth at its first frame (after the last
// cut in the truth, root_motion.h, if any), `truth` moved down onto y = 0 (foot_floor).
void place_in_world(const BodyModel& body, Motion& truth, Motion& predicted);
// Placed motions' top-view paths, (x, z) per frame: the truth held where its take starts before its last cut (no
// line across the jump), the prediction as it is. The video's inset and the report's trajectories figure.
PathPair world_paths(const Motion& truth, const Motion& predicted);

// One comparison frame's scene from `view`: the truth beside the prediction coloured by its
// root-aligned vertex error, the prediction placed on the truth's root translation (it has none of its
// own), so a crouching prediction stands on the floor as the truth does. Framed for that frame alone.
Scene comparison_scene(const BodyModel& body, const Pose& truth, const Pose& predicted,
                       const ComparisonOptions& options, View view, double aspect);

// `truth` and `predicted` must have the same frame count and fps (InputError otherwise, naming both
// counts). Returns the sequence's metrics (metrics.h). `progress(done, total)` after each frame;
// `on_frame(f, image)` with each composed frame (RGBA, overlay drawn) as it goes to the encoder.
PoseErrors write_comparison_video(const BodyModel& body, const Motion& truth, const Motion& predicted,
                                  const ComparisonOptions& options, const std::string& out,
                                  const std::function<void(int, int)>& progress = {},
                                  const std::function<void(int, const Image&)>& on_frame = {});

}  // namespace imuposer
