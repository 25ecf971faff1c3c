#!/usr/bin/env bash
# The cost curve (issue 30): import → synth → one training epoch → eval (all 24 combinations) on 1×, 4× and
# 16× a fixed motion set — the seven sample clips (samples/mocap, 861 frames at 60 Hz, 14.4 s), copied under
# new subject names — each stage a fresh process, its wall time and peak resident memory (GNU time) printed.
# Time must grow linearly and peak memory stay within 1.5× of the smallest run's (training holds its training
# frames in memory, so its peak grows slowly with the data: docs/scale.md). Then one epoch on the 16× set with 2 ranks (train --world-size 2, a thread each)
# against 1 rank (2 threads), the same global batch, in the same run.
# Usage: bench/scale_bench.sh [--scales "1 4 16"] [--build DIR (build)]   Exit: 0 linear and flat, 3 not.
set -u
scales="1 4 16"
build=build
while [ $# -gt 0 ]; do
  case $1 in
    --scales) scales=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "scale_bench: unknown argument $1 (usage: bench/scale_bench.sh [--scales \"1 4 16\"] [--build DIR])" >&2; exit 2 ;;
  esac
done
bin=$(realpath "$build/bin/imuposer" 2>/dev/null)
[ -x "$bin" ] || { echo "scale_bench: $build/bin/imuposer: not built (bash scripts/setup.sh)" >&2; exit 1; }
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/imuposer-scale-bench.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT

stage() {  # NAME SCALE COMMAND...: one line "NAME SCALE seconds peak_MiB"
  local name=$1 scale=$2
  shift 2
  /usr/bin/time -f "%e %M" -o "$work/time" "$@" >"$work/$name.$scale.log" 2>&1 || { echo "scale_bench: $name ×$scale failed:" >&2; tail -3 "$work/$name.$scale.log" >&2; exit 1; }
  read -r s kb <"$work/time"
  printf "%-6s %4s× %8.1f s %8.0f MiB\n" "$name" "$scale" "$s" "$((kb / 1024))" | tee -a "$work/table"
}

printf "%-6s %5s %10s %12s\n" stage scale time "peak memory"
for k in $scales; do
  d=$work/x$k
  for i in $(seq 1 "$k"); do mkdir -p "$d/raw/subject$i" && cp "$src"/samples/mocap/*.npz "$d/raw/subject$i/"; done
  stage import "$k" "$bin" motion import "$d/raw" --out "$d/motions"
  stage synth "$k" "$bin" synth --motions "$d/motions" --out "$d/data" --val-fraction 0.25
  stage train "$k" "$bin" train --data "$d/data" --out "$d/model.npz" --epochs 1 --batch-size 8 --threads 2
  stage eval "$k" "$bin" eval --motions "$d/motions" --model "$d/model.npz" --out "$d/results.json"
done
# Two ranks against one on the largest set: one epoch, the same global batch (2 × 4 = 8).
k=${scales##* }
d=$work/x$k
port=$((31000 + ($$ % 1000) * 2))
t0=$(date +%s.%N)
"$bin" train --data "$d/data" --out "$d/r.npz" --epochs 1 --batch-size 4 --threads 1 --world-size 2 --rank 1 --master 127.0.0.1:$port >/dev/null 2>&1 &
"$bin" train --data "$d/data" --out "$d/r.npz" --epochs 1 --batch-size 4 --threads 1 --world-size 2 --rank 0 --master 127.0.0.1:$port >/dev/null 2>&1
wait
t1=$(date +%s.%N)
two=$(echo "$t1 - $t0" | bc)
one=$(awk -v k="$k" '$1 == "train" && $2 == k "×" { print $3 }' "$work/table")
/usr/bin/python3 - "$work/table" "$one" "$two" "$scales" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
one, two = float(sys.argv[2]), float(sys.argv[3])
scales = [int(s) for s in sys.argv[4].split()]
print(f"\ntraining one epoch on {scales[-1]}x: 1 rank (2 threads) {one:.1f} s, 2 ranks (1 thread each) {two:.1f} s: {one / two:.2f}x")
ok = True
for stage in ("import", "synth", "train", "eval"):
    t = {int(r[1].rstrip("×")): float(r[2]) for r in rows if r[0] == stage}
    m = {int(r[1].rstrip("×")): float(r[4]) for r in rows if r[0] == stage}
    lo, hi = scales[0], scales[-1]
    # Linear: the time per unit of data at the largest scale within 1.5x of the smallest's (fixed start-up
    # costs make small runs dearer per unit, never cheaper).
    per_lo, per_hi = t[lo] / lo, t[hi] / hi
    linear = per_hi <= 1.5 * per_lo
    flat = m[hi] <= 1.5 * m[lo]
    ok = ok and linear and flat
    print(f"{stage:6s} s per unit: {per_lo:.2f} at {lo}x, {per_hi:.2f} at {hi}x ({'linear' if linear else 'NOT LINEAR'}); "
          f"peak {m[lo]:.0f} → {m[hi]:.0f} MiB ({'flat' if flat else 'GROWS'})")
sys.exit(0 if ok else 3)
PY
