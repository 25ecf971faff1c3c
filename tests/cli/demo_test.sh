#!/usr/bin/env bash
# README command (1) at a small size: `imuposer demo` runs the whole pipeline on the embedded defaults
# (7 real motion-capture clips × 24 combinations), writes every output, and a rerun skips all of it.
# Usage: demo_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"

"$bin" demo --out "$tmp/demo" --size 160x90 >"$tmp/demo.out" 2>"$tmp/demo.err"
check "demo exits 0" test $? -eq 0
check "demo says the report is complete" grep -qF "168 rendered, 0 already done; complete — open $tmp/demo/index.html" "$tmp/demo.out"
check "demo wrote 168 videos" test "$(find "$tmp/demo/videos" -name '*.mp4' | wc -l)" -eq 168
for f in index.html results.json figures/accuracy_by_group.svg figures/accuracy_by_region.png figures/sample_meshes.png figures/table.md; do
  check "demo wrote $f" test -s "$tmp/demo/$f"
done
combinations=$(awk '/^  "combinations"/ { inside = 1; next } /^  "/ { inside = 0 } inside && /^    "(lw|rw|lp|rp|h)(_(lw|rw|lp|rp|h))*": \{/' "$tmp/demo/results.json" | wc -l)
check "results.json has all 24 combinations" test "$combinations" -eq 24
check "results.json says how each device is used" grep -qF '"device_use"' "$tmp/demo/results.json"
check "index.html plays the videos" grep -qF 'src="videos/walk/lw_rp_h.mp4"' "$tmp/demo/index.html"
check "no temporaries left" test -z "$(find "$tmp/demo" -name '*.tmp')"
"$bin" demo --out "$tmp/demo" --size 160x90 >"$tmp/demo2.out" 2>/dev/null
check "a rerun skips every item" grep -qF "0 rendered, 168 already done" "$tmp/demo2.out"
expect_exit "demo: bad size" 2 "--size: '10x10'" "$bin" demo --out "$tmp/d2" --size 10x10

finish
