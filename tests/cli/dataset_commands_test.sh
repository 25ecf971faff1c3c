#!/usr/bin/env bash
# End-to-end checks of the readers for files researchers hold, as a user runs them: `dataset import dip`
# (DIP-IMU pickles → motions/ + imu/ by subject, NaN skipped, nothing written on a bad file), `predict`
# and `eval --imu` on the imported recorded IMUs, and SMPL's .pkl through `body convert --smpl-pkl` and `--body`.
# The pickles are written by tests/core/write_test_pickles.py (Debian's python3-numpy and python3-scipy).
# Usage: dataset_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"

if ! /usr/bin/python3 "$src/tests/core/write_test_pickles.py" "$src/assets/bodies/default_body.npz" "$tmp/pk" >/dev/null 2>&1; then
  echo "SKIP: writing the test pickles needs Debian's python3-numpy and python3-scipy (bash scripts/setup.sh installs them)"
  exit 0
fi
mkdir -p "$tmp/DIP/s_01" "$tmp/DIP/s_09"
cp "$tmp/pk/dip_py2.pkl" "$tmp/DIP/s_01/01.pkl"
cp "$tmp/pk/dip_gap.pkl" "$tmp/DIP/s_01/02.pkl"
cp "$tmp/pk/dip_py2.pkl" "$tmp/DIP/s_09/05.pkl"

