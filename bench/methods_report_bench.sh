#!/usr/bin/env bash
# A report of three methods against one (issue 29), measured in the same run on the sample clips at 1280×720:
#   one method   the shipped model (the report as before methods)
#   three        the shipped model, the same model's predictions as files (the first run's predictions/), and
#                the mean pose, with the difference panel (5 panels per frame, 3 × 2)
# Both on the same clips and combinations, each into a fresh folder. Target: three ≤ 2.5 × one.
# Usage: bench/methods_report_bench.sh [--combos LIST (lw,lw_rp_h)] [--build DIR (build)]   Exit: 0 met, 3 missed.
set -u
combos=lw,lw_rp_h
build=build
while [ $# -gt 0 ]; do
  case $1 in
    --combos) combos=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "methods_report_bench: unknown argument $1 (usage: bench/methods_report_bench.sh [--combos LIST] [--build DIR])" >&2; exit 2 ;;
  esac
done
bin=$build/bin/imuposer
[ -x "$bin" ] || { echo "methods_report_bench: $bin: not built (bash scripts/setup.sh)" >&2; exit 1; }
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/imuposer-methods-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
seconds() { /usr/bin/python3 -c 'import time; print(time.monotonic())'; }

t0=$(seconds)
"$bin" report --motions "$src/samples/mocap" --combos "$combos" --size 1280x720 --out "$work/one" >/dev/null 2>"$work/one.err" ||
  { cat "$work/one.err" >&2; exit 1; }
t1=$(seconds)
"$bin" report --motions "$src/samples/mocap" --combos "$combos" --size 1280x720 --method imuposer=model \
  --method files=predictions:"$work/one/predictions/report" --method mean=mean-pose:"$src/samples/mocap" \
  --difference mean,imuposer --out "$work/three" >/dev/null 2>"$work/three.err" || { cat "$work/three.err" >&2; exit 1; }
t2=$(seconds)
frames=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["frames"])' "$work/one/results.json")
items=$(find "$work/one/videos" -name '*.mp4' | wc -l)
/usr/bin/python3 - "$t0" "$t1" "$t2" "$frames" "$items" <<'PY'
import sys
t0, t1, t2, frames, items = map(float, sys.argv[1:])
one, three = t1 - t0, t2 - t1
print(f"report of {int(items)} items ({int(frames)} frames per combination) at 1280x720")
print(f"  one method                        {one:7.1f} s")
print(f"  three methods + difference panel  {three:7.1f} s = {three / one:.2f} x one   target <= 2.5: {'met' if three / one <= 2.5 else 'MISSED'}")
sys.exit(0 if three / one <= 2.5 else 3)
PY
