#!/usr/bin/env bash
# Writes samples/mocap/*.npz, the demo's real motion-capture clips, from ../shared/data/mocap: short
# clips of the held-out test people (HDM05 actors mm and tr, CMU subject 7 — never trained on), imported
# onto SMPL, resampled to 60 Hz and stored as float32 (AMASS schema). Licences: samples/README.md.
# Usage: bash scripts/make_sample_clips.sh   (after scripts/setup.sh has built build/bin/imuposer)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN:-build/bin/imuposer}
data=../shared/data/mocap
[ -d "$data" ] || { echo "make_sample_clips.sh: $data is missing" >&2; exit 1; }
mkdir -p samples/mocap
while read -r name source; do
  "$bin" motion import "$data/$source" --out "samples/mocap/$name.npz" --resample 60 --float32 >/dev/null
  echo "samples/mocap/$name.npz: $("$bin" motion info "samples/mocap/$name.npz")"
done <<'LIST'
walk cmu-iclone/007_01.bvh
jog hdm05/test/HDM_mm_jogLeftCircle4StepsRstart_011_120.amc
arm_circles hdm05/test/HDM_mm_rotateArmsBothBackward1Reps_011_120.amc
squat hdm05/test/HDM_mm_squat1Reps_037_120.amc
kick hdm05/test/HDM_tr_kickLFront1Reps_025_120.amc
throw hdm05/test/HDM_mm_throwBasketball_010_120.amc
reach hdm05/test/HDM_tr_grabHighR_023_120.amc
LIST