"$bin" dataset import dip "$tmp/DIP" --out "$tmp/imported" --json >"$tmp/summary.json" 2>"$tmp/err"
check "dataset import exits 0" test $? -eq 0
check "two sequences imported" grep -q '"sequences": 2' "$tmp/summary.json"
check "68 frames each (80 minus 6 at each end)" grep -q '"frames": 136' "$tmp/summary.json"
check "the sequence with a long NaN run is skipped and why" grep -q 'NaN left after filling (in imu_acc)' "$tmp/summary.json"
check "motions by subject" test -s "$tmp/imported/motions/s_01/01.npz" -a -s "$tmp/imported/motions/s_09/05.npz"
check "recorded IMUs by subject" test -s "$tmp/imported/imu/s_01/01.npz" -a -s "$tmp/imported/imu/s_09/05.npz"
check "nothing for the skipped one" test ! -e "$tmp/imported/motions/s_01/02.npz"
check "no staging folder left" test -z "$(ls -A "$tmp/imported" | grep '^\.')"
"$bin" motion info "$tmp/imported/motions/s_09/05.npz" >"$tmp/info"
check "the motion is 68 frames at 60 fps" grep -q '^68 frames at 60 fps' "$tmp/info"
"$bin" predict --imu "$tmp/imported/imu/s_01/01.npz" --combo lw_rp_h --out "$tmp/pred.npz" >"$tmp/log"
check "predict on the recorded IMUs (60 Hz → 25 Hz)" grep -q '28 frames at 25 fps' "$tmp/log"
"$bin" eval --motions "$tmp/imported/motions" --imu "$tmp/imported/imu" --combos lw_rp_h,h --out "$tmp/dip.json" >"$tmp/log"
check "eval on the recorded IMUs" grep -q '"imus": "recorded"' "$tmp/dip.json"
check "eval scored both sequences" grep -q '"sequences": 2' "$tmp/dip.json"
# The paper's fine-tuning on real devices: shards from the recorded IMUs, the shipped model trained on, resumed.
"$bin" synth --motions "$tmp/imported/motions" --imu "$tmp/imported/imu" --val-subjects s_09 --out "$tmp/ftshards" >/dev/null 2>&1
check "synth --imu: shards from the recorded IMUs, no mirrors" grep -q '"imus": "recorded"' "$tmp/ftshards/manifest.json"
"$bin" train --data "$tmp/ftshards" --finetune "$src/assets/models/imuposer_default.npz" --out "$tmp/ft.npz" --epochs 1 --lr 1e-3 --threads 1 >/dev/null 2>&1
check "train --finetune on them" test -s "$tmp/ft.npz"
"$bin" predict --imu "$tmp/imported/imu/s_09/05.npz" --combo lw_rp_h --out "$tmp/p_shipped.npz" >/dev/null
"$bin" predict --model "$tmp/ft.npz" --imu "$tmp/imported/imu/s_09/05.npz" --combo lw_rp_h --out "$tmp/p_tuned.npz" >/dev/null
/usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: fine-tuning changes the predictions"; }
import sys, numpy as np
t = sys.argv[1]
a, b = np.load(t + "/p_shipped.npz")["poses"], np.load(t + "/p_tuned.npz")["poses"]
assert a.shape == b.shape and np.abs(a - b).max() > 1e-3, np.abs(a - b).max()
PY
"$bin" train --data "$tmp/ftshards" --finetune "$src/assets/models/imuposer_default.npz" --out "$tmp/ft.npz" --epochs 2 --lr 1e-3 --threads 1 --resume >"$tmp/log" 2>&1
check "fine-tuning resumes from its checkpoint" grep -q "trained 2 epochs" "$tmp/log"
check "… at epoch 2, not from the start" test "$(grep -c '^epoch 1:' "$tmp/log")" -eq 0
expect_exit "synth --imu without the IMU files" 1 "no recorded IMUs for" "$bin" synth --motions "$tmp/imported/motions" --imu "$tmp/imported/motions/s_01" --out "$tmp/x_shards"
expect_exit "eval --imu without the IMU files" 1 "no recorded IMUs for" "$bin" eval --motions "$tmp/imported/motions" --imu "$tmp/imported/motions/s_01" --combos h --out "$tmp/x.json"
# Recorded IMU files a user got wrong: a text fps, an orientation that is no rotation.
mkdir -p "$tmp/badimu/s_01"
/usr/bin/python3 - "$tmp" <<'PY'
import sys, numpy as np
t = sys.argv[1]
d = dict(np.load(t + "/imported/imu/s_01/01.npz"))
np.savez(t + "/badimu/s_01/01.npz", **{**d, "fps": np.array("60")})
d["ori"][3, 0] = 0
np.savez(t + "/badimu/s_01/zero_ori.npz", **d)
PY
expect_exit "eval --imu: a text fps" 1 "badimu/s_01/01.npz" "$bin" eval --motions "$tmp/imported/motions/s_01" --imu "$tmp/badimu/s_01" --combos h --out "$tmp/x.json"
expect_exit "predict --imu: an orientation of zeros" 1 "zero_ori.npz:ori: frame 3, lw: not a rotation matrix" "$bin" predict --imu "$tmp/badimu/s_01/zero_ori.npz" --combo h --out "$tmp/x.npz"
"$bin" dataset import dip "$tmp/DIP" --out "$tmp/imported" >"$tmp/log" 2>"$tmp/err"
check "text summary" grep -q "imported 2 sequences (136 frames at 60 Hz, 2 subjects)" "$tmp/log"
check "skipped file named on stderr" grep -q "skipped $tmp/DIP/s_01/02.pkl: NaN left" "$tmp/err"

# A subject folder given directly (trailing slash), an upper-case .PKL, and a run killed mid-import.
mkdir -p "$tmp/DIP2/s_03"
cp "$tmp/pk/dip_py2.pkl" "$tmp/DIP2/s_03/07.PKL"
mkdir -p "$tmp/.imported.dataset-import-999999/motions"  # left by a killed run (no such process)
"$bin" dataset import dip "$tmp/DIP2/s_03/" --out "$tmp/imported" >/dev/null 2>&1
check "subject from the folder given, .PKL read" test -s "$tmp/imported/motions/s_03/07.npz"
check "the other subjects kept" test -s "$tmp/imported/motions/s_01/01.npz"
check "a killed run's staging folder removed" test ! -e "$tmp/.imported.dataset-import-999999"
mkdir -p "$tmp/ALLNAN/s_04"
cp "$tmp/pk/dip_gap.pkl" "$tmp/ALLNAN/s_04/01.pkl"
"$bin" dataset import dip "$tmp/ALLNAN" --out "$tmp/o4" --json >"$tmp/s4.json" 2>"$tmp/err"
check "every sequence skipped: exit 0, zero sequences" grep -q '"sequences": 0' "$tmp/s4.json"

