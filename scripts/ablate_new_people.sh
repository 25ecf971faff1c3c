#!/usr/bin/env bash
# Reproduces docs/accuracy.md's "New people" ablation (issue 32): the shipped default fine-tuned EPOCHS (12)
# epochs with the learning rate falling from 3e-4 to 0 (cosine), device-bone loss 0.25, noise on, one core
# each, under five recipes at equal compute —
#   control    the same calibrated shards, no new variation (what more fine-tuning alone does)
#   placement  + train --placement
#   offsets    + train --placement-model with every twist and tilt 0 (the devices moved, not turned)
#   tempo      + train --tempo 0.8,1.25
#   bodies     shards from synth --bodies proportions
#   all        the three together (the shipped default)
#   all_offsets  the three together, placement as offsets only
# then scores each (and the default itself) offline, noise off, on the test actors (HDM05 mm, tr, CMU 7 apart;
# the whole test set is their frame-weighted combination) and on validation motion (CMU 6; the 70 Bandai-Namco
# validation clips numbered 001): WORKDIR/runs/NAME/{test_mm,test_tr,test_007,val,val_bandai}.json.
# Prints the table (scripts/ablation_table.py). Resumable: a finished step is skipped. About 16 minutes of
# training (12 epochs at ~110 windows/s) and 5–10 of evaluation per recipe on a quiet core; LANES=2 runs two
# recipes at once.
# Usage: bash scripts/ablate_new_people.sh WORKDIR [RECIPE ...]   (BIN, EPOCHS, LANES)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:?usage: ablate_new_people.sh WORKDIR [control|placement|offsets|tempo|bodies|all|all_offsets ...]}
shift
recipes=("$@")
[ ${#recipes[@]} -gt 0 ] || recipes=(control placement offsets tempo bodies all all_offsets)
bin=${BIN:-build/bin/imuposer}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
BIN=$bin bash scripts/import_training_motions.sh "$work"
val=$(cat "$work/val_subjects")
if [ ! -d "$work/val_bandai001" ]; then  # the validation clips numbered 001 (links)
  mkdir -p "$work/val_bandai001.tmp"
  for f in "$work"/motions_train/bandai_val/*_001.npz; do [ -e "$f" ] && ln -sf "$(realpath "$f")" "$work/val_bandai001.tmp/"; done
  mv "$work/val_bandai001.tmp" "$work/val_bandai001"
fi
for family in fixed proportions; do
  [ -f "$work/shards_$family/manifest.json" ] ||
    "$bin" synth --motions "$work/motions_train" --out "$work/shards_$family" --val-subjects "$val" \
      --heading calibrated --heading-error 10 --bodies "$family" >/dev/null
done
score() {  # MODEL OUTDIR
  for s in mm tr 007; do
    [ -f "$2/test_$s.json" ] || "$bin" eval --model "$1" --motions "$work/motions_test/$s" --out "$2/test_$s.json" >/dev/null
  done
  [ -f "$2/val.json" ] || "$bin" eval --model "$1" --motions "$work/motions_train/006" --out "$2/val.json" >/dev/null
  [ -f "$2/val_bandai.json" ] ||
    "$bin" eval --model "$1" --motions "$work/val_bandai001" --out "$2/val_bandai.json" >/dev/null
}
recipe() {  # NAME
  local name=$1 out=$work/runs/$1 shards=$work/shards_fixed extra=()
  case "$name" in
    control) ;;
    placement) extra=(--placement) ;;
    offsets) extra=(--placement-model "$work/offsets_only.json") ;;
    tempo) extra=(--tempo 0.8,1.25) ;;
    bodies) shards=$work/shards_proportions ;;
    all) shards=$work/shards_proportions extra=(--placement --tempo 0.8,1.25) ;;
    all_offsets) shards=$work/shards_proportions extra=(--placement-model "$work/offsets_only.json" --tempo 0.8,1.25) ;;
    *) echo "ablate_new_people.sh: unknown recipe '$name' (control, placement, offsets, tempo, bodies, all, all_offsets)" >&2; return 2 ;;
  esac
  mkdir -p "$out"
  if [ ! -f "$out/model.done" ]; then
    local resume=()
    [ -d "$out/model.npz.ckpt" ] && resume=(--resume)
    "$bin" train --data "$shards" --out "$out/model.npz" --finetune assets/models/imuposer_default.npz \
      --device-bone-loss 0.25 --batch-size 64 --threads 1 --patience 25 --seed 0 --noise --epochs "${EPOCHS:-12}" \
      --lr-schedule cosine "${extra[@]}" "${resume[@]}" 2>"$out/train.log" >/dev/null
    touch "$out/model.done"
  fi
  score "$out/model.npz" "$out"
  echo "$name: $out"
}
echo '{"lw": {"twist_deg": 0, "tilt_deg": 0}, "rw": {"twist_deg": 0, "tilt_deg": 0}, "lp": {"twist_deg": 0, "tilt_deg": 0}, "rp": {"twist_deg": 0, "tilt_deg": 0}, "h": {"twist_deg": 0, "tilt_deg": 0}}' >"$work/offsets_only.json"
mkdir -p "$work/runs/default"
score assets/models/imuposer_default.npz "$work/runs/default"
lanes=${LANES:-1}
running=0
for r in "${recipes[@]}"; do
  recipe "$r" &
  running=$((running + 1))
  if [ "$running" -ge "$lanes" ]; then wait -n; running=$((running - 1)); fi
done
wait
python3 scripts/ablation_table.py "$work"
