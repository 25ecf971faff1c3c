// Consumer-device realism for synthesized IMUs: phones, watches and earbuds are far noisier than
// the Xsens suits of prior work. Off for evaluation by default; for training augmentation and
// robustness studies.
#pragma once
#include <random>
#include <string>

#include "imuposer/imu/device_model.h"
#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

// One device type's error budget. Defaults (NoiseModel::defaults) are justified in the source from
// datasheet-level figures.
struct DeviceNoise {
  double acc_white_noise = 0;            // m/s² RMS per axis per sample (at the output rate)
  double acc_bias = 0;                   // m/s² σ of a constant per-axis bias drawn per sequence
  double tilt_noise_deg = 0;             // ° RMS of per-sample orientation noise about horizontal axes
  double heading_drift_deg_per_min = 0;  // ° σ of the heading random walk after one minute
  double misalignment_deg = 0;           // ° σ of a constant device-to-bone rotation drawn per sequence
  double timestamp_jitter_ms = 0;        // ms σ of each sample's time
  double drop_rate = 0;                  // probability a sample is lost (the previous one is held)
  double max_rate_hz = 25;               // the device cannot stream faster than this
};

struct NoiseModel {
  DeviceNoise phone, watch, earbuds;
  static NoiseModel defaults();
  // {"phone": {"acc_white_noise": ..., ...}, "watch": {...}, "earbuds": {...}}: missing devices and
  // fields keep their defaults. Throws InputError naming the file and field for unknown names or
  // negative values.
  static NoiseModel from_json_file(const std::string& path);
};

// The device that provides `location` in `arrangement` (a watch before a phone in the hand; a phone
// before the earbud case in a pocket; earbuds before a phone at the ear), or nullptr if none.
const DeviceNoise* device_noise_at(const NoiseModel& model, const Arrangement& arrangement, Location location);

// Applies each present location's device noise to `imu` in place, drawing from `rng` (seeded by
// the caller: same seed, same result). Locations absent from the arrangement are left untouched
// (the model masks them anyway). Throws InputError if `imu` runs faster than a device's cap.
void apply_device_noise(ImuSequence& imu, const Arrangement& arrangement, const NoiseModel& model,
                        std::mt19937_64& rng);

// One of the valid arrangements whose locations are exactly `locations`, drawn uniformly from
// `rng` (so a combination's noise mixes the device types that can give it). Throws InputError for
// a set no arrangement gives.
Arrangement draw_arrangement(LocationSet locations, std::mt19937_64& rng);

}  // namespace imuposer
