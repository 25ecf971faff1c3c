#!/usr/bin/env bash
# End-to-end checks of `imuposer motion import` (and its hand-off to `motion info` and `synth`) as a
# user runs them: outputs, JSON keys, exit codes, one-line errors, nothing written on failure.
# Usage: motion_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"
"$(dirname "$bin")/write_test_motions" "$tmp/files" || { echo "FAIL: write_test_motions"; exit 1; }
bvh="$tmp/files/cmu_tpose.bvh"   # CMU-named skeleton: a T-pose frame, then a posed one (with a NaN)

# A single file (its posed frame has a NaN and is trimmed; the T-pose frame stays): written, readable by `motion info`, described as JSON.
"$bin" motion import "$bvh" --out "$tmp/m.npz" --json >"$tmp/import.json"
check "import exits 0" test $? -eq 0
for key in '"format": "bvh"' '"map": "cmu-bvh"' '"rest": "first-frame"' '"up": "z"' '"metres_per_unit": 0.01' '"trimmed_frames": 1' '"frames": 1'; do
  check "import JSON has $key" grep -qF -- "$key" "$tmp/import.json"
done
"$bin" motion info "$tmp/m.npz" --json >"$tmp/info.json"
check "motion info reads the import" grep -qF '"frames": 1' "$tmp/info.json"
check "motion info: 60 fps" grep -qF '"fps": 60.0' "$tmp/info.json"
"$bin" motion import "$tmp/m.npz" --out "$tmp/m2.npz" >/dev/null
"$bin" motion info "$tmp/m2.npz" --json >"$tmp/info2.json"
check "an AMASS .npz imports as itself" cmp -s "$tmp/info.json" "$tmp/info2.json"

# Resampled and stored as float32: half the bytes, the new rate, the same duration.
walk="$src/samples/mocap/walk.npz"   # 157 frames at 60 fps, 2.6 s
"$bin" motion import "$walk" --out "$tmp/b64.npz" >/dev/null
"$bin" motion import "$walk" --out "$tmp/b32.npz" --resample 30 --float32 >/dev/null
check "--resample 30 --float32 exits 0" test $? -eq 0
"$bin" motion info "$tmp/b32.npz" --json >"$tmp/b32.json"
"$bin" motion info "$tmp/b64.npz" --json >"$tmp/b64.json"
check "--resample 30: 30 fps" grep -qF '"fps": 30.0' "$tmp/b32.json"
check "--resample 30: 79 frames" grep -qF '"frames": 79' "$tmp/b32.json"
check "--resample keeps the duration" test "$(grep -o '"seconds": [0-9.]*' "$tmp/b32.json")" = "$(grep -o '"seconds": [0-9.]*' "$tmp/b64.json")"
check "--float32 stores float32 arrays" python3 -c 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); sys.exit(0 if all(b"<f4" in z.read(n)[:128] for n in ("poses.npy", "trans.npy")) else 1)' "$tmp/b32.npz"
check "--float32: under 60 % of the float64 file" test "$(stat -c %s "$tmp/b32.npz")" -lt "$(($(stat -c %s "$tmp/b64.npz") * 6 / 10))"
expect_exit "--resample 0" 1 "--resample 0: frame rate 0 Hz is outside 1–1000 Hz" "$bin" motion import "$bvh" --resample 0 --out "$tmp/x.npz"

