// Scores as the paper reports them, and their file: per location combination, per the 12
// left/right-agnostic groups, and as 1-, 2- and 3-device means; results.json read and written.
// Torch-free, so `figure` and reports read results without the model library.
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "imuposer/imu/device_model.h"
#include "imuposer/scoring/metrics.h"

namespace imuposer {

// How much a location's device is used: over the scored combinations with the location present vs
// absent (means over combinations), its device bone's global rotation error (metrics.h) and the
// MPJVE of the limb it sits on (lw/rw: left/right arm, lp/rp: left/right leg, h: head). NaN where no
// combination falls on a side.
struct DeviceUse {
  std::string bone, region;
  double bone_rotation_deg_present = NAN, bone_rotation_deg_absent = NAN;
  double region_mpjve_cm_present = NAN, region_mpjve_cm_absent = NAN;
  int combinations_present = 0, combinations_absent = 0;
};

struct EvalResults {
  std::map<std::string, PoseErrors> combinations, groups, devices;  // devices: "1", "2", "3"
  std::map<std::string, DeviceUse> device_use;                      // per location name, from `combinations`
  // Other sensor sets than the 24 combinations (a method's own, e.g. "6imu"; prediction_folder.h): their
  // own rows, never in groups, devices or device_use. In results.json only when there are any.
  std::map<std::string, PoseErrors> other_sets;
  std::vector<std::string> missing;  // predictions scored from files: "SEQ/COMBO" without a file
  int sequences = 0;
  long frames = 0;  // per combination
  bool online = false, refined = false, noise = false;
  bool placement = false;  // devices moved and turned on their limbs (eval --placement; results.json only when true)
  bool recorded_imus = false;  // scored on recorded IMUs (eval --imu), not virtual ones
};

// Fills `r`'s combinations (frame-weighted means over their sequences), groups and devices from
// per-combination, per-sequence errors (what evaluate_model does after scoring; reports reuse it).
void aggregate_results(const std::map<std::string, std::vector<PoseErrors>>& per_combo,
                       const std::vector<LocationSet>& combinations, EvalResults& r);

// Fills r.device_use from r.combinations (aggregate_results and parse_results_json call it).
void compute_device_use(EvalResults& r);

// results.json: {"combinations": {"lw_rp_h": {"mpjre_deg", "mpjpe_cm", "mpjve_cm", "jitter",
// "regions_mpjpe_cm": {...}, "regions_mpjve_cm": {...}, "bone_rotation_deg": {"lw", ...}}, ...},
// "groups": {...}, "devices": {"1", "2", "3"}, "device_use": {"lw": {"bone", "region",
// "bone_rotation_deg": {"present", "absent"}, "region_mpjve_cm": {"present", "absent"},
// "combinations": {"present", "absent"}}, ...}, "sequences", "frames", "mode", "refined", "noise", "imus": "virtual" |
// "recorded", "placement": true when eval moved the devices; for models with root motion, each combination, group and
// device count also carries "root": {"clips", "path_m", "displacement_1s_cm", "displacement_5s_cm",
// "distance_error_pct", "distance_error_pct_median", "foot_skating_cm_s", "lowest_vertex_cm",
// "lowest_vertex_min_cm", "zero_translation": {...the same for standing still}, "truth": {"foot_skating_cm_s",
// "lowest_vertex_cm"}, counts, "clip_distance_error_pct": [...]} (root_metrics.h); and when there are any,
// "other_sets": {"6imu": {...}} and "missing": ["SEQ/COMBO", ...]}; keys stable, NaN written as null. Written
// atomically.
std::string results_json(const EvalResults& results);
// results.json back (figures, reports); InputError naming `what` for missing keys.
EvalResults parse_results_json(const std::string& text, const std::string& what);
// One PoseErrors as results.json writes it (plus "frames"), and back.
std::string pose_errors_json(const PoseErrors& errors);
PoseErrors parse_pose_errors_json(const std::string& text, const std::string& what);
void write_results_json(const EvalResults& results, const std::string& path);

}  // namespace imuposer
