// Retargeting a SkeletonClip onto SMPL's 24 joints → Motion (local rotations, root translation,
// metres, Y up, the clip's fps).
//
// World: the source's up axis (detected from head vs ankles, or given) is turned to +Y, lengths are
// converted to metres (the clip's unit, or detected from the skeleton's size: m, dm, cm or mm).
// Rest reference (RetargetRest):
//   first-frame / zero-pose — the source stands in a T-pose there (a leading T-pose frame, which is then
//     dropped when more frames follow; or the pose with every channel 0, as in ASF files). It is turned
//     to face +Z, and SMPL's global rotation of joint j is B_j = G_j(t) · G_j(rest)⁻¹: the source's
//     T-pose becomes SMPL's rest pose.
//   none — no usable rest pose (Reallusion CC_Base_* files: no T-pose frame, every bone along its local
//     +Y at zero). B_j = G_j(t) · C_j, with C_j the rotation average over the clip of G_j(t)⁻¹ · R_j(t), where
//     R_j comes from global positions alone: the fit of the child-branch directions where a joint has
//     several (pelvis, spine3), else the smallest rotation from the parent's frame onto the bone
//     direction (so on average a limb is untwisted against its parent; frame by frame its twist is the
//     source's). Leaves (feet, hands, head) take their parent's frame as R_j.
//   auto — first-frame if frame 0 is a T-pose, else zero-pose if that is one, else none. A T-pose: every
//     mapped limb and spine bone (from a joint with one child) within 30° of SMPL's rest direction.
// Then joints with one child — with a rest pose the limb joints (hips, knees, ankles, collars,
// shoulders, elbows, wrists), without one all of them — are turned by the smallest rotation that makes
// their SMPL bone point where the source's bone points (bone directions agree exactly; twist is kept).
// With a rest pose the spine, neck and head keep B_j: a source's straight T-pose spine stands for SMPL's
// curved one. So a source T-pose becomes SMPL's rest pose up to the source's own limb directions (HDM05's
// ASF zero pose has its legs 20° apart from vertical, which its standing frames undo).
// Pelvis: then turned by one rotation per clip onto the torso frame (hips left–right, the hips'
// midpoint to the neck up) as SMPL's rest pose has it, averaged over the upright frames: the source's
// root frame sits at a capture-specific angle to the body (HDM05 and CMU actors differed by −19° …
// +25° in pitch), so without this the pelvis's labels differ from actor to actor by more than a network
// can tell from IMUs. Other joints keep their global rotations.
// Root translation: the source pelvis trajectory scaled by the ratio of the body's leg length to the
// source's, lifted so that the lowest ankle/toe joint over the clip is as high above the floor
// (y = 0) as the source's.
// Frames with a non-finite value are filled by slerp between the nearest good frames; bad frames at the
// start or end are dropped. Errors (InputError): no frames, no good frame, an undetectable up axis or
// unit (pass them), map/skeleton mismatch.
#pragma once
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"
#include "imuposer/motion/retarget_map.h"
#include "imuposer/motion/skeleton_clip.h"

namespace imuposer {

enum class RetargetRest { kAuto, kFirstFrame, kZeroPose, kNone };

struct RetargetOptions {
  RetargetRest rest = RetargetRest::kAuto;
  char up = 0;                 // 0: detect; 'y' or 'z'
  double metres_per_unit = 0;  // 0: the clip's own unit (ASF), else detected
};

struct RetargetReport {
  std::string map;
  std::string rest;  // "first-frame", "zero-pose" or "none"
  char up = 'y';
  double metres_per_unit = 1;
  double translation_scale = 1;  // body leg length / source leg length
  int source_frames = 0;
  int dropped_rest_frame = 0;    // 1 when a leading T-pose frame was dropped
  int filled_frames = 0;         // non-finite frames filled by interpolation
  int trimmed_frames = 0;        // non-finite frames dropped at the start or end
  double pelvis_offset_deg = 0;  // the pelvis's turn onto the torso line (see "Pelvis" above), degrees
};

Motion retarget_to_smpl(const SkeletonClip& clip, const RetargetMap& map, const BodyModel& body,
                        const RetargetOptions& options = {}, RetargetReport* report = nullptr);

std::string to_string(RetargetRest rest);
// "auto", "first-frame", "zero-pose", "none"; InputError otherwise.
RetargetRest parse_retarget_rest(const std::string& text);

}  // namespace imuposer
