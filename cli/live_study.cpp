// `imuposer live study [--trial NAME=MOTION.npz …] [--participants N] [--seed S] [--out FILE.json] [--body FILE]`
// The paper's device-tracking study replayed on virtual devices (live/tracking_study.h): each participant
// (a seed) enters the 15 combinations in random order and goes through the trials in each (default: the
// embedded walk and squat clips — the squat stands in for sitting down and standing up); scored tick by
// tick, with the devices' status messages and without them (IMU only). Prints per-device accuracy and
// writes the details (per combination, confusion matrices) to --out.
#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/live/tracking_study.h"
#include "imuposer/motion/sample_clips.h"

namespace imuposer::cli {

namespace {

nlohmann::ordered_json score_json(const DeviceScore& s) {
  nlohmann::ordered_json j;
  j["accuracy"] = s.accuracy();
  j["ticks"] = s.ticks;
  j["worn_accuracy"] = s.worn_accuracy();
  j["worn_ticks"] = s.worn_ticks;
  j["confusion"] = s.confusion;  // truth → tracked → ticks
  return j;
}

void merge(DeviceScore& into, const DeviceScore& s) {
  into.ticks += s.ticks;
  into.correct += s.correct;
  into.worn_ticks += s.worn_ticks;
  into.worn_correct += s.worn_correct;
  for (const auto& [truth, row] : s.confusion)
    for (const auto& [got, n] : row) into.confusion[truth][got] += n;
}

}  // namespace

void add_live_study(CLI::App& live) {
  auto* cmd = add_command(live, "live study");
  struct Args {
    std::vector<std::string> trials;
    int participants = 10;
    unsigned long long seed = 0;
    double uwb_hz = 2;
    std::string out, body;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--trial", a->trials,
                  "NAME=MOTION.npz, a trial every combination goes through, in order (default: the sample clips "
                  "walk and squat)");
  cmd->add_option("--participants", a->participants, "Participants (each its own seed and order)")
      ->default_val(10)
      ->check(CLI::Range(1, 1000));
  add_seed_option(*cmd, a->seed, "The first participant's seed");
  cmd->add_option("--uwb-hz", a->uwb_hz, "How often the phone reports its UWB distance to the watch")
      ->default_val(2)
      ->check(CLI::Range(0.2, 50.0));
  cmd->add_option("--out", a->out, "Write the details as JSON here");
  add_body_option(*cmd, a->body);
  cmd->callback([a] {
    std::vector<std::pair<std::string, Motion>> trials;
    for (const std::string& t : a->trials) {
      const std::size_t eq = t.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == t.size())
        throw CLI::ValidationError("--trial", t + ": expected NAME=MOTION.npz (e.g. walk=walk.npz)");
      for (const auto& [name, m] : trials)
        if (name == t.substr(0, eq)) throw CLI::ValidationError("--trial", t + ": a second trial named " + name);
      trials.emplace_back(t.substr(0, eq), read_amass_motion(t.substr(eq + 1)));
    }
    if (trials.empty())  // walking, then sitting down and standing up (a squat: no chair in the open data)
      for (const char* want : {"walk", "squat"})
        for (auto& [name, m] : sample_clips())
          if (name == want) trials.emplace_back(name, m);
    if (!a->out.empty()) check_output_file(a->out, "--out");  // before minutes of work
    const BodyModel body = load_body_or_default(a->body);
    nlohmann::ordered_json report;
    report["participants"] = a->participants;
    report["uwb_hz"] = a->uwb_hz;
    report["combinations"] = nlohmann::ordered_json::array();
    for (const Arrangement& c : study_arrangements()) report["combinations"].push_back(c.name());
    for (const bool status : {true, false}) {
      std::array<DeviceScore, kDeviceKinds> total;
      std::map<std::string, std::array<DeviceScore, kDeviceKinds>> by_combination;
      std::vector<std::array<DeviceScore, kDeviceKinds>> by_trial(trials.size());
      double seconds = 0;
      std::vector<std::string> names;
      for (int p = 0; p < a->participants; ++p) {
        StudyOptions o;
        o.seed = a->seed + static_cast<unsigned long long>(p);
        o.status = status;
        o.uwb_period_s = 1 / a->uwb_hz;
        const StudyResult r = run_tracking_study(body, trials, o);
        seconds += r.seconds;
        names = r.trials;
        for (int k = 0; k < kDeviceKinds; ++k) merge(total[k], r.devices[k]);
        for (std::size_t t = 0; t < r.by_trial.size(); ++t)
          for (int k = 0; k < kDeviceKinds; ++k) merge(by_trial[t][k], r.by_trial[t][k]);
        for (const StudyCombination& c : r.combinations)
          for (int k = 0; k < kDeviceKinds; ++k) merge(by_combination[c.truth.name()][k], c.devices[k]);
      }
      const char* label = status ? "with status" : "IMU only";
      std::cout << "study (" << label << "): " << a->participants << " participants × 15 combinations × trials ";
      for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? ", " : "") << names[i];
      std::cout << " (" << std::fixed << std::setprecision(0) << seconds / 60 << " min)\n";
      nlohmann::ordered_json j;
      for (int k = 0; k < kDeviceKinds; ++k) {
        std::cout << "  " << std::left << std::setw(8) << kDeviceKindNames[k] << std::right << std::setprecision(1)
                  << 100 * total[k].accuracy() << " % of ticks (" << 100 * total[k].worn_accuracy()
                  << " % while worn; by trial:";
        for (std::size_t t = 0; t < names.size(); ++t)
          std::cout << " " << names[t] << " " << 100 * by_trial[t][k].accuracy() << " %";
        std::cout << ")\n";
        j["devices"][kDeviceKindNames[k]] = score_json(total[k]);
      }
      for (std::size_t t = 0; t < names.size(); ++t)
        for (int k = 0; k < kDeviceKinds; ++k)
          j["by_trial"][names[t]][kDeviceKindNames[k]] = {{"accuracy", by_trial[t][k].accuracy()},
                                                          {"ticks", by_trial[t][k].ticks}};
      for (const auto& [name, scores] : by_combination)
        for (int k = 0; k < kDeviceKinds; ++k)
          j["by_combination"][name][kDeviceKindNames[k]] = {{"accuracy", scores[k].accuracy()},
                                                            {"ticks", scores[k].ticks}};
      report[status ? "with_status" : "imu_only"] = j;
    }
    if (!a->out.empty()) {
      write_text_file(a->out, report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
      std::cout << "wrote " << a->out << "\n";
    }
  });
}

}  // namespace imuposer::cli