# Bad input: one line naming it, exit 1, no output left behind.
head -n 20 "$bvh" >"$tmp/cut.bvh"
expect_exit "truncated BVH" 1 "$tmp/cut.bvh: truncated" "$bin" motion import "$tmp/cut.bvh" --out "$tmp/cut.npz"
check "truncated BVH wrote nothing" test ! -e "$tmp/cut.npz"
sed 's/CHANNELS 3 Zrotation Xrotation Yrotation/CHANNELS 2 Zrotation Xrotation/' "$bvh" >"$tmp/ch.bvh"
expect_exit "channels that do not match the frames" 1 "values, the hierarchy declares" "$bin" motion import "$tmp/ch.bvh" --out "$tmp/ch.npz"
sed 's/Frame Time: 0.016667/Frame Time: 0/' "$bvh" >"$tmp/fps0.bvh"
expect_exit "frame time 0" 1 "Frame Time must be > 0" "$bin" motion import "$tmp/fps0.bvh" --out "$tmp/f.npz"
expect_exit "frame time 1e6 s" 1 "Frame Time 1e+06 s: frame rate 1e-06 Hz is outside 1–1000 Hz" "$bin" motion import "$tmp/files/cmu_slow.bvh" --out "$tmp/f.npz"
echo '{"joints": {"pelvis": "Hips", "head": "Skull"}}' >"$tmp/map.json"
expect_exit "unknown joint in a map" 1 "names 'Skull' for SMPL head" "$bin" motion import "$bvh" --map "$tmp/map.json" --out "$tmp/x.npz"
expect_exit "unknown shipped map" 1 "--map nope: no such shipped joint map" "$bin" motion import "$bvh" --map nope --out "$tmp/x.npz"
expect_exit "missing output folder" 1 "does not exist" "$bin" motion import "$bvh" --out "$tmp/no/such/x.npz"
expect_exit "bad --up" 1 "--up x: expected y or z" "$bin" motion import "$bvh" --up x --out "$tmp/x.npz"
expect_exit "bad --units" 2 "--units: parsecs: expected m" "$bin" motion import "$bvh" --units parsecs --out "$tmp/x.npz"
expect_exit "--fps 0" 1 "--fps 0: frame rate 0 Hz is outside 1–1000 Hz" "$bin" motion import "$bvh" --fps 0 --out "$tmp/x.npz"
expect_exit "bad --rest" 1 "--rest sometimes" "$bin" motion import "$bvh" --rest sometimes --out "$tmp/x.npz"
expect_exit "missing input" 1 "$tmp/none.bvh: no such file" "$bin" motion import "$tmp/none.bvh" --out "$tmp/x.npz"
echo x >"$tmp/a.fbx"
expect_exit "unknown format" 1 "unknown motion format '.fbx'" "$bin" motion import "$tmp/a.fbx" --out "$tmp/x.npz"
check "no failed import wrote x.npz" test ! -e "$tmp/x.npz"
expect_exit "folder into a file" 1 "exists and is not a folder" "$bin" motion import "$tmp/files" --out "$tmp/m.npz"

# A folder: every file imported into OUT/SUBJECT/, a bad one reported and skipped, exit 1 at the end.
mkdir -p "$tmp/in/s1"
cp "$bvh" "$tmp/in/s1/07_01.bvh"
cp "$bvh" "$tmp/in/s1/07_02.bvh"
cp "$tmp/cut.bvh" "$tmp/in/s1/08_01.bvh"
"$bin" motion import "$tmp/in" --out "$tmp/motions1" >"$tmp/batch.out" 2>"$tmp/batch.err"
check "batch with a bad file exits 1" test $? -eq 1
check "batch names the bad file" grep -qF "08_01.bvh: truncated" "$tmp/batch.err"
check "batch wrote the good ones by subject" test -s "$tmp/motions1/07/07_01.npz" -a -s "$tmp/motions1/07/07_02.npz"
check "batch wrote no output for the bad one" test ! -e "$tmp/motions1/08/08_01.npz"

# With the open data: a Reallusion clip and an HDM05 clip, imported as a folder and synthesized.
data="$src/../shared/data"
if [ -d "$data/mocap" ]; then
  mkdir -p "$tmp/real"
  cp "$data/mocap/cmu-iclone/002_01.bvh" "$data/mocap/cmu-iclone/005_01.bvh" "$tmp/real/"
  cp "$data/mocap/hdm05/test/HDM_mm.asf" "$data/mocap/hdm05/test/HDM_mm_depositFloorR_019_120.amc" "$tmp/real/"
  "$bin" motion import "$tmp/real" --out "$tmp/motions" --json >"$tmp/real.json"
  check "open data imports" test $? -eq 0
  check "reallusion map used" grep -qF '"map": "reallusion-cc"' "$tmp/real.json"
  check "cmu-asf map used" grep -qF '"map": "cmu-asf"' "$tmp/real.json"
  check "subjects 002, 005, mm" test -d "$tmp/motions/002" -a -d "$tmp/motions/005" -a -d "$tmp/motions/mm"
  "$bin" synth --motions "$tmp/motions" --out "$tmp/shards" >/dev/null 2>&1
  check "synth takes the imported motions" test -s "$tmp/shards/manifest.json"
else
  echo "SKIP: $data/mocap is absent: open-data import checks not run"
fi

finish
