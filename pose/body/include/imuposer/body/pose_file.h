// Pose JSON files (one frame), as `--pose POSE.json` takes them:
//
//   {"joints": {"left_elbow": [0, -1.2, 0], ...},   axis-angle (radians) by joint name; others identity
//    "translation": [x, y, z]}                       optional, metres
// or
//   {"pose": [[ax, ay, az] × #J] | [3·#J numbers], "translation": [...]}   every joint, body order
//
// Both "joints" and "pose" may not appear together.
#pragma once
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/body/pose.h"

namespace imuposer {

// Throws InputError naming the file (and field) for unreadable JSON, a wrong joint count, an unknown
// joint name, a non-numeric or NaN value.
Pose read_pose_file(const std::string& path, const BodyModel& body);
Pose parse_pose_json(const std::string& text, const BodyModel& body, const std::string& what);

}  // namespace imuposer
