// A body's digest (core/digest.h): everything of it that reaches what is made with it — its IMU sites and
// skinning (synthesized IMUs, meshes drawn, vertex errors) and its joints (the metrics). Report stamps and
// sharded runs use it to tell one body from another.
#pragma once
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

std::string body_digest(const BodyModel& body);

}  // namespace imuposer
