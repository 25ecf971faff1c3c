// One entry point for motion files: AMASS `.npz` (read as is), `.bvh`, and `.amc` (with its `.asf`),
// the latter two retargeted onto SMPL (retarget.h).
#pragma once
#include <string>

#include "imuposer/body/body_model.h"
#include "imuposer/motion/motion.h"
#include "imuposer/motion/retarget.h"

namespace imuposer {

struct MotionImportOptions {
  std::string map;  // shipped map name or JSON file; empty: detect
  std::string asf;  // skeleton of an .amc; empty: found next to it (see find_asf_for)
  double fps = 0;   // .amc frame rate; 0: from HDM05's "_NNN" name suffix, else 120 (CMU)
  RetargetOptions retarget;
};

struct MotionImportReport {
  std::string format;  // "amass", "bvh", "asf/amc"
  RetargetReport retarget;
};

// Throws InputError naming the file for an unknown extension, a missing skeleton, or bad content.
Motion import_motion(const std::string& path, const BodyModel& body, const MotionImportOptions& options = {},
                     MotionImportReport* report = nullptr);

// The ASF skeleton of `amc`: in its folder, the one .asf whose name (without extension) the AMC's
// name starts with, longest first ("HDM_bd_squat_001_120.amc" → "HDM_bd.asf", "02_01.amc" → "02.asf"),
// else the only .asf there. InputError when none or several fit.
std::string find_asf_for(const std::string& amc);

// A motion file's subject (actor), for splits: HDM05 "HDM_bd_…" → "bd", CMU "02_01"/"002_01" → the
// number before '_', else the parent folder's name.
std::string motion_subject(const std::string& path);

}  // namespace imuposer
