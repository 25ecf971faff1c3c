// Joint-name maps from a source skeleton (BVH/ASF) onto SMPL's 24 joints, in JSON:
//   {"name": "...", "description": "...", "joints": {"pelvis": "Hips", "left_hip": "LeftUpLeg", ...}}
// Keys are SMPL joint names (smpl_skeleton.h); a value is the source joint whose global rotation and
// position stand for that SMPL joint (for ASF skeletons: the bone that starts at the joint). A key set
// to null, or left out, marks an SMPL joint the source does not have: it keeps the identity local
// rotation. The pelvis must be mapped. Shipped maps (assets/maps/, embedded in the library):
// bandai-namco, cmu-asf, cmu-bvh, makehuman-classic, makehuman-default, reallusion-cc (sorted by name; detection
// tries them in this order).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/motion/skeleton_clip.h"

namespace imuposer {

struct RetargetMap {
  std::string name;
  std::array<std::string, kSmplJointCount> joints;  // source joint per SMPL joint; empty = not in the source
};

// `where` names the map in messages. Throws InputError for unknown SMPL names, non-string values,
// a missing pelvis, or one source joint used for two SMPL joints.
RetargetMap parse_retarget_map(const std::string& json_text, const std::string& where);
RetargetMap read_retarget_map(const std::string& path);

std::vector<std::string> shipped_retarget_map_names();
// Throws InputError for an unknown name, listing the shipped ones.
RetargetMap shipped_retarget_map(const std::string& name);

// `spec`: a shipped map's name or a JSON file; empty = the first shipped map whose every joint is in
// the clip (InputError naming the clip and the shipped maps when none fits).
RetargetMap choose_retarget_map(const SkeletonClip& clip, const std::string& spec);

// Checks the map against the clip: every named joint exists, and each mapped SMPL joint's source
// joint descends from its mapped SMPL parent's (so global rotations chain the same way).
void validate_retarget_map(const RetargetMap& map, const SkeletonClip& clip);

}  // namespace imuposer
