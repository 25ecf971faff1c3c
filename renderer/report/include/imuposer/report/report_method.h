// One method of a report (issue 29): what predicts each item's poses — a model file, another tool's
// predictions as files, or the mean-pose baseline. A report shows up to 4 methods side by side
// (figures/methods_video.h); its first method is the one `results.json` and `--baseline` are about.
#pragma once
#include <string>

#include "imuposer/motion/heading.h"

namespace imuposer {

struct ReportMethod {
  enum class Kind { model, predictions, mean_pose };
  std::string name = "imuposer";  // [A-Za-z0-9_.-]+: the panels' label, the tables' row, predictions/NAME/
  Kind kind = Kind::model;
  // model: a model file or TorchScript module ("" = the shipped model); predictions: a folder of
  // DIR/SEQ/COMBO.npz|npy|pt (scoring/prediction_folder.h), SEQ the motion's path below its motions folder;
  // mean_pose: the training motions (.npz below a folder) whose mean pose is predicted (scoring/mean_pose.h).
  std::string path;
  double prediction_fps = 25;  // predictions: the rate of .npy/.pt files
  // predictions: how the truth was framed for them (calibrated: facing +Z at frame 0, as `predict --motion`
  // frames it for the shipped model). Other framings are turned into the report's (the first method's).
  HeadingMode prediction_heading = HeadingMode::calibrated;
};

const char* report_method_kind_name(ReportMethod::Kind kind);  // "model" | "predictions" | "mean-pose"

// `--method` text: "NAME=model" (the shipped model), "NAME=model:FILE", "NAME=predictions:DIR",
// "NAME=mean-pose:DIR". OptionError("method") naming the text otherwise (a bad name, kind or missing path).
ReportMethod parse_report_method(const std::string& text);

// InputError naming `what` unless `name` is a method name ([A-Za-z0-9_.-]+, not . or ..).
void check_method_name(const std::string& name, const std::string& what);

}  // namespace imuposer
