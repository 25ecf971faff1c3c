// Root-motion metrics (issue 31), scored on clips that travel (the truth's horizontal path, below, at least
// kTravelMetres) — a clip standing in place says nothing about drift.
//   displacement_1s/5s  mean over every window of 25 / 125 frames of |Δp_pred − Δp_true| (cm, 3D root
//                       translation over the window: both start at the truth's position); windows across a cut
//                       (root_motion.h: CMU's leading T-pose frame) are not scored; a clip shorter than a window
//                       counts as one window over its whole length (the test set's clips are 2–4 s long)
//   distance error      |L_pred − L_true| / L_true (%) per clip, L the horizontal root path sampled once a second
//                       (a step counter's distance: 25 Hz pelvis sway would count as walking); cut steps left out
//   foot skating        each motion's own: the mean horizontal speed (cm/s, central difference) of each ball of
//                       the foot over the frames it is within kSkateHeight of that motion's floor (floor_height,
//                       root_motion.h) — a foot on the ground should not slide; contact_frames counts the
//                       prediction's. 2 cm: the ball joint sits ~2–3 cm above the floor when planted, so this is
//                       the planted foot (6 cm would take in feet landing and lifting at speed)
//   lowest vertex       the posed mesh's lowest vertex above the floor (cm; the prediction's floor is y = 0, the
//                       truth's its foot_floor, root_motion.h: the floor each stands its feet on): mean and minimum
// and the same for zero translation (the predicted poses standing still at the truth's first position: the
// baseline every table shows): its displacement error is |Δp_true|, its distance error 100 %.
// truth_foot_skating_cm_s: the truth's own (what a prediction that follows it exactly has).
#pragma once
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

constexpr double kTravelMetres = 1.0;
constexpr double kSkateHeight = 0.02;  // m above the floor

struct RootErrors {
  int clips = 0;  // travelling clips scored (0: nothing below is meaningful)
  long windows_1s = 0, windows_5s = 0, contact_frames = 0, frames = 0;
  double path_m = 0;  // mean truth path per clip
  double displacement_1s_cm = 0, displacement_5s_cm = 0, zero_displacement_1s_cm = 0, zero_displacement_5s_cm = 0;
  double distance_error_pct = 0, distance_error_pct_median = 0;  // mean and median over clips
  double foot_skating_cm_s = 0, zero_foot_skating_cm_s = 0, truth_foot_skating_cm_s = 0;
  double lowest_vertex_cm = 0, lowest_vertex_min_cm = 0, truth_lowest_vertex_cm = 0;
  std::vector<double> clip_distance_error_pct;  // per clip (for medians over combinations and groups)
};

// The horizontal path (metres) of root positions sampled every `step` frames (cut steps left out); `cut` per
// position (root_cuts), step ≥ 1 (std::invalid_argument otherwise).
double path_length(const std::vector<Eigen::Vector3d>& root, const std::vector<bool>& cut, int step);

// What root_errors takes of the truth alone: computed once per clip (eval scores 24 combinations against it;
// the truth's mesh is skinned only when it travels).
struct RootTruth {
  double fps = 0;
  std::vector<Eigen::Vector3d> position;          // root translation per frame
  std::vector<bool> cut;                          // root_cuts
  double path_m = 0;                              // path_length, sampled once a second
  double skating_cm_s = 0, lowest_vertex_cm = 0;  // the truth's own (travelling clips only)
  bool travels() const { return path_m >= kTravelMetres; }
};
// InputError for a rate below 1 fps.
RootTruth root_truth(const BodyModel& body, const Motion& truth);

// `predicted`: poses with the tracked root translation; `truth`: the recorded motion, both at one rate (25 Hz),
// the same frame count (InputError otherwise). clips = 0 when the truth does not travel.
RootErrors root_errors(const BodyModel& body, const Motion& predicted, const RootTruth& truth);
RootErrors root_errors(const BodyModel& body, const Motion& predicted, const Motion& truth);

// Window-, frame- and clip-weighted means of several parts (medians over all their clips).
RootErrors mean_root_errors(const std::vector<RootErrors>& parts);

}  // namespace imuposer
