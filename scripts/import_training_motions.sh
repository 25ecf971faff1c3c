#!/usr/bin/env bash
# Imports ../shared/data/mocap (and, unless --open-data-only, Bandai-Namco dataset-2 from build/data/) onto
# SMPL and splits it by actor, as the shipped model was trained: WORKDIR/motions_train (HDM05 bd bk dg, CMU
# 1 2 3 5 6, Bandai-Namco: clips 001-003 of every content and style in bandai_val/), WORKDIR/motions_test
# (HDM05 mm tr, CMU 7: never trained on) and WORKDIR/val_subjects (the subjects `synth --val-subjects`
# takes; written last, so an interrupted import starts again). Does nothing when val_subjects exists.
# Usage: bash scripts/import_training_motions.sh WORKDIR [--open-data-only]   (BIN: the imuposer binary)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:?usage: import_training_motions.sh WORKDIR [--open-data-only]}
open_only=""
[ "${2:-}" = --open-data-only ] && open_only=1
bin=${BIN:-build/bin/imuposer}
data=../shared/data/mocap
bandai=build/data/dataset/Bandai-Namco-Research-Motiondataset-2/data
[ -f "$work/val_subjects" ] && exit 0
if [ -z "$open_only" ] && [ ! -d "$bandai" ]; then
  echo "import_training_motions.sh: $bandai is missing (scripts/setup.sh unpacks it; or pass --open-data-only)" >&2
  exit 1
fi
mkdir -p "$work"
rm -rf "$work/motions_all" "$work/bandai_all" "$work/motions_train" "$work/motions_test"
"$bin" motion import "$data" --out "$work/motions_all" >/dev/null
mkdir -p "$work/motions_train" "$work/motions_test"
for s in bd bk dg 001 002 003 005 006; do mv "$work/motions_all/$s" "$work/motions_train/"; done
for s in mm tr 007; do mv "$work/motions_all/$s" "$work/motions_test/"; done
val=006
if [ -z "$open_only" ]; then
  "$bin" motion import "$bandai" --out "$work/bandai_all" >/dev/null
  mkdir -p "$work/motions_train/bandai" "$work/motions_train/bandai_val"
  find "$work/bandai_all" -name '*_00[123].npz' -exec mv -t "$work/motions_train/bandai_val/" {} +
  find "$work/bandai_all" -name '*.npz' -exec mv -t "$work/motions_train/bandai/" {} +
  val=006,bandai_val
fi
echo "$val" >"$work/val_subjects"