# Bad input: one line naming it, exit 1 (2 for usage), nothing written.
# Issue 28: every file named like an input and not read is named (a dangling link and a FIFO imported with
# rc 0 and "skipped": []).
mkdir -p "$tmp/DIPODD/s_01"
cp "$tmp/pk/dip_py2.pkl" "$tmp/DIPODD/s_01/01.pkl"
ln -s nowhere.pkl "$tmp/DIPODD/s_01/02.pkl"
mkfifo "$tmp/DIPODD/s_01/03.pkl"
"$bin" dataset import dip "$tmp/DIPODD" --out "$tmp/oddout" --json >"$tmp/odd.json" 2>"$tmp/odd.err"
check "odd entries: exit 0" test $? -eq 0
skipped_of() {  # SUMMARY.json: "FILE: REASON" per skipped entry
  /usr/bin/python3 -c 'import json, sys; [print(s["file"] + ": " + s["reason"]) for s in json.load(open(sys.argv[1]))["skipped"]]' "$1"
}
check "odd entries: the dangling link named" grep -qx "$tmp/DIPODD/s_01/02.pkl: a link to nothing (dangling), not read" <(skipped_of "$tmp/odd.json")
check "odd entries: the FIFO named" grep -qx "$tmp/DIPODD/s_01/03.pkl: a FIFO, not a file: not read" <(skipped_of "$tmp/odd.json")
check "odd entries: the good one imported" grep -q '"sequences": 1' "$tmp/odd.json"
expect_exit "no such folder" 1 "$tmp/none: no such file or folder" "$bin" dataset import dip "$tmp/none" --out "$tmp/o2"
expect_exit "unknown format (usage)" 2 "" "$bin" dataset import amass "$tmp/DIP" --out "$tmp/o2"
check "… naming the formats" grep -qF "FORMAT: amass not in {dip,imuposer,processed}" "$tmp/err"
expect_exit "no arguments" 2 "" "$bin" dataset import
mkdir -p "$tmp/BAD/s_02"
cp "$tmp/pk/dip_py2.pkl" "$tmp/BAD/s_02/01.pkl"
cp "$tmp/pk/dip_missing_ori.pkl" "$tmp/BAD/s_02/02.pkl"
mkdir -p "$tmp/o3"
expect_exit "a file out of the layout" 1 "$tmp/BAD/s_02/02.pkl:imu_ori: missing" "$bin" dataset import dip "$tmp/BAD" --out "$tmp/o3"
check "nothing written when a file is bad" test -z "$(ls -A "$tmp/o3")"
printf 'not a pickle' >"$tmp/BAD/s_02/02.pkl"
expect_exit "not a pickle" 1 "$tmp/BAD/s_02/02.pkl: pickle: unknown opcode" "$bin" dataset import dip "$tmp/BAD" --out "$tmp/o3"
cp "$tmp/pk/os_system.pkl" "$tmp/BAD/s_02/02.pkl"
expect_exit "a disallowed global" 1 "global 'posix.system' is not allowed" "$bin" dataset import dip "$tmp/BAD" --out "$tmp/o3"
check "still nothing written" test -z "$(ls -A "$tmp/o3")"
expect_exit "a bad file, output folder not created" 1 "is not allowed" "$bin" dataset import dip "$tmp/BAD" --out "$tmp/o5"
check "the output folder was not created" test ! -e "$tmp/o5"
check "no staging folders left" test -z "$(ls -A "$tmp" | grep 'dataset-import')"

