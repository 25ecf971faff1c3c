// The CI regression gate (issue 29): a report's results against a baseline report's, per combination, so
// that a research repository's CI fails when a change makes the model worse.
// A metric has regressed when it rose by more than the threshold: "5%" (relative, every metric: MPJRE, MPJPE,
// MPJVE, jitter) or "0.3cm" (absolute, the metrics in cm: MPJPE and MPJVE; MPJRE and jitter then shown, not
// gated). Combinations scored in only one of the two are listed, not counted as regressions.
// The images of each regressed combination's worst frame: report/regression_images.h.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "imuposer/scoring/results.h"

namespace imuposer {

struct RegressionThreshold {
  double value = 5;
  bool percent = true;  // else centimetres
};
// "5%" or "0.3cm" (a finite number ≥ 0 and its unit); InputError saying what is expected otherwise.
RegressionThreshold parse_regression_threshold(const std::string& text);
std::string threshold_name(const RegressionThreshold& t);  // "5%", "0.3 cm"

struct MetricChange {
  std::string metric;  // "mpjve_cm", "mpjpe_cm", "mpjre_deg", "jitter"
  double baseline = 0, now = 0;
  bool gated = false, regressed = false;
};
struct CombinationChange {
  std::string combination;
  std::vector<MetricChange> metrics;
  bool regressed = false;
};
struct RegressionReport {
  RegressionThreshold threshold;
  std::vector<CombinationChange> combinations;  // in both, in the supported order
  std::vector<std::string> only_baseline, only_now;
  int regressed = 0;  // combinations with a regressed metric
};

RegressionReport compare_results(const EvalResults& baseline, const EvalResults& now, const RegressionThreshold& t);

// DIR/regressions.md (a table of every combination's changes, the regressed ones first, marked) and
// DIR/regressions.json ({"threshold", "regressed": N, "combinations": [{"combination", "regressed",
// "metrics": {NAME: {"baseline", "now", "change", "gated", "regressed"}}}], "only_baseline", "only_now"}),
// both written atomically. `images`: combination → its worst-frame image (relative to DIR), linked from both.
void write_regression_report(const RegressionReport& report, const std::string& baseline_dir, const std::string& dir,
                             const std::map<std::string, std::string>& images = {});

}  // namespace imuposer
