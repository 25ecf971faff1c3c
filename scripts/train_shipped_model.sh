#!/usr/bin/env bash
# Reproduces the shipped model assets/models/imuposer_default.npz from ../shared/data/mocap:
# import every clip onto SMPL, split by actor (train: HDM05 bd bk dg + CMU subjects 1 2 3 5 6, with
# subject 6 as validation for early stopping; test: HDM05 mm tr + CMU subject 7, never trained on),
# synthesize IMUs, train. Resumable: rerun with --resume after an interruption.
# Usage: bash scripts/train_shipped_model.sh WORKDIR [--resume]   (WORKDIR keeps motions, shards, checkpoints)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:?usage: train_shipped_model.sh WORKDIR [--resume]}
resume=${2:-}
bin=build/bin/imuposer
data=../shared/data/mocap
mkdir -p "$work"
if [ ! -f "$work/shards_train/manifest.json" ]; then
  "$bin" motion import "$data" --out "$work/motions_all" >/dev/null
  rm -rf "$work/motions_train" "$work/motions_test"
  mkdir -p "$work/motions_train" "$work/motions_test"
  for s in bd bk dg 001 002 003 005 006; do mv "$work/motions_all/$s" "$work/motions_train/"; done
  for s in mm tr 007; do mv "$work/motions_all/$s" "$work/motions_test/"; done
  "$bin" synth --motions "$work/motions_train" --out "$work/shards_train" --val-subjects 006
  "$bin" synth --motions "$work/motions_test" --out "$work/shards_test" --val-fraction 0 --no-mirror --no-random-heading
fi
cat >"$work/meta.json" <<'JSON'
{
  "training_data": {
    "source": "../shared/data/mocap imported with `imuposer motion import`, virtual IMUs from `imuposer synth` on the embedded procedural body (mirrored, random heading)",
    "train": "HDM05 actors bd, bk, dg (ASF/AMC); CMU subjects 1, 2, 3, 5 (iClone BVH)",
    "validation": "CMU subject 6 (early stopping)",
    "test": "HDM05 actors mm, tr; CMU subject 7 (never trained on)",
    "licence_of_data": "HDM05: CC BY-SA 3.0 (M. Mueller et al., Documentation Mocap Database HDM05, Tech. Report CG-2007-2, Universitaet Bonn, 2007); CMU: free for all uses (mocap.cs.cmu.edu, NSF EIA-0196217)"
  },
  "licence": "CC BY-SA 3.0 (the weights derive from HDM05, which is share-alike)"
}
JSON
OPENBLAS_NUM_THREADS=1 "$bin" train --data "$work/shards_train" --out "$work/imuposer_default.npz" --hidden "${HIDDEN:-128}" \
  --batch-size 64 --threads "${THREADS:-2}" --epochs "${EPOCHS:-300}" --patience 25 --seed 0 --meta "$work/meta.json" ${resume:+--resume} \
  ${MAX_SECONDS:+--max-seconds "$MAX_SECONDS"}
