#include "imuposer/imu/device_noise.h"

#include <cmath>

#include "imuposer/core/error.h"
#include "imuposer/core/json_file.h"
#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Sample i's value at time i + δ (in samples), by linear interpolation with its neighbours.
template <typename T, typename Lerp>
T at_jittered(const std::vector<T>& v, std::size_t i, double delta, Lerp lerp) {
  if (delta >= 0 && i + 1 < v.size()) return lerp(v[i], v[i + 1], delta);
  if (delta < 0 && i > 0) return lerp(v[i], v[i - 1], -delta);
  return v[i];
}

void read_device(const nlohmann::json& j, DeviceNoise& d, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected an object");
  const std::pair<const char*, double*> fields[] = {{"acc_white_noise", &d.acc_white_noise},
                                                    {"acc_bias", &d.acc_bias},
                                                    {"tilt_noise_deg", &d.tilt_noise_deg},
                                                    {"heading_drift_deg_per_min", &d.heading_drift_deg_per_min},
                                                    {"misalignment_deg", &d.misalignment_deg},
                                                    {"timestamp_jitter_ms", &d.timestamp_jitter_ms},
                                                    {"drop_rate", &d.drop_rate},
                                                    {"max_rate_hz", &d.max_rate_hz}};
  for (auto& [key, value] : j.items()) {
    bool known = false;
    for (const auto& [name, field] : fields)
      if (key == name) {
        if (!value.is_number() || value.get<double>() < 0)
          throw InputError(where + ":" + key + ": expected a number ≥ 0");
        *field = value.get<double>();
        known = true;
      }
    if (!known) throw InputError(where + ":" + key + ": unknown noise parameter");
  }
  if (d.drop_rate > 1) throw InputError(where + ":drop_rate: expected a probability (0–1)");
}

}  // namespace

// Defaults, from datasheet-level figures of current consumer parts (phone IMUs such as Bosch
// BMI260 / ST LSM6DSO, the same class in watches and earbuds) and of their software:
// - acc_white_noise: the raw noise density (~150 µg/√Hz ≈ 0.005 m/s² over 12.5 Hz) is small; what an
//   app sees as "linear acceleration" also carries gravity-removal error from a ~1° tilt error
//   (9.81 · sin 1° ≈ 0.17 m/s²). 0.1 m/s² (phone), 0.15 (watch: wrist jolts), 0.15 (earbuds).
// - acc_bias: zero-g offset ±40 mg (≈ 0.4 m/s²) is the datasheet bound before calibration; after
//   the OS's calibration about half: σ 0.2 m/s² (phone), 0.25 (watch, earbuds).
// - tilt_noise_deg: fused (game rotation vector) tilt accuracy ~1° RMS; 1.0 (phone), 1.5 (watch),
//   2.0 (earbuds: smaller parts, less filtering).
// - heading_drift_deg_per_min: without a magnetometer the heading integrates residual gyro bias
//   (~0.05 °/s after calibration ≈ 3°/min); 2 (phone), 3 (watch), 5 (earbuds).
// - misalignment_deg: a phone shifts in a pocket (σ 10°), a watch sits on the wrist (5°), earbuds
//   sit in the ear at a person-specific angle (10°).
// - timestamp_jitter_ms: the phone's own sensor (2 ms); watch and earbuds stream over Bluetooth LE
//   with connection-interval jitter (10 ms, 15 ms).
// - drop_rate: BLE packet loss of ~1–2 % for wearables (0.01 watch, 0.02 earbuds); 0.001 on the phone.
// - max_rate_hz: 25 Hz, the rate IMUPoser streams all devices at.
NoiseModel NoiseModel::defaults() {
  NoiseModel m;
  m.phone = {0.10, 0.20, 1.0, 2.0, 10.0, 2.0, 0.001, 25};
  m.watch = {0.15, 0.25, 1.5, 3.0, 5.0, 10.0, 0.01, 25};
  m.earbuds = {0.15, 0.25, 2.0, 5.0, 10.0, 15.0, 0.02, 25};
  return m;
}

NoiseModel NoiseModel::from_json_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "noise model");
  if (!j.is_object()) throw InputError(path + ": expected {\"phone\": {...}, \"watch\": {...}, \"earbuds\": {...}}");
  NoiseModel m = defaults();
  for (auto& [device, params] : j.items()) {
    DeviceNoise* d = device == "phone"     ? &m.phone
                     : device == "watch"   ? &m.watch
                     : device == "earbuds" ? &m.earbuds
                                           : nullptr;
    if (!d) throw InputError(path + ":" + device + ": unknown device (expected phone, watch or earbuds)");
    read_device(params, *d, path + ":" + device);
  }
  return m;
}

