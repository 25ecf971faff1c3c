// Keyframed motions: a few poses in time, interpolated into a Motion — the demo's sample motions
// (samples/motions/*.json, compiled in) and anyone's hand-authored test motion.
//
//   {"description": "...", "fps": 60, "repeat": 3, "advance": [0, 0, 1.4],
//    "keyframes": [{"t": 0.0, "joints": {"left_hip": [-0.4, 0, 0], ...}, "translation": [0, 0, 0]}, ...]}
//
// Each keyframe is a pose file's object (pose_file.h: "joints" by name or "pose", "translation") plus
// its time `t` (seconds, increasing from 0); a keyframe with neither "joints" nor "pose" is the rest pose. Between
// keyframes every joint's axis-angle vector and the translation follow a cubic Hermite curve through the keyframes
// (Catmull–Rom tangents), so velocity is continuous and virtual IMUs see no spikes. `repeat` cycles (default 1) play
// the keyframes again, the last keyframe of one cycle being the first of the next (author loops with equal ends), each
// cycle shifted by `advance` (metres; e.g. walking forward). Frames are sampled at `fps`.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

// Throws InputError naming `what` and the field for bad JSON, fewer than two keyframes, times that do
// not increase, fps ≤ 0, repeat < 1, or a bad pose (pose_file.h).
Motion parse_keyframe_motion(const std::string& json_text, const BodyModel& body, const std::string& what);
Motion read_keyframe_motion(const std::string& path, const BodyModel& body);

// The sample motions compiled in from samples/motions/*.json: {(name, JSON text)}, sorted by name.
const std::vector<std::pair<std::string, std::string>>& sample_motion_texts();

}  // namespace imuposer
