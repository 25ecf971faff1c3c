// Training data: motions → virtual IMUs + 25 Hz pose targets, in shards, split by subject.
//
// Input: every AMASS-schema `.npz` below a folder (sorted by path); a clip's subject is its parent
// folder (AMASS's DATASET/SUBJECT/clip.npz). Subjects, not clips, are split into train and val, so no
// subject is in both. Each clip is processed and written as it comes (shards of bounded size), so
// AMASS-scale input never has to fit in memory.
//
// Shard `OUT/{train,val}_NNNN.npz`: acc (N,5,3) m/s² and ori (N,5,9) row-major rotations, in the
// location order lw rw lp rp h; pose (N,72) axis-angle and trans (N,3) at 25 Hz; starts (S+1,) the
// first frame of each sequence; meta (uint8 JSON: fps and per-sequence source, subject, mirrored,
// heading_deg: the turn applied; body: the drawn body's proportions or betas, with a body family). OUT/manifest.json lists the shards, the subjects of each split, and the clips skipped
// for having fewer than 3 frames (IMU synthesis takes a second difference; such a clip's subject
// still counts in the split).
//
// A run writes its shards into OUT/.synth-staging/ and moves them into place only when all are written,
// then manifest.json, then removes the shards of the previous manifest that the new one does not list:
// a run killed or stopped by a full disk before that leaves the previous dataset whole (moving the
// finished files is a few renames). One run at a time per folder: a second concurrent run into the same
// OUT is refused (InputError) through the lock OUT/.synth.lock.
//
// With `imu_dir` the IMUs are not synthesized: each clip's recorded IMU file (imu/imu_file.h; the same
// relative path below imu_dir, as `dataset import` writes them) is resampled to 25 Hz and turned about
// the vertical with its motion (the heading mode applies to both). Recorded IMUs cannot be mirrored (a
// left device's data is not a right device's), so no mirrored copies are made. This is how a model is
// fine-tuned on real devices (the paper: DIP-IMU subjects 1–8).
//
// Headings are drawn per sequence from a generator seeded by (seed, clip index, mirrored), so that a clip's
// sequences do not depend on the clips before it. Sharded (`shard`/`shards`): each shard writes its clips'
// sequences (the floats the shards store) to OUT/.synth-parts/clip-NNNNNNN.npz and a marker
// done-K-of-N holding the digest of the run's inputs (manifest.json's "inputs": motions and recorded IMUs by
// path, size and modification time, the body, every option); the shard that finds all N markers of that
// digest packs the parts, in clip order, into exactly the shards and manifest an unsharded run writes (byte
// for byte), then removes the parts. Shards of one run may run at once into the same OUT (only the packing
// is locked); a part or marker of another run stops the merge, naming it.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "imuposer/body/body_family.h"
#include "imuposer/body/body_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/motion/motion.h"

namespace imuposer {

struct SynthOptions {
  std::string motions_dir, out_dir;
  double val_fraction = 0.1;  // share of subjects, rounded (at least one when > 0 and there are two or more)
  std::vector<std::string> val_subjects;  // when not empty: exactly these subjects are validation (val_fraction unused)
  bool mirror = true;                     // also write each clip mirrored left ↔ right (not with imu_dir)
  std::string imu_dir;                    // recorded IMUs instead of virtual ones (empty: synthesize)
  // Each sequence (a clip and its mirror) turned about the vertical: calibrated = to face +Z at its
  // first frame, then by a uniform calibration error in ±heading_error_deg; random = by a uniform angle.
  HeadingMode heading = HeadingMode::calibrated;
  double heading_error_deg = 10;
  // Each virtual sequence synthesized on its own body drawn from this family of the given body
  // (body_family.h; issue 32), from a generator seeded by (seed, clip, mirrored) apart from the headings';
  // the root's travel scaled with the drawn body's legs. fixed: every sequence on the body as given.
  // Pose targets stay the motion's (the model predicts rotations). Not with recorded IMUs.
  BodyFamily bodies = BodyFamily::fixed;
  unsigned long long seed = 0;  // split, headings and errors are drawn from it: same seed, same bytes
  long shard_frames = 100000;   // a shard is written once it holds this many frames
  // Sharded runs (issue 30): this run makes the clips whose index mod `shards` is `shard` − 1 into
  // OUT/.synth-parts/, and the shard that finds every shard's marker there (with its inputs' digest) writes
  // the dataset from them; `merge`: only that step. See the header.
  int shard = 1, shards = 1;
  bool merge = false;
};

struct SynthSummary {
  int clips = 0, sequences = 0, shards = 0;
  long frames = 0;  // output frames (25 Hz), all sequences
  std::vector<std::string> train_subjects, val_subjects;
  std::vector<std::string> skipped;  // clips (relative paths) with fewer than 3 frames, left out
  bool complete = false;  // the dataset was written (a shard that is not the last one: false)
};

// Mirrors a motion left ↔ right (x → −x): left/right joints swap, rotations reflect.
Motion mirror_motion(const Motion& motion);

// Runs the pipeline. `progress(clips_done, clips_total, frames_done)` is called after each clip.
// Throws InputError for a missing or empty folder, an unreadable clip (naming it), or an existing
// non-folder at out_dir.
SynthSummary synthesize_dataset(const BodyModel& body, const SynthOptions& options,
                                const std::function<void(int, int, long)>& progress = {});

}  // namespace imuposer
