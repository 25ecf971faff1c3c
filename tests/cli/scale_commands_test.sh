#!/usr/bin/env bash
# Runs split across processes (issue 30), as a cluster's job array runs them: `eval --shard K/N` + `--merge` and
# `synth --shard K/N` give byte for byte an unsharded run's outputs; bad shards and merges are one line each,
# the right exit code, nothing merged.
# Usage: scale_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"

# Five clips of three subjects (the sample clips).
mkdir -p "$tmp/motions/s1" "$tmp/motions/s2" "$tmp/motions/s3"
cp "$src/samples/mocap/walk.npz" "$src/samples/mocap/jog.npz" "$tmp/motions/s1/"
cp "$src/samples/mocap/kick.npz" "$tmp/motions/s2/"
cp "$src/samples/mocap/squat.npz" "$src/samples/mocap/reach.npz" "$tmp/motions/s3/"

# eval: unsharded, then 3 shards (the last completes the set), then an explicit merge.
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/whole.json" >/dev/null 2>&1
check "eval: the unsharded run" test -s "$tmp/whole.json"
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --shard 2/3 >"$tmp/s2.out" 2>/dev/null
check "eval --shard 2/3 waits for the others" grep -qF "wrote shard 2 of 3" "$tmp/s2.out"
check "… and writes no results yet" test ! -e "$tmp/split.json"
expect_exit "eval --merge with a shard missing" 1 "shard-1-of-3.json: missing" \
  "$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --merge
check "… merges nothing" test ! -e "$tmp/split.json"
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --shard 3/3 >/dev/null 2>&1
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --shard 1/3 >"$tmp/s1.out" 2>/dev/null
check "eval: the shard completing the set writes results.json" test -s "$tmp/split.json"
check "eval: 3 shards = one run, byte for byte" cmp -s "$tmp/whole.json" "$tmp/split.json"
rm "$tmp/split.json"
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --merge >/dev/null 2>&1
check "eval --merge: the same bytes again" cmp -s "$tmp/whole.json" "$tmp/split.json"
# A shard of another run: other combinations (a different digest) in the same parts folder.
cp "$tmp/split.json.parts/shard-3-of-3.json" "$tmp/keep.json"
"$bin" eval --motions "$tmp/motions" --combos lw --out "$tmp/other.json" --shard 3/3 >/dev/null 2>&1
cp "$tmp/other.json.parts/shard-3-of-3.json" "$tmp/split.json.parts/shard-3-of-3.json"
rm "$tmp/split.json"
expect_exit "eval --merge with a shard of another run" 1 "shard-3-of-3.json: a shard of another run" \
  "$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --merge
check "… merges nothing" test ! -e "$tmp/split.json"
cp "$tmp/keep.json" "$tmp/split.json.parts/shard-3-of-3.json"
touch "$tmp/motions/s3/reach.npz"  # a motion changed since the shards ran
expect_exit "eval --merge after a motion changed" 1 "a shard of another run" \
  "$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/split.json" --merge
expect_exit "eval --merge with no shards" 1 "no shards to merge" \
  "$bin" eval --motions "$tmp/motions" --out "$tmp/none.json" --merge
check "… writes nothing" test ! -e "$tmp/none.json"
expect_exit "eval --shard 0/2" 2 "--shard" "$bin" eval --motions "$tmp/motions" --out "$tmp/x.json" --shard 0/2
expect_exit "eval --shard 3/2" 2 "--shard" "$bin" eval --motions "$tmp/motions" --out "$tmp/x.json" --shard 3/2
expect_exit "eval --shard with --merge" 2 "--merge" "$bin" eval --motions "$tmp/motions" --out "$tmp/x.json" --shard 1/2 --merge
expect_exit "eval --shard with --predictions" 2 "--shard" "$bin" eval --motions "$tmp/motions" --predictions "$tmp" --out "$tmp/x.json" --shard 1/2

# synth: unsharded, then 2 shards side by side into one folder (the last packs), then a merge that finds it done.
"$bin" synth --motions "$tmp/motions" --out "$tmp/whole_synth" --shard-frames 100 >/dev/null 2>&1
check "synth: the unsharded run" test -s "$tmp/whole_synth/manifest.json"
"$bin" synth --motions "$tmp/motions" --out "$tmp/split_synth" --shard-frames 100 --shard 1/2 >"$tmp/sy1.out" 2>&1 &
"$bin" synth --motions "$tmp/motions" --out "$tmp/split_synth" --shard-frames 100 --shard 2/2 >"$tmp/sy2.out" 2>&1
wait
check "synth: 2 shards at once wrote the manifest" test -s "$tmp/split_synth/manifest.json"
same=1
for f in $(cd "$tmp/whole_synth" && ls); do cmp -s "$tmp/whole_synth/$f" "$tmp/split_synth/$f" || { same=0; echo "differs: $f"; }; done
check "synth: 2 shards = one run, every file byte for byte" test $same -eq 1 -a "$(ls "$tmp/whole_synth" | wc -l)" -eq "$(ls "$tmp/split_synth" | wc -l)"
check "synth: more than one dataset shard (the packing crossed clips)" test "$(ls "$tmp/whole_synth" | grep -c '^train_')" -ge 2
check "synth: the parts removed after the merge" test ! -e "$tmp/split_synth/.synth-parts"
"$bin" synth --motions "$tmp/motions" --out "$tmp/split_synth" --shard-frames 100 --merge >"$tmp/sy3.out" 2>&1
check "synth --merge after the merge: nothing to do, exit 0" grep -qF "shards to $tmp/split_synth" "$tmp/sy3.out"
"$bin" synth --motions "$tmp/motions" --out "$tmp/half_synth" --shard-frames 100 --shard 2/2 >/dev/null 2>&1
expect_exit "synth --merge with a shard missing" 1 "done-1-of-2: missing" \
  "$bin" synth --motions "$tmp/motions" --out "$tmp/half_synth" --shard-frames 100 --merge
check "… writes no dataset" test ! -e "$tmp/half_synth/manifest.json"
expect_exit "synth --merge with other options (another run's shard)" 1 "a shard of another run" \
  "$bin" synth --motions "$tmp/motions" --out "$tmp/half_synth" --shard-frames 120 --merge
expect_exit "synth --shard 0/2" 2 "--shard" "$bin" synth --motions "$tmp/motions" --out "$tmp/x" --shard 0/2
expect_exit "synth --shard 2/1" 2 "--shard" "$bin" synth --motions "$tmp/motions" --out "$tmp/x" --shard 2/1
expect_exit "synth --merge of nothing" 1 "no shards to merge" "$bin" synth --motions "$tmp/motions" --out "$tmp/nothing" --merge

finish
