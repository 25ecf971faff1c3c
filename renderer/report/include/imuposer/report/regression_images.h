// The CI gate's pictures (issue 29): for each regressed combination, the frame where the report's first
// method got most worse against the baseline report, drawn as ground truth | baseline | now | difference
// (now's per-vertex error minus the baseline's; figures/methods_video.h). Both reports keep their
// predictions (predictions/METHOD/SEQ/COMBO.npz), so nothing is predicted again.
#pragma once
#include <map>
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/report/report.h"
#include "imuposer/scoring/regression_gate.h"

namespace imuposer {

// OUT/regressions/COMBO.png (1280×720) per regressed combination of `gate` (OUT = options.out_dir, a finished report).
// The worst frame: over the report's sequences that both reports hold, the largest rise of the per-frame MPJVE.
// Returns combination → the image's path relative to OUT; a combination without a baseline prediction (a
// baseline made before reports kept them) gets none. InputError for an unreadable prediction.
std::map<std::string, std::string> write_regression_images(const BodyModel& body, const ReportOptions& options,
                                                           const RegressionReport& gate,
                                                           const std::string& baseline_dir);

}  // namespace imuposer
