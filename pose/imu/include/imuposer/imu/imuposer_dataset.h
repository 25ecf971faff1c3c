// The IMUPoser dataset (Mollyn et al., CHI 2023): one Python pickle per participant (P1 … P10) and
// activity, of torch tensors (pickle.dump): `imu` (N, 60) — 5 × acceleration (m/s², columns 0–14) then
// 5 × 3×3 orientation (row-major, columns 15–59), for lw, rw, lp, rp, h, in one global frame with the
// pose —, `pose` (N, 72) SMPL axis-angle, `trans` (N, 3, optional), `betas` (optional). The official
// walkthrough slices it the same way (imu[:, :15].view(-1, 5, 3), imu[:, 15:].view(-1, 5, 3, 3)).
// The files carry no frame rate: the caller gives it (`dataset import imuposer --fps`).
#pragma once
#include <optional>
#include <string>

#include "imuposer/imu/dip_imu.h"

namespace imuposer {

// Reads one sequence at `fps`. Returns nullopt and sets `skipped` when it holds NaN or fewer than 3
// frames; throws InputError naming the file and key for a file that is not in the layout.
std::optional<RecordedSequence> read_imuposer_sequence(const std::string& path, double fps, std::string& skipped);

}  // namespace imuposer