# The IMUPoser dataset (torch tensors pickled with pickle.dump; Debian's python3-torch writes them).
if [ -f "$tmp/pk/imuposer_p1_walking.pkl" ]; then
  mkdir -p "$tmp/IMUPOSER/P1"
  cp "$tmp/pk/imuposer_p1_walking.pkl" "$tmp/IMUPOSER/P1/walking.pkl"
  expect_exit "imuposer format needs --fps" 2 "--fps: needed (1–1000) for the IMUPoser dataset" "$bin" dataset import imuposer "$tmp/IMUPOSER" --out "$tmp/ip"
  "$bin" dataset import imuposer "$tmp/IMUPOSER" --out "$tmp/ip" --fps 25 --json >"$tmp/ip.json"
  check "IMUPoser dataset imported" grep -q '"sequences": 1' "$tmp/ip.json"
  check "its motion and IMUs by participant" test -s "$tmp/ip/motions/P1/walking.npz" -a -s "$tmp/ip/imu/P1/walking.npz"
  /usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: IMUPoser IMUs equal the source"; }
import sys, numpy as np
t = sys.argv[1]
d = np.load(t + "/ip/imu/P1/walking.npz")
assert np.array_equal(d["acc"], np.load(t + "/pk/imuposer.acc.npy").astype(np.float64))
assert np.array_equal(d["ori"].reshape(-1, 5, 3, 3), np.load(t + "/pk/imuposer.ori.npy").astype(np.float64))
assert float(d["fps"]) == 25.0
PY
  # Issue 28: implausible values are refused at import, naming the file (they imported, as NaN poses or silently).
  for bad in "huge_pose:an axis-angle of" "1e10_pose:an axis-angle of" "nan_betas:beta 0 is nan" "many_betas:5000 betas (at most 300)"; do
    mkdir -p "$tmp/IPBAD_${bad%%:*}/P1"
    cp "$tmp/pk/imuposer_${bad%%:*}.pkl" "$tmp/IPBAD_${bad%%:*}/P1/walking.pkl"
    expect_exit "imuposer: ${bad%%:*} refused" 1 "${bad#*:}" "$bin" dataset import imuposer "$tmp/IPBAD_${bad%%:*}" --out "$tmp/ipbad" --fps 25
  done
  check "… and nothing written" test ! -e "$tmp/ipbad"
  "$bin" eval --motions "$tmp/ip/motions" --imu "$tmp/ip/imu" --combos lw_rp_h --out "$tmp/ip_results.json" >/dev/null
  check "eval on the IMUPoser dataset's recorded IMUs" grep -q '"imus": "recorded"' "$tmp/ip_results.json"
else
  echo "SKIP: the IMUPoser dataset checks need Debian's python3-torch"
fi

# The official preprocessing's .pt files (torch.save of lists; python3-torch writes them).
if [ -d "$tmp/pk/processed" ]; then
  P=$tmp/pk/processed
  "$bin" dataset import processed "$P/processed_imuposer" --out "$tmp/pp" --json >"$tmp/pp.json"
  check "processed sets imported" grep -q '"sequences": 3' "$tmp/pp.json"
  check "subjects are the sets' paths" test -s "$tmp/pp/motions/DIP_IMU_test/0001.npz" -a -s "$tmp/pp/imu/AMASS_ACCAD/0000.npz"
  check "DIP's recorded IMUs taken over the virtual ones" grep -q '"DIP_IMU_test": "accs.pt, oris.pt (recorded)"' "$tmp/pp.json"
  check "AMASS sets keep the official virtual IMUs" grep -q '"AMASS_ACCAD": "vacc.pt, vrot.pt' "$tmp/pp.json"
  "$bin" dataset import processed "$P/processed_imuposer_25fps/dip_test.pt" --out "$tmp/p25" --json >"$tmp/p25.json" 2>/dev/null
  check "a 25 fps dict: one sequence, one skipped for NaN" grep -q '"sequences": 1' "$tmp/p25.json"
  check "the NaN one named" grep -q 'dip_test.pt: sequence 1' "$tmp/p25.json"
  /usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: processed sets equal their source"; }
