#!/usr/bin/env bash
# Reproduces the shipped model assets/models/imuposer_default.npz from ../shared/data/mocap:
# import every clip onto SMPL, split by actor (train: HDM05 bd bk dg + CMU subjects 1 2 3 5 6, with
# subject 6 as validation for early stopping; test: HDM05 mm tr + CMU subject 7, never trained on),
# and, unless --open-data-only, every Bandai-Namco dataset-2 clip (unpacked by scripts/setup.sh into
# build/data/; clips numbered 001–003 of each content and style held out for validation), then
# synthesize IMUs and train in three stages, each a fixed number of epochs (the shipped stages' 43, 46
# and 24: a stage's length does not depend on the machine's speed or load), each one background run on
# one core (about 92, 100 and 50 minutes on a quiet one):
#   1. base: every sequence turned to a random heading (the model learns every facing direction);
#   2. calibrated: fine-tuned from the base on sequences turned to face +Z at their start within
#      ±HEADING_ERROR degrees (as a calibrated live system and the real datasets are), with a loss on the
#      global orientation of the bones carrying a device (weight DEVICE_BONE_LOSS). Its model file says
#      `input_heading: calibrated`, so eval/report/predict face their motions forward the same way.
#   3. polish: fine-tuned from stage 2 on the same shards for POLISH_EPOCHS epochs with the learning rate
#      falling from 3e-4 to 0 (cosine).
# Outputs: WORKDIR/base.npz (stage 1: assets/models/imuposer_any_heading.npz), WORKDIR/calibrated.npz (stage 2)
# and WORKDIR/polished.npz (stage 3; stage 4 below adds root motion to it: WORKDIR/imuposer_default.npz).
# Resumable: rerun with --resume after an interruption (finished stages are kept).
# --polish-from FILE: skip stages 1 and 2 and polish FILE (how the shipped default was made from the
#   previous one; see docs/accuracy.md, "The shipped models").
# Stage 4 (issue 31): the root-motion network (foot contacts + root velocity, docs/pose-model.md "Root motion")
#   of stage 3's model, 30 epochs (ROOT_EPOCHS; H = ROOT_HIDDEN, 64) on the fixed-body calibrated shards with noise,
#   placement and tempo; the pose weights stay stage 3's bit for bit. --root-from FILE: skip stages 1–3 and add
#   root motion to FILE (how the shipped default was made from the previous one).
# Outputs: WORKDIR/polished.npz (stage 3) and WORKDIR/imuposer_default.npz (stage 4: the embedded default).
# Usage: bash scripts/train_shipped_model.sh WORKDIR [--resume] [--open-data-only] [--polish-from FILE] [--root-from FILE]
#   WORKDIR keeps motions, shards and checkpoints. Environment: HIDDEN (128), BASE_EPOCHS (43),
#   CALIBRATED_EPOCHS (46), POLISH_EPOCHS (24), THREADS (2; the shipped files: 1), BATCH (64),
#   NOISE (1: consumer-device noise augmentation), HEADING_ERROR (10), DEVICE_BONE_LOSS (0.25),
#   MAX_SECONDS (9000: a stage still running after 2.5 h of training, resumed time included, ends
#   there with its best model so far — on a slow machine, fewer epochs than the recipe; the metadata
#   records the epoch and seconds). Early stopping (patience 25 epochs) may end a stage sooner.
#   New people (issue 32, docs/accuracy.md "New people"): BODIES (fixed; proportions: stages 2 and 3 on
#   shards with a body drawn per sequence), PLACEMENT (0; 1: train --placement in stages 2 and 3), TEMPO
#   (empty; e.g. 0.8,1.25: train --tempo in stages 2 and 3). The shipped default is stage 3 polished with
#   all three: BODIES=proportions PLACEMENT=1 TEMPO=0.8,1.25 POLISH_EPOCHS=12 THREADS=1 ... --polish-from
#   STAGE3.npz (stages 1 and 2 were never trained with them, so they stay off by default).
# --open-data-only trains on HDM05 (CC BY-SA 3.0) and CMU alone: the weights carry no non-commercial term.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:?usage: train_shipped_model.sh WORKDIR [--resume] [--open-data-only]}
shift
resume=""
open_only=""
polish_from=""
root_from=""
while [ $# -gt 0 ]; do
  case "$1" in
    --resume) resume=1 ;;
    --open-data-only) open_only=1 ;;
    --root-from)
      [ $# -ge 2 ] || { echo "train_shipped_model.sh: --root-from needs a model file" >&2; exit 2; }
      root_from=$2
      shift
      [ -f "$root_from" ] || { echo "train_shipped_model.sh: --root-from $root_from: no such file" >&2; exit 1; }
      ;;
    --polish-from)
      [ $# -ge 2 ] || { echo "train_shipped_model.sh: --polish-from needs a model file" >&2; exit 2; }
      polish_from=$2
      shift
      [ -f "$polish_from" ] || { echo "train_shipped_model.sh: --polish-from $polish_from: no such file" >&2; exit 1; }
      ;;
    *) echo "train_shipped_model.sh: unknown option '$1' (expected --resume, --open-data-only, --polish-from FILE or --root-from FILE)" >&2; exit 2 ;;
  esac
  shift
