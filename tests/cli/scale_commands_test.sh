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

# Data-parallel training: 2 ranks with batch 3 train the model 1 rank trains with batch 6 (dropout 0: the ranks'
# dropout masks differ from one rank's). Tolerance 1e-5 on every weight and on the losses: the two sum each
# gradient in another order (float32, ~1e-7 relative per sum), which 2 epochs of Adam steps grow to ~4e-7 here.
"$bin" synth --motions "$tmp/motions" --out "$tmp/data" --val-subjects s2 >/dev/null 2>&1
train=(train --data "$tmp/data" --hidden 16 --threads 1 --dropout 0)
port=$((30000 + ($$ % 2000) * 4))
"$bin" "${train[@]}" --epochs 2 --batch-size 6 --out "$tmp/one.npz" >/dev/null 2>"$tmp/one.log"
"$bin" "${train[@]}" --epochs 2 --batch-size 3 --out "$tmp/two.npz" --world-size 2 --rank 1 --master 127.0.0.1:$port >/dev/null 2>"$tmp/r1.log" &
"$bin" "${train[@]}" --epochs 2 --batch-size 3 --out "$tmp/two.npz" --world-size 2 --rank 0 --master 127.0.0.1:$port >"$tmp/r0.out" 2>"$tmp/two.log"
check "train: rank 0 of 2 exits 0" test $? -eq 0
wait
check "train: rank 0 wrote the model" grep -qF "trained 2 epochs" "$tmp/r0.out"
/usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: train: 2 ranks x batch 3 = 1 rank x batch 6"; }
import io, json, sys, zipfile
import numpy as np
t = sys.argv[1]
def load(p):
    z = zipfile.ZipFile(p)
    w = {n: np.load(io.BytesIO(z.read(n))) for n in z.namelist() if n != "meta.npy"}
    meta = json.loads(bytes(np.load(io.BytesIO(z.read("meta.npy")))).decode())
    return w, meta
a, ma = load(t + "/one.npz")
b, mb = load(t + "/two.npz")
assert a.keys() == b.keys()
worst = max(float(np.abs(a[k] - b[k]).max()) for k in a)
assert worst < 1e-5, worst
for key in ("val_loss", "train_loss"):
    assert abs(ma["training"][key] - mb["training"][key]) < 1e-5, (key, ma["training"][key], mb["training"][key])
assert mb["training"]["ranks"] == 2
PY
# --resume for the whole group: both ranks continue from rank 0's checkpoint.
"$bin" "${train[@]}" --epochs 3 --batch-size 3 --out "$tmp/two.npz" --world-size 2 --rank 1 --master 127.0.0.1:$((port + 1)) --resume >/dev/null 2>&1 &
"$bin" "${train[@]}" --epochs 3 --batch-size 3 --out "$tmp/two.npz" --world-size 2 --rank 0 --master 127.0.0.1:$((port + 1)) --resume >"$tmp/r0b.out" 2>/dev/null
wait
check "train --resume: the group continues to epoch 3" grep -qF "trained 3 epochs" "$tmp/r0b.out"
# A rank killed mid-run: the other exits non-zero within 60 s, one line naming the group.
"$bin" "${train[@]}" --epochs 100000 --patience 100000 --batch-size 3 --out "$tmp/k.npz" --world-size 2 --rank 1 --master 127.0.0.1:$((port + 2)) >/dev/null 2>&1 &
victim=$!
( "$bin" "${train[@]}" --epochs 100000 --patience 100000 --batch-size 3 --out "$tmp/k.npz" --world-size 2 --rank 0 --master 127.0.0.1:$((port + 2)) >/dev/null 2>"$tmp/k0.err"; echo $? >"$tmp/k0.rc" ) &
survivor=$!
sleep 3
{ kill -9 $victim && wait $victim; } 2>/dev/null
start=$(date +%s)
while kill -0 $survivor 2>/dev/null && [ $(($(date +%s) - start)) -lt 90 ]; do sleep 0.2; done
check "train: a killed rank ends the other within 60 s" test $(($(date +%s) - start)) -le 60
check "… with exit 1" test "$(cat "$tmp/k0.rc" 2>/dev/null)" = 1
check "… and one error line naming the group (after its epoch lines)" test "$(grep -c 'error' "$tmp/k0.err")" -eq 1 -a -n "$(tail -1 "$tmp/k0.err" | grep -F 'a rank stopped')"
expect_exit "train --rank 2 --world-size 2" 2 "--rank: 2: a rank of 2 processes is 0 … 1" \
  "$bin" train --data "$tmp/data" --out "$tmp/x.npz" --world-size 2 --rank 2 --master 127.0.0.1:$port
expect_exit "train: --master without a port" 2 "--master: 'nohost': expected HOST:PORT" \
  "$bin" train --data "$tmp/data" --out "$tmp/x.npz" --world-size 2 --rank 1 --master nohost
expect_exit "train: several ranks without --master" 2 "--master" \
  "$bin" train --data "$tmp/data" --out "$tmp/x.npz" --world-size 2 --rank 1
expect_exit "train: an unreachable --master" 1 "--master 127.0.0.1:1: the 2 ranks did not meet within 3 s" \
  "$bin" train --data "$tmp/data" --out "$tmp/x.npz" --world-size 2 --rank 1 --master 127.0.0.1:1 --meet-timeout 3
check "… writes no model" test ! -e "$tmp/x.npz"

finish