import sys, numpy as np
from scipy.spatial.transform import Rotation
t = sys.argv[1]
e = t + "/pk/processed/expect/"
for s, i, acc, ori, fps in (("DIP_IMU_test", 1, "accs", "oris", 60), ("AMASS_ACCAD", 0, "vacc", "vrot", 60)):
    m = np.load("%s/pp/motions/%s/%04d.npz" % (t, s, i))
    u = np.load("%s/pp/imu/%s/%04d.npz" % (t, s, i))
    pose = np.load(e + "%s.%d.pose.npy" % (s, i)).reshape(-1, 24, 3)
    # axis-angle round trip through rotations: equal rotations (SMPL's pose), to float32 precision
    got = Rotation.from_rotvec(m["poses"].reshape(-1, 3)).as_matrix()
    want = Rotation.from_rotvec(pose.reshape(-1, 3).astype(np.float64)).as_matrix()
    assert np.abs(got - want).max() < 1e-6, (s, np.abs(got - want).max())
    assert np.array_equal(m["trans"], np.load(e + "%s.%d.tran.npy" % (s, i)).astype(np.float64))
    assert float(m["mocap_framerate"]) == fps and float(u["fps"]) == fps
    assert np.array_equal(u["acc"], np.load(e + "%s.%d.%s.npy" % (s, i, acc))[:, :5].astype(np.float64))
    assert np.array_equal(u["ori"].reshape(-1, 5, 3, 3), np.load(e + "%s.%d.%s.npy" % (s, i, ori))[:, :5].astype(np.float64))
u = np.load(t + "/p25/imu/dip_test/0000.npz")
assert float(u["fps"]) == 25 and np.array_equal(u["acc"], np.load(e + "dip_test.0.accs.npy")[:, :5].astype(np.float64))
m = np.load(t + "/p25/motions/dip_test/0000.npz")
got = Rotation.from_rotvec(m["poses"].reshape(-1, 3)).as_matrix()
assert np.abs(got - np.load(e + "dip_test.0.pose.npy").reshape(-1, 3, 3)).max() < 1e-5
PY
  "$bin" eval --motions "$tmp/pp/motions/DIP_IMU_test" --imu "$tmp/pp/imu/DIP_IMU_test" --combos lw_rp_h --online --out "$tmp/pp_results.json" >/dev/null
  check "eval --imu --online on the imported DIP-IMU test set" grep -q '"imus": "recorded"' "$tmp/pp_results.json"
  # The report on recorded IMUs: its numbers are eval --imu's; a spec names the same folders.
  "$bin" report --motions "$tmp/pp/motions" --imu "$tmp/pp/imu" --combos lw_rp_h,h --no-refine --size 160x90 --out "$tmp/pprep" >/dev/null 2>&1
  check "report --imu: one video per sequence (named by set and index) and combination" test -s "$tmp/pprep/videos/DIP_IMU_test_0001/lw_rp_h.mp4" -a -s "$tmp/pprep/videos/AMASS_ACCAD_0000/h.mp4"
  "$bin" eval --motions "$tmp/pp/motions" --imu "$tmp/pp/imu" --combos lw_rp_h,h --out "$tmp/pp_eval.json" >/dev/null
  /usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: report --imu scores as eval --imu"; }
import sys, json
t = sys.argv[1]
a, b = json.load(open(t + "/pprep/results.json")), json.load(open(t + "/pp_eval.json"))
assert a["imus"] == b["imus"] == "recorded" and a["sequences"] == b["sequences"] == 3
for c in ("lw_rp_h", "h"):
    for k in ("mpjre_deg", "mpjpe_cm", "mpjve_cm", "jitter"):
        assert abs(a["combinations"][c][k] - b["combinations"][c][k]) < 1e-9, (c, k)
