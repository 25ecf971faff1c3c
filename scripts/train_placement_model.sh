#!/usr/bin/env bash
# Reproduces assets/models/placement.json, the IMU-only pocket-or-hand model (live/placement_classifier.h):
# imports HDM05 (actors bd, bk, dg for training, mm and tr to score) and CMU (subjects 1, 2, 3, 5, 6; 7 to
# score) from ../shared/data with `motion import`, trains on their virtual IMUs and scores on the held-out
# actors. Bandai-Namco is left out so the weights carry HDM05's CC BY-SA 3.0 alone. About a minute.
# Usage: scripts/train_placement_model.sh WORKDIR [OUT (assets/models/placement.json)]
set -eu
work=${1:?usage: train_placement_model.sh WORKDIR [OUT]}
src=$(cd "$(dirname "$0")/.." && pwd)
out=${2:-$src/assets/models/placement.json}
bin=$src/build/bin/imuposer
data=$src/../shared/data/mocap
cd "$src"
[ -d "$data/hdm05" ] || { echo "train_placement_model: $data/hdm05: no such folder (the open data)" >&2; exit 1; }
mkdir -p "$work"
rm -rf "$work/all" "$work/train" "$work/test"
"$bin" motion import "$data" --out "$work/all" >/dev/null  # subjects as folders: bd, …, 001, …
mkdir -p "$work/train" "$work/test"
for s in bd bk dg 001 002 003 005 006; do mv "$work/all/$s" "$work/train/"; done
for s in mm tr 007; do mv "$work/all/$s" "$work/test/"; done
"$bin" live placement --motions "$work/train" --eval "$work/test" --seed 0 --out "$out" --data "Virtual IMUs \
(imuposer live placement, seed 0, the embedded procedural body) of HDM05 actors bd, bk, dg (CC BY-SA 3.0; M. Müller \
et al., Documentation Mocap Database HDM05, Tech. Report CG-2007-2, Universität Bonn, 2007) and CMU subjects 1, 2, \
3, 5, 6 (mocap.cs.cmu.edu, created with funding from NSF EIA-0196217; free for all uses). Licence of this model: \
CC BY-SA 3.0 (from HDM05)."
