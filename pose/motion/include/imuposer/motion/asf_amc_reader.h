// Acclaim ASF (skeleton) + AMC (motion) files, as CMU's and HDM05's mocap databases use → SkeletonClip.
// Hand-written: no Debian library reads them (assimp does not).
//
// ASF: `:units` (length: metres = value / length × 0.0254, as in CMU/HDM05 files with `length 0.45`;
// `angle deg|rad`), `:root` (order, axis, position, orientation), `:bonedata` (id, name, direction
// in the world frame of the zero pose, length, `axis X Y Z ORDER`, dof, limits) and `:hierarchy`.
// Each bone becomes a joint at the bone's start whose local rotation is C · M · C⁻¹ (C from `axis`,
// M from the AMC values: Rz·Ry·Rx for dof "rx ry rz", i.e. applied in the dof's order); a bone with
// no child bone gets an end joint "NAME/end" at its tip. The root joint is "root".
// AMC: `:FULLY-SPECIFIED`, `:DEGREES|:RADIANS`, then a frame number line followed by one line per bone
// with dof ("NAME v1 v2 …"); frames must be numbered consecutively and each must list every bone with
// dof, once (`:FULLY-SPECIFIED`). The frame rate is not in the files: `fps` (CMU and HDM05 record at 120).
// Errors (InputError naming the file and line): an unknown bone, a value count that does not match a
// bone's dof, an incomplete last frame (truncated file), missing sections, cycles in the hierarchy.
#pragma once
#include <string>
#include <string_view>

#include "imuposer/motion/skeleton_clip.h"

namespace imuposer {

SkeletonClip read_asf_amc(const std::string& asf_path, const std::string& amc_path, double fps);
// Skeleton only (no frames), and the motion of an AMC text on it.
SkeletonClip parse_asf(std::string_view text, const std::string& source);
void parse_amc(std::string_view text, const std::string& source, SkeletonClip& skeleton);

}  // namespace imuposer