PY
  "$bin" report --motions "$tmp/pp/motions" --imu "$tmp/pp/imu" --combos lw_rp_h --online --size 160x90 --out "$tmp/pponline" >/dev/null 2>&1
  "$bin" eval --motions "$tmp/pp/motions" --imu "$tmp/pp/imu" --combos lw_rp_h --online --refine --out "$tmp/pp_online.json" >/dev/null
  /usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: report --online scores as eval --online"; }
import sys, json
t = sys.argv[1]
a, b = json.load(open(t + "/pponline/results.json")), json.load(open(t + "/pp_online.json"))
assert a["mode"] == b["mode"] == "online" and a["refined"] and b["refined"], (a["mode"], b["mode"])
for k in ("mpjre_deg", "mpjpe_cm", "mpjve_cm", "jitter"):
    assert abs(a["combinations"]["lw_rp_h"][k] - b["combinations"]["lw_rp_h"][k]) < 1e-9, k
PY
  check "the report page says online, recorded" grep -q "online inference (each frame from its 125-frame window); recorded IMUs" "$tmp/pponline/index.html"
  # The same folders as the flag form, so the same sequence names (shown in each video).
  printf '{"sequences": [{"motions": "pp/motions", "imu": "pp/imu"}], "combinations": ["h"], "size": "160x90", "refine": false}' >"$tmp/ppspec.json"
  "$bin" report "$tmp/ppspec.json" --out "$tmp/ppspecrep" >/dev/null 2>&1
  check "a report spec with recorded IMUs" grep -q '"imus": "recorded"' "$tmp/ppspecrep/results.json"
  check "its videos equal the flag form's" cmp -s "$tmp/ppspecrep/videos/DIP_IMU_test_0000/h.mp4" "$tmp/pprep/videos/DIP_IMU_test_0000/h.mp4"
  printf '{"sequences": [{"motions": "pp/motions/DIP_IMU_test", "imu": "pp/imu/DIP_IMU_test"}, {"name": "accad", "motion": "pp/motions/AMASS_ACCAD/0000.npz"}], "combinations": ["h"]}' >"$tmp/ppmixed.json"
  expect_exit "a report mixing recorded and virtual IMUs" 1 "'accad': virtual IMUs, but '0000' has recorded ones" "$bin" report "$tmp/ppmixed.json" --out "$tmp/ppmixedrep"
  expect_exit "report --imu without the IMU files" 1 "no recorded IMUs for" "$bin" report --motions "$tmp/pp/motions" --imu "$tmp/pp/motions/DIP_IMU_test" --out "$tmp/ppx"
  # The protocol spec of docs/datasets.md, as shipped, on these files (one shard of it: 3 of its 72 items).
  mkdir -p "$tmp/proto/docs/specs" "$tmp/proto/out/dip/test" "$tmp/proto/out/imuposer_data"
  cp "$src/docs/specs/paper_protocol.json" "$tmp/proto/docs/specs/"
  cp -r "$tmp/pp/motions/DIP_IMU_test" "$tmp/proto/out/dip/test/motions"
  cp -r "$tmp/pp/imu/DIP_IMU_test" "$tmp/proto/out/dip/test/imu"
  cp -r "$tmp/ip/motions" "$tmp/ip/imu" "$tmp/proto/out/imuposer_data/"
  cp "$tmp/ft.npz" "$tmp/proto/out/dip_finetuned.npz"
  "$bin" report "$tmp/proto/docs/specs/paper_protocol.json" --shard 1/24 >"$tmp/log" 2>&1
  check "the protocol's report spec runs (one shard)" grep -q "3 items in this run, 3 rendered" "$tmp/log"
  check "… into out/paper/report" test -s "$tmp/proto/out/paper/report/videos/P1_walking/lw.mp4"
  # Files out of the layout: one line naming file and key, exit 1, nothing written.
  cp -r "$P/processed_imuposer/DIP_IMU/test" "$tmp/ppbad"
  rm "$tmp/ppbad/oris.pt"
  expect_exit "accs.pt without oris.pt" 1 "ppbad/oris.pt: missing" "$bin" dataset import processed "$tmp/ppbad" --out "$tmp/ppo"
  cp "$P/processed_imuposer/AMASS/ACCAD/tran.pt" "$tmp/ppbad/tran.pt"
  cp "$P/processed_imuposer/DIP_IMU/test/oris.pt" "$tmp/ppbad/oris.pt"
  expect_exit "lists of different lengths" 1 "ppbad/tran.pt: 1 sequences, but pose has 2" "$bin" dataset import processed "$tmp/ppbad" --out "$tmp/ppo"
  cp "$P/processed_imuposer/DIP_IMU/test/tran.pt" "$tmp/ppbad/tran.pt"
  cp "$P/processed_imuposer/DIP_IMU/test/vacc.pt" "$tmp/ppbad/oris.pt"
  expect_exit "accelerations where orientations belong" 1 "sequence 0: ori of shape" "$bin" dataset import processed "$tmp/ppbad" --out "$tmp/ppo"
  printf 'PK\003\004 cut' >"$tmp/ppbad/oris.pt"
  expect_exit "a damaged .pt" 1 "ppbad/oris.pt: not a valid torch.save (zip) archive" "$bin" dataset import processed "$tmp/ppbad" --out "$tmp/ppo"
  cp "$tmp/pk/tensors_legacy.pt" "$tmp/ppbad/oris.pt"
  expect_exit "a legacy torch.save file" 1 "a legacy torch.save file" "$bin" dataset import processed "$tmp/ppbad" --out "$tmp/ppo"
  check "no output on bad processed input" test ! -e "$tmp/ppo"
  mkdir -p "$tmp/empty_pt"
  expect_exit "a folder without sets" 1 "no processed sets" "$bin" dataset import processed "$tmp/empty_pt" --out "$tmp/ppo"
  # Two sets that would land in one subject folder; a set reached through a symlink to its parent.
  mkdir -p "$tmp/coll/a"
  cp -r "$P/processed_imuposer/DIP_IMU/test" "$tmp/coll/a_b"
  cp -r "$P/processed_imuposer/AMASS/ACCAD" "$tmp/coll/a/b"
  expect_exit "two sets, one subject" 1 "would both import as motions/a_b/0000.npz" "$bin" dataset import processed "$tmp/coll" --out "$tmp/ppo"
  check "nothing written on a collision" test ! -e "$tmp/ppo"
  # Issue 28: a set inside a set was neither imported nor mentioned; a stride-0 pose.pt widened into 900,000 frames.
  cp -r "$P/processed_imuposer/DIP_IMU/test" "$tmp/nest"
  cp -r "$P/processed_imuposer/AMASS/ACCAD" "$tmp/nest/inner"
  "$bin" dataset import processed "$tmp/nest" --out "$tmp/nestout" --json >"$tmp/nest.json" 2>/dev/null
  check "a set inside a set is named" grep -q "nest/inner: a set inside the set .*nest: not read (import it on its own)" <(skipped_of "$tmp/nest.json")
  mkdir -p "$tmp/bcast"
  cp "$tmp/pk/pt_stride0.pt" "$tmp/bcast/pose.pt"
  cp "$P/processed_imuposer/DIP_IMU/test/vacc.pt" "$P/processed_imuposer/DIP_IMU/test/vrot.pt" "$tmp/bcast/" 2>/dev/null
  expect_exit "a stride-0 pose.pt" 1 "stride-0 broadcast" "$bin" dataset import processed "$tmp/bcast" --out "$tmp/ppo"
  mkdir -p "$tmp/lnk/sub"
  cp -r "$P/processed_imuposer/DIP_IMU/test" "$tmp/lnk/set"
  ln -s ../set "$tmp/lnk/sub/up"
  "$bin" dataset import processed "$tmp/lnk/sub" --out "$tmp/ppl" >/dev/null 2>&1
  check "a linked set is named by its link" test -s "$tmp/ppl/motions/up/0000.npz" -a -s "$tmp/ppl/imu/up/0000.npz"
  ln -s tran.pt "$tmp/lnk/set/tran_loop.pt" && rm "$tmp/lnk/set/tran.pt" && ln -s tran.pt "$tmp/lnk/set/tran.pt"
  expect_exit "a looping tran.pt is an error, not zero translation" 1 "tran.pt" "$bin" dataset import processed "$tmp/lnk/set" --out "$tmp/ppo"
  expect_exit "report --imu with a spec is usage" 2 "" "$bin" report "$tmp/ppspec.json" --imu "$tmp/pp/imu"
  check "… saying why" grep -q "goes with --motions" "$tmp/err"
  # A prediction saved with torch.save, rendered against its truth.
  "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pk/pred_rot.pt" --combo lw_rp_h --size 160x90 --out "$tmp/pred_pt.mp4" >/dev/null 2>&1
  check "render an official-model .pt prediction" test -s "$tmp/pred_pt.mp4"
  expect_exit "render: a 1e300 prediction" 1 "pred_huge.npy: frame 0, joint 0: an axis-angle of" "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pk/pred_huge.npy" --out "$tmp/x.mp4"
  expect_exit "a .pt holding a dict" 1 "tensors.pt:tensor: a dict (expected an array)" "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pk/tensors.pt" --out "$tmp/x.mp4"
