// BVH (Biovision hierarchy) files → SkeletonClip.
//
// Hand-written rather than assimp's BVH importer: the ASF/AMC reader needs a parser of its own
// anyway (assimp has none) and shares this one's lexer; assimp turns channels into float key frames
// and loses which channel a value came from (needed to name a bad value); and a crash the fuzzer finds
// in a system library is not one this project can fix.
//
// Accepted: any channel order and subset per joint, `End Site` blocks (kept as joints named "PARENT/end"), braces glued to words, CRLF.
// Errors (InputError naming the file and line): truncated hierarchy or motion, a frame whose value
// count differs from the hierarchy's channel count, frame counts that do not match `Frames:`, a frame
// time ≤ 0 (a rate within 0.01 of a whole number is rounded: files print 0.016667 for 60 Hz), repeated joint names,
// unknown channel names, nesting deeper than 512. Non-finite values are kept: the frame is reported as bad later (see
// retarget.h).
//
// Position channels: on the root they are added to its OFFSET (Reallusion and MakeHuman roots carry one).
// On other joints writers disagree: some store the joint's whole local position there (Bandai-Namco:
// every joint has 6 channels and at rest they equal the OFFSET; Blender reads them so), others a delta
// on the OFFSET (MakeHuman's tpose.bvh: zeros). One convention per file, from the first frame whose
// values are all finite: each non-root joint with position channels and a non-zero OFFSET votes for
// "position" when its values are nearer its OFFSET than zero; a strict majority of votes makes the
// values replace the OFFSET (SkeletonJoint::translation_replaces_offset), else they are added.
#pragma once
#include <string>
#include <string_view>

#include "imuposer/motion/skeleton_clip.h"

namespace imuposer {

SkeletonClip read_bvh(const std::string& path);
// `source` names the text in messages.
SkeletonClip parse_bvh(std::string_view text, const std::string& source);

}  // namespace imuposer