const DeviceNoise* device_noise_at(const NoiseModel& m, const Arrangement& a, Location l) {
  switch (l) {
    case Location::lw:
      if (a.watch == Watch::left_wrist) return &m.watch;
      return a.phone == Phone::left_hand ? &m.phone : nullptr;
    case Location::rw:
      if (a.watch == Watch::right_wrist) return &m.watch;
      return a.phone == Phone::right_hand ? &m.phone : nullptr;
    case Location::lp:
      if (a.phone == Phone::left_pocket) return &m.phone;
      return a.earbuds == Earbuds::case_left_pocket ? &m.earbuds : nullptr;
    case Location::rp:
      if (a.phone == Phone::right_pocket) return &m.phone;
      return a.earbuds == Earbuds::case_right_pocket ? &m.earbuds : nullptr;
    case Location::h:
      if (a.earbuds == Earbuds::head) return &m.earbuds;
      return a.phone == Phone::head ? &m.phone : nullptr;
  }
  return nullptr;
}

void apply_device_noise(ImuSequence& imu, const Arrangement& arrangement, const NoiseModel& model,
                        std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Draws are sequenced one per statement: argument evaluation order is unspecified in C++, and
  // the same seed must give the same noise with every compiler.
  auto gaussian3 = [&](double sigma) -> Eigen::Vector3d {
    const double x = normal(rng), y = normal(rng), z = normal(rng);
    return Eigen::Vector3d(x, y, z) * sigma;
  };
  const std::size_t n = imu.acceleration.size();
  for (int li = 0; li < kLocationCount; ++li) {
    const DeviceNoise* d = device_noise_at(model, arrangement, static_cast<Location>(li));
    if (!d) continue;
    if (imu.fps > d->max_rate_hz + 1e-9)
      throw InputError("IMUs at " + std::to_string(imu.fps) + " Hz exceed the device's " +
                       std::to_string(d->max_rate_hz) + " Hz cap");
    std::vector<Eigen::Vector3d> acc(n);
    std::vector<Eigen::Matrix3d> ori(n);
    for (std::size_t i = 0; i < n; ++i) {
      acc[i] = imu.acceleration[i][li];
      ori[i] = imu.orientation[i][li];
    }
    // Per sequence: bias and device-to-bone misalignment. Per sample: drift, tilt, noise, jitter, drops.
    const Eigen::Vector3d bias = gaussian3(d->acc_bias);
    const Eigen::Matrix3d misalign = axis_angle_to_matrix(gaussian3(d->misalignment_deg * kDeg));
    const double drift_step =
        d->heading_drift_deg_per_min * kDeg / std::sqrt(60.0 * imu.fps);  // random walk: σ grows as √t
    double heading = 0;
    for (std::size_t i = 0; i < n; ++i) {
      heading += drift_step * normal(rng);
      const double jitter = d->timestamp_jitter_ms * 1e-3 * imu.fps * normal(rng);  // in samples
      const Eigen::Vector3d a =
          at_jittered(acc, i, jitter, [](const Eigen::Vector3d& x, const Eigen::Vector3d& y, double u) {
            return Eigen::Vector3d((1 - u) * x + u * y);
          });
      const Eigen::Matrix3d r = at_jittered(
          ori, i, jitter, [](const Eigen::Matrix3d& x, const Eigen::Matrix3d& y, double u) { return slerp(x, y, u); });
      const double tilt_x = normal(rng) * d->tilt_noise_deg * kDeg, tilt_z = normal(rng) * d->tilt_noise_deg * kDeg;
      const Eigen::Vector3d tilt(tilt_x, 0, tilt_z);  // about X and Z (Y is up)
      const Eigen::Matrix3d err = axis_angle_to_matrix(Eigen::Vector3d(0, heading, 0)) * axis_angle_to_matrix(tilt);
      const bool dropped = i > 0 && uniform(rng) < d->drop_rate;
      if (dropped) {
        imu.acceleration[i][li] = imu.acceleration[i - 1][li];
        imu.orientation[i][li] = imu.orientation[i - 1][li];
      } else {
        imu.acceleration[i][li] = err * a + bias + gaussian3(d->acc_white_noise);
        imu.orientation[i][li] = err * r * misalign;
      }
    }
  }
}

Arrangement draw_arrangement(LocationSet locations, std::mt19937_64& rng) {
  static const std::vector<Arrangement> all = valid_arrangements();
  std::vector<Arrangement> matching;
  for (const Arrangement& a : all)
    if (a.locations() == locations) matching.push_back(a);
  if (matching.empty()) throw InputError("no device arrangement gives the locations '" + locations.name() + "'");
  return matching[std::uniform_int_distribution<std::size_t>(0, matching.size() - 1)(rng)];
}

}  // namespace imuposer