else
  echo "SKIP: the processed .pt checks need Debian's python3-torch"
fi

# Predictions saved from the official Python model as .npy, rendered against the imported truth.
/usr/bin/python3 - "$tmp" <<'PY'
import sys, numpy as np
t = sys.argv[1]
r = np.random.default_rng(1)
np.save(t + "/pred_aa.npy", 0.1 * r.standard_normal((28, 72)))
np.save(t + "/pred_rot.npy", np.tile(np.eye(3), (28, 24, 1, 1)).astype(np.float32))
np.save(t + "/pred_bad.npy", np.zeros((28, 71)))
np.save(t + "/pred_notrot.npy", np.ones((28, 24, 3, 3)))
PY
for p in aa rot; do
  "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pred_$p.npy" --combo lw_rp_h --size 160x90 --out "$tmp/pred_$p.mp4" >/dev/null 2>&1
  check "render an official-model .npy prediction ($p)" test -s "$tmp/pred_$p.mp4"
done
expect_exit "a .npy of the wrong shape" 1 "pred_bad.npy: poses of shape (N, 72)" "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pred_bad.npy" --out "$tmp/x.mp4"
expect_exit "a .npy of non-rotations" 1 "joint 0: not a rotation matrix" "$bin" render --truth "$tmp/imported/motions/s_01/01.npz" --pred "$tmp/pred_notrot.npy" --out "$tmp/x.mp4"
check "no video on errors" test ! -e "$tmp/x.mp4"

# SMPL's .pkl (Python 2 and 3 layouts) as a body.
"$bin" body convert --smpl-pkl "$tmp/pk/smpl_py2.pkl" --out "$tmp/smpl.npz" >"$tmp/log"
check "body convert --smpl-pkl" grep -q "8040 vertices, 24 joints" "$tmp/log"
"$bin" body info --body "$tmp/smpl.npz" >/dev/null
check "the converted body loads" test $? -eq 0
"$bin" snapshot --body "$tmp/pk/smpl_py3.pkl" --size 160x120 --out "$tmp/smpl.png" >/dev/null
check "--body accepts the .pkl directly" test -s "$tmp/smpl.png"
expect_exit "--body with a disallowed global" 1 "global 'posix.system' is not allowed" "$bin" snapshot --body "$tmp/pk/os_system.pkl" --out "$tmp/x.png"
expect_exit "--body .pkl without the keys" 1 "values.pkl: missing key 'v_template'" "$bin" snapshot --body "$tmp/pk/values.pkl" --out "$tmp/x.png"
check "no image written on errors" test ! -e "$tmp/x.png"

finish
