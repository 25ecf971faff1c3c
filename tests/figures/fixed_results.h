// Results that do not depend on a model run: errors that grow with fewer devices and differ by body
// region, the same on every run (figure goldens, figure writing in other tests).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "imuposer/scoring/results.h"

namespace imuposer::test {

// Hand-made errors of the four headline metrics (the rest zero).
inline PoseErrors headline_errors(double mpjve_cm, double mpjpe_cm, double mpjre_deg, double jitter) {
  PoseErrors e;
  e.mpjve_cm = mpjve_cm;
  e.mpjpe_cm = mpjpe_cm;
  e.mpjre_deg = mpjre_deg;
  e.jitter = jitter;
  return e;
}

inline EvalResults fixed_results() {
  std::map<std::string, std::vector<PoseErrors>> per_combo;
  for (const LocationSet& c : supported_combinations()) {
    PoseErrors e;
    e.mpjve_cm = 20.0 - 2.5 * c.size() + 0.1 * c.bits;
    e.mpjpe_cm = 0.8 * e.mpjve_cm;
    e.mpjre_deg = 1.5 * e.mpjve_cm;
    e.jitter = 0.3 * c.size();
    e.region_mpjve_cm = {{"arms", 1.4 * e.mpjve_cm},
                         {"legs", 1.1 * e.mpjve_cm},
                         {"torso", 0.4 * e.mpjve_cm},
                         {"head", 0.6 * e.mpjve_cm}};
    e.region_mpjpe_cm = e.region_mpjve_cm;
    e.frames = 100;
    per_combo[c.name()] = {e};
  }
  EvalResults r;
  r.sequences = 1;
  r.frames = 100;
  aggregate_results(per_combo, supported_combinations(), r);
  return r;
}

}  // namespace imuposer::test