done
bin=${BIN:-build/bin/imuposer}  # BIN: a copy of the binaries, so that rebuilding does not touch a running stage
BIN=$bin bash scripts/import_training_motions.sh "$work" ${open_only:+--open-data-only}
val=$(cat "$work/val_subjects")
[ -n "$root_from" ] && polish_from=$root_from  # stages 1–3 skipped too
if [ -z "$polish_from" ] && [ ! -f "$work/shards_train/manifest.json" ]; then  # stage 1's shards
  "$bin" synth --motions "$work/motions_train" --out "$work/shards_train" --val-subjects "$val" \
    --heading random
fi
bodies=${BODIES:-fixed}
calibrated=$work/shards_calibrated
[ "$bodies" = fixed ] || calibrated=$work/shards_calibrated_$bodies
if [ ! -f "$calibrated/manifest.json" ]; then
  "$bin" synth --motions "$work/motions_train" --out "$calibrated" --val-subjects "$val" \
    --heading calibrated --heading-error "${HEADING_ERROR:-10}" --bodies "$bodies"
fi
people=()  # stages 2 and 3
[ "${PLACEMENT:-0}" = 1 ] && people+=(--placement)
[ -n "${TEMPO:-}" ] && people+=(--tempo "$TEMPO")
people_note=""
[ "$bodies" = fixed ] || people_note="; stages 2 and 3 on a body drawn per sequence (synth --bodies $bodies)"
[ ${#people[@]} -eq 0 ] || people_note="$people_note; stages 2 and 3 with train ${people[*]}"
hdm05='HDM05: CC BY-SA 3.0 (M. Mueller et al., Documentation Mocap Database HDM05, Tech. Report CG-2007-2, Universitaet Bonn, 2007)'
cmu='CMU: free for all uses (mocap.cs.cmu.edu, NSF EIA-0196217)'
bn='Bandai-Namco Research Motiondataset-2: CC BY-NC 4.0 (M. Kobayashi et al., Motion Capture Dataset for Practical Use of AI-based Motion Editing and Stylization, arXiv:2306.08861, 2023)'
if [ -n "$open_only" ]; then
  train_desc="HDM05 actors bd, bk, dg (ASF/AMC); CMU subjects 1, 2, 3, 5 (iClone BVH)"
  val_desc="CMU subject 6 (early stopping)"
  data_licence="$hdm05; $cmu"
  licence="CC BY-SA 3.0 (the weights derive from HDM05, which is share-alike)"
else
  train_desc="HDM05 actors bd, bk, dg (ASF/AMC); CMU subjects 1, 2, 3, 5 (iClone BVH); Bandai-Namco dataset-2 clips 004 and up of every content and style (BVH)"
  val_desc="CMU subject 6 and Bandai-Namco dataset-2 clips 001-003 of every content and style (early stopping)"
  data_licence="$hdm05; $cmu; $bn"
  licence="CC BY-NC 4.0 and CC BY-SA 3.0: non-commercial use only, with attribution, share-alike (the weights derive from Bandai-Namco dataset-2 and HDM05); train with --open-data-only for weights without the non-commercial term"
fi
polish_note=""
[ -n "$polish_from" ] && polish_note="; stages 1 and 2 not run: stage 3 polished $(basename "$polish_from")"
[ -n "$root_from" ] && polish_note="; stages 1 to 3 not run: stage 4 (root motion) added to $(basename "$root_from")"
cat >"$work/meta.json" <<JSON
{
  "training_data": {
    "source": "../shared/data/mocap imported with \`imuposer motion import\`, virtual IMUs from \`imuposer synth\` on the embedded procedural body (mirrored; stage 1, base: random headings; stage 2, calibrated, and stage 3, polish (cosine learning rate): facing +Z at each clip's start within ±${HEADING_ERROR:-10} degrees)${polish_note}${people_note}",
    "train": "$train_desc",
    "validation": "$val_desc",
    "test": "HDM05 actors mm, tr; CMU subject 7 (never trained on)",
    "licence_of_data": "$data_licence"
  },
  "licence": "$licence"
}
JSON
noise=()
[ "${NOISE:-1}" = 1 ] && noise=(--noise)
shared=(--batch-size "${BATCH:-64}" --threads "${THREADS:-2}" --patience 25 --seed 0 --meta "$work/meta.json"
  --max-seconds "${MAX_SECONDS:-9000}" "${noise[@]}")
polish=("${shared[@]}" --epochs "${POLISH_EPOCHS:-24}" --lr-schedule cosine)
if [ -z "$polish_from" ] && [ ! -f "$work/base.done" ]; then
  base_resume=""
  [ -n "$resume" ] && [ -d "$work/base.npz.ckpt" ] && base_resume=1
  OPENBLAS_NUM_THREADS=1 "$bin" train --data "$work/shards_train" --out "$work/base.npz" --hidden "${HIDDEN:-128}" \
    "${shared[@]}" --epochs "${BASE_EPOCHS:-43}" ${base_resume:+--resume}
  touch "$work/base.done"
fi
if [ -z "$polish_from" ] && [ ! -f "$work/calibrated.done" ]; then
  cal_resume=""
  [ -n "$resume" ] && [ -d "$work/calibrated.npz.ckpt" ] && cal_resume=1
  OPENBLAS_NUM_THREADS=1 "$bin" train --data "$calibrated" --out "$work/calibrated.npz" \
    --finetune "$work/base.npz" --device-bone-loss "${DEVICE_BONE_LOSS:-0.25}" "${shared[@]}" "${people[@]}" --epochs "${CALIBRATED_EPOCHS:-46}" \
    ${cal_resume:+--resume}
  touch "$work/calibrated.done"
fi
if [ -z "$root_from" ] && [ ! -f "$work/polished.done" ]; then
  polish_resume=""
  [ -n "$resume" ] && [ -d "$work/polished.npz.ckpt" ] && polish_resume=1
  OPENBLAS_NUM_THREADS=1 "$bin" train --data "$calibrated" --out "$work/polished.npz" \
    --finetune "${polish_from:-$work/calibrated.npz}" --device-bone-loss "${DEVICE_BONE_LOSS:-0.25}" "${polish[@]}" "${people[@]}" \
    ${polish_resume:+--resume}
  touch "$work/polished.done"
fi
# Stage 4, root motion (issue 31): the root-motion network of stage 3's model (its pose weights kept bit for bit),
# on the fixed-body calibrated shards (their translation is the body's own: drawn bodies' travel is scaled),
# with noise, placement and tempo (velocities × tempo).
fixed_shards=$work/shards_calibrated
if [ ! -f "$fixed_shards/manifest.json" ]; then
  "$bin" synth --motions "$work/motions_train" --out "$fixed_shards" --val-subjects "$val" \
    --heading calibrated --heading-error "${HEADING_ERROR:-10}"
fi
root_resume=""
[ -n "$resume" ] && [ -d "$work/imuposer_default.npz.ckpt" ] && root_resume=1
OPENBLAS_NUM_THREADS=1 "$bin" train --data "$fixed_shards" --out "$work/imuposer_default.npz" \
  --finetune "${root_from:-$work/polished.npz}" --translation --translation-hidden "${ROOT_HIDDEN:-64}" \
  "${shared[@]}" --placement --tempo 0.8,1.25 --epochs "${ROOT_EPOCHS:-30}" --lr 1e-3 --lr-schedule cosine \
  ${root_resume:+--resume}
