// The IMU-only fallback for a phone that reports no status: in a pocket or in a hand, from its own motion
// and orientation over the last 2 s (issue 15, beyond the paper).
//
// Features of a window (placement_features), invariant to the phone's heading and to which way round it
// sits in a pocket:
//   0–2  |mean of the world's up direction in the device frame| per device axis (the phone's tilt:
//        upright along a standing thigh, flat on a sitting one, …)
//   3    1 − the length of that mean (how much the tilt varies)
//   4, 5 the mean and standard deviation of the angular rate (rad/s, from successive orientations)
//   6, 7 the mean and standard deviation of the free acceleration's magnitude (m/s²)
//   8    the mean |vertical free acceleration| (m/s²)
// A small network over standardized features (one hidden layer of kPlacementHidden tanh units, a
// sigmoid out) gives P(hand). It is trained on virtual IMUs of the open
// motion capture (`imuposer live placement`; the shipped weights: assets/models/placement.json, their
// data and licence inside): thigh sites as pockets (the phone turned 180° about its long axis or upside
// down at random), wrist sites as hands (turned up to ±30° about the forearm) — a phone carried in a
// hand as the wrist moves, which is the model's "hand"; not validated on real phones (none here).
//
// The world's up in the device world: the phone OSes' world frames are Z up (Android's rotation vector,
// iOS's xArbitraryZVertical), the default; after calibration, the calibrated vertical.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "imuposer/imu/imu_synthesis.h"

namespace imuposer {

inline constexpr int kPlacementFeatures = 9;
using PlacementFeatures = std::array<double, kPlacementFeatures>;

struct PlacementSample {
  double time = 0;                                                  // seconds, the sensor's clock
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // device → device world
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();           // free, m/s², device frame
};

// Features of time-ordered samples spanning ≥ 1 s (nullopt otherwise).
std::optional<PlacementFeatures> placement_features(const std::deque<PlacementSample>& window,
                                                    const Eigen::Vector3d& world_up = Eigen::Vector3d::UnitZ());

inline constexpr int kPlacementHidden = 16;

struct PlacementModel {
  // x' = (x − mean) / scale; h = tanh(W1 x' + b1); P(hand) = σ(w2·h + b2)
  PlacementFeatures mean{}, scale{};
  std::array<PlacementFeatures, kPlacementHidden> w1{};
  std::array<double, kPlacementHidden> b1{}, w2{};
  double b2 = 0;
  std::string data;  // what it was trained on, and that data's licence
  double p_hand(const PlacementFeatures& x) const;
};

// The shipped model (embedded assets/models/placement.json). Throws std::runtime_error when the build has none.
const PlacementModel& shipped_placement_model();
PlacementModel placement_model_from_json(const std::string& text, const std::string& what);
std::string placement_model_to_json(const PlacementModel& m);

// A virtual phone, as a real one would report it: the bone's orientation at `location` (the model's
// world, Y up) turned into a Z-up device world (the OSes'), with the phone mounted at `mount` in the
// bone's frame; the free acceleration in the device frame.
PlacementSample virtual_phone_sample(const ImuSequence& imu, int frame, int location, const Eigen::Matrix3d& mount,
                                     double time);
// How a phone sits in the bone's frame, drawn: in a pocket (`hand` false) turned 180° about the thigh
// and/or upside down; in a hand up to ±30° about the forearm.
Eigen::Matrix3d random_phone_mount(bool hand, std::mt19937_64& rng);
// Z up from the model's Y up: the OSes' device world for a phone whose world is the model's.
Eigen::Matrix3d os_world_from_model_world();

// Full-batch Adam on the mean log-loss plus `l2` on the weights, from weights drawn from `seed`
// (deterministic). `hand[i]`: 1 for a hand window, 0 for a pocket one. Throws std::invalid_argument unless
// both classes are present.
PlacementModel fit_placement_model(const std::vector<PlacementFeatures>& x, const std::vector<int>& hand,
                                   std::uint64_t seed = 0, double l2 = 1e-4, int iterations = 3000);

// Training or evaluation windows from motions (AMASS-schema files) on `body`: virtual IMUs at 50 Hz, 2 s
// windows every half second, at both thighs (label 0) and both wrists (label 1), each with its own drawn mount.
// Appends to `x` and `hand`; returns the number of motions used (those of at least 2 s).
struct BodyModel;
int placement_windows(const BodyModel& body, const std::vector<std::string>& motion_files, std::uint64_t seed,
                      std::vector<PlacementFeatures>& x, std::vector<int>& hand);

// Keeps one phone's last `window_s` of samples and says where it is (hysteresis: a placement changes once
// P(hand) passes 0.5 ± `margin`).
class PlacementTracker {
 public:
  explicit PlacementTracker(const PlacementModel& model, double window_s = 2.0, double margin = 0.1);
  void add(const PlacementSample& s);
  void set_world_up(const Eigen::Vector3d& up) { up_ = up.normalized(); }
  // nullopt until a window is full; true: in a hand.
  std::optional<bool> in_hand() const { return hand_; }
  static constexpr std::size_t kMaxWindowSamples = 1024;  // window_s of a 500 Hz phone
  std::size_t window_size() const { return window_.size(); }

 private:
  const PlacementModel& model_;
  double window_s_, margin_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  std::deque<PlacementSample> window_;
  std::optional<bool> hand_;
  int since_ = 0;  // samples since the last decision
};

}  // namespace imuposer
