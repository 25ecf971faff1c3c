// A model's digest (core/digest.h) over its metadata and weights: report stamps and sharded runs use it to
// tell one model from another (a TorchScript module without the official names: its metadata only).
#pragma once
#include <string>

#include "imuposer/model/pose_model.h"

namespace imuposer {

std::string model_digest(const PoseModel& model);

}  // namespace imuposer
