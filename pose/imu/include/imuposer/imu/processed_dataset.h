// The official IMUPoser preprocessing's outputs (its scripts "1. preprocess_all.py" and
// "2. preprocess_all_to_imuposer_at_25fps.py"): torch.save files of lists, one item per sequence.
//   A set folder (processed_imuposer/AMASS/DATASET/, processed_imuposer/DIP_IMU/train|test/), 60 Hz:
//     pose.pt  (N, 24, 3) or (N, 72) SMPL axis-angle;  tran.pt (N, 3);  shape.pt (10);
//     the IMUs of 6 sites lw rw lp rp h pelvis (the pelvis is not used): accs.pt (N, 6, 3) + oris.pt
//     (N, 6, 3, 3) where recorded (DIP-IMU), else vacc.pt + vrot.pt (the official virtual IMUs).
//   A 25 Hz dict file (processed_imuposer_25fps/NAME.pt): joint, pose (N, 24, 3, 3), shape, tran,
//     acc (N, 6, 3), ori (N, 6, 3, 3).
// Both in the DIP/TransPose world (Y up; the preprocessing turns AMASS's Z-up into it), this project's
// motion frame; accelerations in m/s² (the ÷30 input scaling is applied later, as for every IMU).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "imuposer/imu/dip_imu.h"

namespace imuposer {

inline constexpr double kProcessedFolderFps = 60.0, kProcessedDictFps = 25.0;

struct ProcessedSequence {
  std::optional<RecordedSequence> data;  // nullopt: skipped (why in `skipped`)
  std::string skipped;
};

struct ProcessedSet {
  std::vector<ProcessedSequence> sequences;  // in the files' order
  std::string imus;                          // where its IMUs came from: "accs.pt, oris.pt (recorded)", …
  double fps = 0;
};

// True when `dir` holds a set (pose.pt).
bool is_processed_set_folder(const std::string& dir);

// Reads a set folder or a 25 Hz dict file; `fps` 0 takes the layout's rate (60 or 25). A sequence
// with NaN or fewer than 3 frames is skipped; a file outside the layout (a missing file or key, lists
// of different lengths, a wrong shape, frame counts that disagree, orientations that are not rotations
// within 0.05) throws InputError naming the file, key and item.
ProcessedSet read_processed_set(const std::string& path, double fps = 0);

}  // namespace imuposer
