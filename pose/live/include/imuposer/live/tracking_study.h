// The paper's device-tracking study, replayed on virtual devices (issue 15): a participant enters 15
// device combinations in random order and goes through the same trials in each (the paper: walking,
// sitting down, standing up); between combinations devices are put on, taken off and moved, and the
// trials are scored tick by tick (25 Hz) against where each device really is.
//
// The participant: right-handed, the phone's app set up for the right side (its right pocket and hand),
// the watch on the left wrist. The 15 combinations (study_arrangements):
//   phone alone: right pocket, right hand, at the ear in a call; the watch alone; the earbuds alone;
//   with the watch: phone in the right pocket, the right hand, the left pocket, the left (watch) hand;
//   with the earbuds: phone in the right pocket, the right hand; the watch and earbuds;
//   all three: phone in the right pocket, the right hand, the left pocket.
// (Left placements differ from the setup: only the watch–phone UWB distance can place them.)
//
// What each device sends (live/packet.h datagrams, fed to a DeviceTracker in time order):
//   IMU at imu_rate from its site on the body (virtual IMUs of the trial's motion: pocket → the thigh
//   site, hand → the wrist, call → the head; the earbuds in their own axes); status every
//   status_period_s (phase drawn per device): the phone's screen, proximity and call; with the watch on,
//   every uwb_period_s the UWB distance between the watch's and the phone's sites on the mesh (a status
//   message with uwb alone); the watch and earbuds connected=on (the watch also moving=on), connected=off
//   once when taken off.
// Between combinations (change_s, not scored): devices leaving stop at a random time in its first half,
// devices joining start in it, a phone that moves does so at a random time in its first two thirds;
// its proximity changes as it moves, its screen event arrives up to screen_delay_max_s later (so a late
// event can reach into the first trial). Noise: each status message misreads proximity with probability
// proximity_flicker; UWB has Gaussian error uwb_sigma_m. All of it drawn from `seed`.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/live/device_tracker.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

// The study's 15 combinations, in the order listed above.
std::vector<Arrangement> study_arrangements();

struct StudyOptions {
  std::uint64_t seed = 0;
  double imu_rate = 50;             // IMU samples per second per device
  double status_period_s = 0.5;     // the status messages' period
  double uwb_period_s = 0.5;        // the phone's UWB ranging, in status messages of its own
  double change_s = 3;              // between combinations
  double trial_s = 10;              // a shorter trial clip plays forwards and backwards until this long
  bool status = true;               // false: no device sends status (IMU only)
  double screen_delay_max_s = 1.5;  // a phone's screen event, late by 0 to this (uniform)
  double proximity_flicker = 0.05;  // share of a phone's status messages with proximity misread
  double uwb_sigma_m = 0.08;        // Gaussian UWB distance error
  TrackingOptions tracking;
};

// One device's score: every trial tick, its tracked place against the truth (imu/device_model.h's
// place names: "none" when not on the body).
struct DeviceScore {
  long ticks = 0, correct = 0;                                   // all trial ticks
  long worn_ticks = 0, worn_correct = 0;                         // those where the device is on the body
  std::map<std::string, std::map<std::string, long>> confusion;  // truth → tracked → ticks
  double accuracy() const { return ticks ? static_cast<double>(correct) / ticks : 0; }
  double worn_accuracy() const { return worn_ticks ? static_cast<double>(worn_correct) / worn_ticks : 0; }
  void add(const std::string& truth, const std::string& tracked, bool worn);
};

struct StudyCombination {
  Arrangement truth;
  std::array<DeviceScore, kDeviceKinds> devices;  // by DeviceKind
};

struct StudyResult {
  std::array<DeviceScore, kDeviceKinds> devices;                // by DeviceKind, over the whole study
  std::vector<StudyCombination> combinations;                   // in the order entered
  std::vector<std::string> trials;                              // the trials' names, in order
  std::vector<std::array<DeviceScore, kDeviceKinds>> by_trial;  // per trial (that order), over all combinations
  long datagrams = 0;
  double seconds = 0;  // the study's length
};

// `trials`: (name, motion) gone through in each combination, in order; each at least 1 s long (clips
// shorter than trial_s play forwards and backwards, the horizontal translation held, until trial_s).
// Throws InputError for no trials or a trial too short.
StudyResult run_tracking_study(const BodyModel& body, const std::vector<std::pair<std::string, Motion>>& trials,
                               const StudyOptions& options = {});

}  // namespace imuposer
