#include "imuposer/imu/placement.h"

#include <cmath>

#include "imuposer/core/error.h"
#include "imuposer/core/json_file.h"

#include "imuposer/core/rotation.h"

namespace imuposer {
namespace {
constexpr double kDeg = M_PI / 180.0;

// A bound's name in JSON (from_json_file, json) and its field.
constexpr std::pair<const char*, double PlacementBounds::*> kBoundFields[] = {{"along_m", &PlacementBounds::along_m},
                                                                            {"across_m", &PlacementBounds::across_m},
                                                                            {"twist_deg", &PlacementBounds::twist_deg},
                                                                            {"tilt_deg", &PlacementBounds::tilt_deg}};
}  // namespace

// Bounds (design choices from how the devices are worn, not measured on people):
// - wrists: a watch sits on the distal forearm, between the wrist bone and a few centimetres up (along
//   ±4 cm); the band lets the case ride a little to a side (across ±1 cm) and turn about the forearm on a
//   loose band (twist ±20°; a snug band: a few degrees); the case rests on the forearm's curve (tilt ±5°).
// - pockets: a front pocket is some 15 cm deep and a phone moves in it by several centimetres (along
//   ±5 cm, across ±2 cm); it lies turned about the thigh and angled against it (twist ±15°, tilt ±10°).
// - head: earbuds sit in the ear canal, a centimetre either way from the site (±1 cm), at a
//   person-specific angle (twist ±10° about the vertical, tilt ±5°).
PlacementModel PlacementModel::defaults() {
  PlacementModel m;
  const PlacementBounds wrist{0.04, 0.01, 20, 5}, pocket{0.05, 0.02, 15, 10}, head{0.01, 0.01, 10, 5};
  m.bounds = {wrist, wrist, pocket, pocket, head};
  return m;
}

PlacementModel PlacementModel::from_json_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "placement model");
  if (!j.is_object()) throw InputError(path + ": expected an object of locations (lw, rw, lp, rp, h)");
  PlacementModel m = defaults();
  for (const auto& [location, fields] : j.items()) {
    int l = 0;
    while (l < kLocationCount && location != kLocationNames[static_cast<std::size_t>(l)]) ++l;
    if (l == kLocationCount) throw InputError(path + ":" + location + ": unknown location (expected lw, rw, lp, rp or h)");
    if (!fields.is_object()) throw InputError(path + ":" + location + ": expected an object");
    PlacementBounds& b = m.bounds[static_cast<std::size_t>(l)];
    for (const auto& [key, value] : fields.items()) {
      double* field = nullptr;
      for (const auto& [name, member] : kBoundFields)
        if (key == name) field = &(b.*member);
      if (!field) throw InputError(path + ":" + location + "." + key + ": unknown placement bound");
      if (!value.is_number() || !(value.get<double>() >= 0) || value.get<double>() > 180)
        throw InputError(path + ":" + location + "." + key + ": expected a number in [0, 180]");
      *field = value.get<double>();
    }
  }
  return m;
}

std::string PlacementModel::json() const {
  nlohmann::ordered_json j;
  for (int l = 0; l < kLocationCount; ++l) {
    nlohmann::ordered_json& loc = j[kLocationNames[static_cast<std::size_t>(l)]];
    for (const auto& [name, member] : kBoundFields) loc[name] = bounds[static_cast<std::size_t>(l)].*member;
  }
  return j.dump();
}

Eigen::Vector3d limb_axis(Location location) {
  switch (location) {
    case Location::lw: return {1, 0, 0};
    case Location::rw: return {-1, 0, 0};
    case Location::lp:
    case Location::rp: return {0, -1, 0};
    case Location::h: return {0, 1, 0};
  }
  return {0, 1, 0};
}

Placement draw_placement(const PlacementModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Placement p;
  for (int l = 0; l < kLocationCount; ++l) {
    const PlacementBounds& b = model.bounds[static_cast<std::size_t>(l)];
    const Eigen::Vector3d axis = limb_axis(static_cast<Location>(l));
    // The two axes across the limb: the rest frame's other two axes.
    const Eigen::Vector3d u = axis.x() != 0 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(1, 0, 0);
    const Eigen::Vector3d v = axis.cross(u);
    const double along = unit(rng), a1 = unit(rng), a2 = unit(rng), twist = unit(rng), t1 = unit(rng),
                 t2 = unit(rng);
    p.offset[l] = b.along_m * along * axis + b.across_m * (a1 * u + a2 * v);
    p.mount[l] = axis_angle_to_matrix(b.twist_deg * kDeg * twist * axis) *
                 axis_angle_to_matrix(b.tilt_deg * kDeg * (t1 * u + t2 * v));
  }
  return p;
}

void apply_placement(ImuSequence& imu, const Placement& placement) {
  const long n = imu.frame_count();
  const bool positions = static_cast<long>(imu.position.size()) == n;
  for (int l = 0; l < kLocationCount; ++l) {
    Track lever(n, 3);
    for (long i = 0; i < n; ++i) lever.row(i) = (imu.orientation[i][l] * placement.offset[l]).transpose();
    if (n >= 3) {
      const Track a = synthetic_acceleration(lever, imu.fps, imu.fps);
      for (long i = 0; i < n; ++i) imu.acceleration[i][l] += a.row(i).transpose();
    }
    for (long i = 0; i < n; ++i) {
      if (positions) imu.position[i][l] += lever.row(i).transpose();
      imu.orientation[i][l] = imu.orientation[i][l] * placement.mount[l];
    }
  }
}

}  // namespace imuposer
