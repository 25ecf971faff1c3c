// Device placement: where on its limb a device sits and how it is turned there (issue 32). Virtual IMUs
// are synthesized exactly at the body's sites (imu_synthesis.h); a real watch sits higher or lower on
// the forearm and turns on a loose band, a phone lies turned and shifted in the pocket. A Placement moves
// each location's device by an offset fixed in its bone's frame and turns it by a mounting rotation,
// and `apply_placement` changes a synthesized ImuSequence as that device would have measured:
//   acceleration += d²/dt² (R_bone(t) · offset)   (the lever arm; second difference at the sequence's
//                                                   rate, then the synthesis's 5-sample moving average)
//   orientation   = R_bone(t) · R_mount          (the device's frame, as the model would be given it)
// The bone frame is the site joint's (kSiteOrientationJoints) in SMPL's rest pose: X to the body's left,
// Y up, Z forward; the limb axis is ±X for the wrists (arms horizontal), −Y for the thighs, +Y for the head.
//
// How this combines with device noise (device_noise.h): placement is geometry (where the device is and
// how it is worn, within bounds drawn uniformly), noise is the sensor and its fusion (bias, white noise,
// tilt, heading drift, timing, drops) plus a small Gaussian calibration residual (misalignment_deg).
// Training applies placement first, then noise: ori = err · R_bone · R_mount · R_misalign.
#pragma once
#include <Eigen/Core>

#include <array>
#include <random>
#include <string>

#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

// The bounds of one location's draw; each quantity is uniform in [−bound, +bound].
struct PlacementBounds {
  double along_m = 0;      // offset along the limb axis (worn higher or lower)
  double across_m = 0;     // offset on each of the two axes across the limb (on top of the limb, to a side)
  double twist_deg = 0;    // rotation about the limb axis (a watch turning on its band, a phone turned in a pocket)
  double tilt_deg = 0;     // rotation about each of the two axes across the limb (a phone angled in a pocket)
};

struct PlacementModel {
  std::array<PlacementBounds, kLocationCount> bounds;  // lw rw lp rp h
  // Wrists: along ±4 cm, across ±1 cm, twist ±20°, tilt ±5°; pockets: along ±5 cm, across ±2 cm, twist
  // ±15°, tilt ±10°; head: ±1 cm, twist ±10° (about the vertical), tilt ±5°. The reasons are in the source.
  static PlacementModel defaults();
  // {"lw": {"along_m": ..., "across_m": ..., "twist_deg": ..., "tilt_deg": ...}, "rw": {...}, ...}: missing
  // locations and fields keep their defaults (e.g. every twist and tilt 0: offsets only). InputError naming
  // the file and field for unknown names or negative values.
  static PlacementModel from_json_file(const std::string& path);
  // The bounds in from_json_file's form, every location and field (for metadata and digests).
  std::string json() const;
};

struct Placement {
  std::array<Eigen::Vector3d, kLocationCount> offset;  // metres, bone frame
  std::array<Eigen::Matrix3d, kLocationCount> mount;   // device frame → bone frame
};

// The limb axis of `location` in its bone's rest frame (unit).
Eigen::Vector3d limb_axis(Location location);

// One placement of every location drawn from `model` (6 draws per location, in location order): the same
// rng state, the same placement.
Placement draw_placement(const PlacementModel& model, std::mt19937_64& rng);

// Changes `imu` (sites' free acceleration and bone orientations, as synthesize_imus writes them) in place
// to what the devices at `placement` measure. Positions (imu.position, if filled) move by R_bone · offset.
// Needs ≥ 3 frames for the lever arm (fewer: orientation only).
void apply_placement(ImuSequence& imu, const Placement& placement);

}  // namespace imuposer
