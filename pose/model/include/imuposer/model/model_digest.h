// A model's digest (core/digest.h) over its metadata and weights: report stamps and sharded runs use it to
// tell one model from another.
#pragma once
#include <string>

#include "imuposer/model/pose_model.h"

namespace imuposer {

// `source`: the file the model came from; a TorchScript module without the official names is digested by that
// file's bytes (its weights are not readable by name).
std::string model_digest(const PoseModel& model, const std::string& source = "");

}  // namespace imuposer
