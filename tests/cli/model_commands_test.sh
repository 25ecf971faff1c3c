#!/usr/bin/env bash
# End-to-end checks of the pose-model commands (train, predict, eval) as a user runs them, on a tiny
# BVH written here: outputs, exit codes, one-line errors.
# Usage: model_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"
"$(dirname "$bin")/write_test_motions" "$tmp/files" || { echo "FAIL: write_test_motions"; exit 1; }

# A 4-second clip on the CMU skeleton: the seed's T-pose hierarchy, 240 frames swinging the legs and arms.
sed '/^MOTION/,$d' "$tmp/files/cmu_tpose.bvh" >"$tmp/walk.bvh"
{
  echo "MOTION"; echo "Frames: 240"; echo "Frame Time: 0.016667"
  awk 'BEGIN { for (f = 0; f < 240; f++) { s = sin(f / 60 * 6); line = sprintf("0 %.3f 0 0 0 0", f * 1.0);
    for (j = 1; j <= 23; j++) { x = 0; if (j == 1) x = 30 * s; if (j == 5) x = -30 * s; if (j == 2 || j == 6) x = 20 + 20 * s;
      if (j == 16) x = -40 * s; if (j == 21) x = 40 * s; line = line sprintf(" 0 %.3f 0", x) } print line } }'
} >>"$tmp/walk.bvh"
mkdir -p "$tmp/motions/a" "$tmp/motions/b"
"$bin" motion import "$tmp/walk.bvh" --out "$tmp/motions/a/walk.npz" >/dev/null
cp "$tmp/motions/a/walk.npz" "$tmp/motions/b/walk.npz"
"$bin" synth --motions "$tmp/motions" --out "$tmp/shards" --val-subjects b >/dev/null 2>&1
check "synth for training" test -s "$tmp/shards/manifest.json"

"$bin" train --data "$tmp/shards" --out "$tmp/m.npz" --hidden 8 --batch-size 4 --epochs 2 --threads 1 >"$tmp/train.out" 2>/dev/null
check "train exits 0" test $? -eq 0
check "train wrote the model" test -s "$tmp/m.npz"
check "train wrote a checkpoint" test -s "$tmp/m.npz.ckpt/state.json"
check "train reports epochs" grep -qF "trained 2 epochs" "$tmp/train.out"
"$bin" train --data "$tmp/shards" --out "$tmp/m.npz" --hidden 8 --batch-size 4 --epochs 3 --threads 1 --resume >"$tmp/resume.out" 2>/dev/null
check "resume continues to epoch 3" grep -qF "trained 3 epochs" "$tmp/resume.out"

# New people (issue 32): a body per sequence in synth, placement and tempo in training.
"$bin" synth --motions "$tmp/motions" --out "$tmp/shards_people" --val-subjects b --bodies proportions >/dev/null 2>&1
check "synth --bodies proportions records the family" grep -q '"family": "proportions"' "$tmp/shards_people/manifest.json"
"$bin" train --data "$tmp/shards_people" --out "$tmp/people.npz" --hidden 8 --batch-size 4 --epochs 1 --threads 1 \
  --placement --tempo 0.8,1.25 >/dev/null 2>&1
check "train --placement --tempo" test -s "$tmp/people.npz"
expect_exit "synth: an unknown body family" 2 "--bodies: tall not in" "$bin" synth --motions "$tmp/motions" --out "$tmp/x_shards" --bodies tall
expect_exit "synth: shapes of a body without betas" 1 "has no shape blend shapes" "$bin" synth --motions "$tmp/motions" --out "$tmp/x_shards" --bodies shapes
check "a refused synth wrote nothing" test ! -e "$tmp/x_shards/manifest.json"
expect_exit "synth: drawn bodies for recorded IMUs" 2 "--bodies: recorded IMUs" "$bin" synth --motions "$tmp/motions" --imu "$tmp/motions" --out "$tmp/x_shards" --bodies proportions
expect_exit "train: a tempo range not around 1" 2 "--tempo: '1.1,1.3'" "$bin" train --data "$tmp/shards" --out "$tmp/x.npz" --tempo 1.1,1.3
expect_exit "train: a tempo that is not LOW,HIGH" 2 "--tempo: '0.8'" "$bin" train --data "$tmp/shards" --out "$tmp/x.npz" --tempo 0.8

"$bin" predict --model "$tmp/m.npz" --motion "$tmp/motions/a/walk.npz" --combo lw_rp_h --out "$tmp/p.npz" >/dev/null
check "predict --motion" test -s "$tmp/p.npz"
"$bin" motion info "$tmp/p.npz" --json >"$tmp/p.json"
check "prediction at 25 fps" grep -qF '"fps": 25.0' "$tmp/p.json"
"$bin" predict --model "$tmp/m.npz" --imu "$tmp/shards/train_0000.npz" --combo h --online --out "$tmp/q.npz" >/dev/null
check "predict --imu --online" test -s "$tmp/q.npz"
"$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/results.json" --record tiny >/dev/null 2>&1
check "eval exits 0" test $? -eq 0
for key in '"combinations"' '"lw_rp_h"' '"mpjve_cm"' '"mpjpe_cm"' '"mpjre_deg"' '"jitter"' '"groups"' '"devices"' '"mode": "offline"'; do
  check "results.json has $key" grep -qF -- "$key" "$tmp/results.json"
done

# Two evals recording into one model side by side: both records kept (each merges under a lock).
"$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --combos lw --out "$tmp/r1.json" --record side_a >/dev/null 2>&1 &
"$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --combos h --out "$tmp/r2.json" --record side_b >/dev/null 2>&1
wait
python3 -c 'import sys, zipfile; sys.stdout.write(zipfile.ZipFile(sys.argv[1]).read("meta.npy").decode("latin-1"))' "$tmp/m.npz" >"$tmp/m_meta.txt"
for rec in tiny side_a side_b; do check "model keeps the record $rec" grep -qF "\"$rec\": {" "$tmp/m_meta.txt"; done

# Noise: training augmentation and noise-on evaluation.
"$bin" train --data "$tmp/shards" --out "$tmp/noisy.npz" --hidden 8 --batch-size 4 --epochs 1 --threads 1 --noise >/dev/null 2>&1
check "train --noise" test -s "$tmp/noisy.npz"
"$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --combos lw_rp_h --noise --seed 3 --out "$tmp/noisy.json" >/dev/null 2>&1
check "eval --noise records it" grep -qF '"noise": true' "$tmp/noisy.json"
echo '{"watch": {"bogus": 1}}' >"$tmp/bad_noise.json"
expect_error "unknown noise field" "bogus" "$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --noise-model "$tmp/bad_noise.json" --out "$tmp/r.json"

# TorchScript: convert to a module and back; predict with the module.
"$bin" model convert --model "$tmp/m.npz" --out "$tmp/m.pt" >/dev/null
check "model convert → TorchScript" test -s "$tmp/m.pt"
"$bin" predict --model "$tmp/m.pt" --motion "$tmp/motions/a/walk.npz" --combo lw_rp_h --out "$tmp/pt.npz" >/dev/null
check "predict with a TorchScript module" test -s "$tmp/pt.npz"
"$bin" model convert --model "$tmp/m.pt" --out "$tmp/back.npz" >/dev/null
check "model convert → .npz" test -s "$tmp/back.npz"
# model convert --meta: its top-level keys replace the model's, the weights and training record stay.
echo '{"licence": "CC0 (a test)", "training_data": {"source": "two walks"}}' >"$tmp/extra_meta.json"
"$bin" model convert --model "$tmp/m.npz" --meta "$tmp/extra_meta.json" --out "$tmp/meta.npz" >/dev/null
/usr/bin/python3 -c "
import json, sys, numpy as np
a = json.loads(bytes(np.load('$tmp/m.npz')['meta']).decode()); b = json.loads(bytes(np.load('$tmp/meta.npz')['meta']).decode())
sys.exit(0 if b['licence'] == 'CC0 (a test)' and b['training_data']['source'] == 'two walks' and b['training'] == a['training'] else 1)"
check "model convert --meta merges the keys and keeps the training record" test $? -eq 0
echo '[1]' >"$tmp/list_meta.json"
expect_exit "model convert: --meta not an object" 1 "list_meta.json: expected a JSON object" "$bin" model convert --model "$tmp/m.npz" --meta "$tmp/list_meta.json" --out "$tmp/x.npz"
expect_exit "model convert: --meta with TorchScript" 2 "--meta" "$bin" model convert --model "$tmp/m.npz" --meta "$tmp/extra_meta.json" --out "$tmp/x.pt"
# A module exported from PyTorch as docs/pose-model.md says (Debian's python3-torch, installed by setup.sh).
py=/usr/bin/python3
if "$py" -c 'import torch, numpy' 2>/dev/null; then
  "$py" "$src/tests/model/export_official_model.py" export "$tmp"
  check "torch.jit.trace export written" test -s "$tmp/official.pt"
  "$bin" predict --model "$tmp/official.pt" --imu "$tmp/imu.npz" --combo lw_rw_lp_rp_h --out "$tmp/official_pred.npz" >/dev/null
  check "predict with the PyTorch export equals PyTorch" "$py" "$src/tests/model/export_official_model.py" check "$tmp" "$tmp/official_pred.npz"
  "$bin" model convert --model "$tmp/official.pt" --out "$tmp/official.npz" >/dev/null
  "$bin" predict --model "$tmp/official.npz" --imu "$tmp/imu.npz" --combo lw_rw_lp_rp_h --out "$tmp/converted_pred.npz" >/dev/null
  check "its conversion to a model file too" "$py" "$src/tests/model/export_official_model.py" check "$tmp" "$tmp/converted_pred.npz"
  # Issue 29: the official network run by PyTorch itself, its predictions saved with torch.save per sequence ×
  # combination, scored by `eval --predictions`: the numbers of `eval --model official.pt` on the same IMUs.
  io=$tmp/interop
  mkdir -p "$io"
  "$py" "$src/tests/scoring/official_predictions.py" "$io"
  mkdir -p "$io/pred_wrong/P1/clip0"
  cp "$io/pred60/P2/walk/lw.pt" "$io/pred_wrong/P1/clip0/lw.pt"
  "$bin" eval --model "$io/official.pt" --motions "$io/motions" --imu "$io/imu" --combos lw,rp_h,lw_rp_h \
    --out "$io/model.json" >/dev/null 2>&1
  "$bin" eval --predictions "$io/pred" --motions "$io/motions" --pred-heading as-recorded --combos lw,rp_h,lw_rp_h \
    --out "$io/files.json" >/dev/null 2>&1
  # TransPose's shape and rate: (N, 216) at 60 Hz, one file under a combination name and one under a label.
  "$bin" eval --predictions "$io/pred60" --motions "$io/motions60" --pred-fps 60 --pred-heading as-recorded \
    --out "$io/60hz.json" >"$io/60hz.out" 2>/dev/null
  "$py" - "$io" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: eval --predictions of PyTorch's own output equals eval --model"; }
import json, sys
d = sys.argv[1]
a, b, c = (json.load(open(f"{d}/{f}.json")) for f in ("model", "files", "60hz"))
worst = 0
for section in ("combinations", "groups", "devices"):
    assert set(a[section]) == set(b[section]), section
    for k, v in a[section].items():
        for m in ("mpjre_deg", "mpjpe_cm", "mpjve_cm", "jitter", "pelvis_yaw_deg"):
            worst = max(worst, abs(v[m] - b[section][k][m]))
assert worst <= 1e-6, worst
assert b["sequences"] == 2 and "missing" not in b, b.get("missing")
# The 60 Hz files hold the motion's own poses: resampled as the truth is, they score zero; the label is its own row.
assert c["other_sets"]["6imu"]["mpjve_cm"] < 1e-6 and c["combinations"]["lw"]["mpjve_cm"] < 1e-6, c["other_sets"]
assert list(c["combinations"]) == ["lw"] and "6imu" not in c["groups"] and len(c["missing"]) == 23
PY
  check "… and says what is missing" grep -q "missing: 23 predictions" "$io/60hz.out"
  expect_exit "eval: --predictions beside --model" 2 "--model" "$bin" eval --predictions "$io/pred" --model "$io/official.pt" --motions "$io/motions" --out "$io/x.json"
  expect_exit "eval: --pred-fps without --predictions" 2 "--pred-fps" "$bin" eval --pred-fps 60 --motions "$io/motions" --out "$io/x.json"
  expect_exit "eval: predictions for none of the motions" 1 "no prediction for any motion" "$bin" eval --predictions "$io/pred60" --motions "$io/motions" --out "$io/x.json"
  expect_exit "eval: a prediction of another length" 1 "clip0/lw.pt: 150 frames at 25 Hz, but its motion has 70" \
    "$bin" eval --predictions "$io/pred_wrong" --motions "$io/motions" --combos lw --out "$io/x.json"
  check "… nothing written" test ! -e "$io/x.json"
else
  echo "SKIP: the PyTorch export checks need Debian's python3-torch (bash scripts/setup.sh installs it)"
fi
printf 'junk' >"$tmp/junk.pt"
expect_error "not TorchScript" "junk.pt: not a TorchScript module" "$bin" predict --model "$tmp/junk.pt" --motion "$tmp/motions/a/walk.npz" --combo h --out "$tmp/x.npz"
expect_error "convert to an unknown format" "expected .npz or .pt" "$bin" model convert --model "$tmp/m.npz" --out "$tmp/x.onnx"

# Comparison videos.
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --combo lw_rp_h --size 320x180 --out "$tmp/cmp.mp4" >/dev/null 2>&1
check "render → MP4" test -s "$tmp/cmp.mp4"
check "the MP4 starts with an ftyp box" grep -q ftyp <(head -c 12 "$tmp/cmp.mp4")
# The same bytes whatever the heap held before (glibc fills new and freed memory with the byte):
# x264's MB-tree once read memory it never wrote, and the videos of a report depended on its history.
for fill in 1 165; do
  MALLOC_PERTURB_=$fill "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --combo lw_rp_h --size 320x180 --out "$tmp/cmp_$fill.mp4" >/dev/null 2>&1
  check "render: same bytes with the heap filled with $fill" cmp -s "$tmp/cmp.mp4" "$tmp/cmp_$fill.mp4"
done
frames=$("$bin" motion info "$tmp/p.npz" --json | sed -n 's/.*"frames": \([0-9]*\).*/\1/p')
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 320x180 --out "$tmp/pngs" >/dev/null 2>&1
check "render → one PNG per frame" test "$(ls "$tmp/pngs" | wc -l)" -eq "$frames"
# Root motion (issue 31): train --translation on the tiny model, eval's root metrics beside the zero-translation
# baseline, predict's root as trans, render in world space by default (--space root: root-centred), errors.
"$bin" train --data "$tmp/shards" --out "$tmp/root.npz" --finetune "$tmp/m.npz" --translation --translation-hidden 8 \
  --batch-size 4 --epochs 1 --threads 1 >/dev/null 2>&1
check "train --translation" test -s "$tmp/root.npz"
"$bin" eval --model "$tmp/root.npz" --motions "$tmp/motions" --combos lw_rp_h --out "$tmp/root_results.json" >/dev/null 2>&1
check "eval: root metrics in results.json" grep -qF '"displacement_5s_cm"' "$tmp/root_results.json"
check "eval: the zero-translation baseline beside them" grep -qF '"zero_translation"' "$tmp/root_results.json"
"$bin" predict --model "$tmp/root.npz" --motion "$tmp/motions/a/walk.npz" --combo lw_rp_h --out "$tmp/root_p.npz" >/dev/null 2>&1
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/root_p.npz" --size 320x180 --out "$tmp/world_pngs" >/dev/null 2>&1
check "render: world space → one PNG per frame" test "$(ls "$tmp/world_pngs" | wc -l)" -eq "$frames"
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/root_p.npz" --size 320x180 --space root --out "$tmp/root_pngs" >/dev/null 2>&1
check "render: --space root draws another picture" bash -c "! cmp -s '$tmp/world_pngs/frame_000050.png' '$tmp/root_pngs/frame_000050.png'"
expect_exit "render: an unknown --space" 2 "--space" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/root_p.npz" --space room --out "$tmp/x.mp4"
expect_exit "train --translation without --finetune" 2 "--finetune" "$bin" train --data "$tmp/shards" --out "$tmp/x.npz" --translation
# A render killed mid-write (kill -9) leaves its hidden temporary; the next render of the same output
# removes it once it is 10 minutes old and no process holds it (aged here with touch).
mkdir "$tmp/killed"
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 1280x720 --out "$tmp/killed/k.mp4" >/dev/null 2>&1 &
victim=$!
for _ in $(seq 400); do compgen -G "$tmp/killed/.k.mp4.*.tmp" >/dev/null && break; sleep 0.05; done
kill -9 $victim 2>/dev/null; wait $victim 2>/dev/null
left=$(compgen -G "$tmp/killed/.k.mp4.*.tmp")
check "a killed render leaves its temporary (and no output)" test -n "$left" -a ! -e "$tmp/killed/k.mp4"
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --combo lw_rp_h --size 320x180 --out "$tmp/killed/k.mp4" >/dev/null 2>&1
check "a recent one stays" test -e "$left"
touch -d '20 minutes ago' $left
"$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --combo lw_rp_h --size 320x180 --out "$tmp/killed/k.mp4" >/dev/null 2>&1
check "the next render removes it once old" test -z "$(ls -A "$tmp/killed" | grep -v '^k.mp4$')"
check "…and writes its own" cmp -s "$tmp/cmp.mp4" "$tmp/killed/k.mp4"
"$bin" predict --model "$tmp/m.npz" --imu "$tmp/shards/train_0000.npz" --combo h --out "$tmp/other.npz" >/dev/null
expect_error "render: mismatched lengths" "not the same sequence?" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/other.npz" --size 320x180 --out "$tmp/x.mp4"
expect_error "render: missing truth" "$tmp/none.npz" "$bin" render --truth "$tmp/none.npz" --pred "$tmp/p.npz" --out "$tmp/x.mp4"
expect_error "render: no such folder" "no such folder" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 320x180 --out "$tmp/none/x.mp4"
expect_error "render: bad combination" "unknown location" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --combo lq --out "$tmp/x.mp4"
expect_error "render: bad crf" "crf must be 0–51" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --crf 99 --size 320x180 --out "$tmp/x.mp4"
# The MP4 plays in a browser: headless Chromium (Debian's `chromium`, installed by setup.sh) loads it
# in a <video> element over loopback HTTP and reports its duration and size.
if command -v chromium >/dev/null && [ -x /usr/bin/python3 ]; then
  cat >"$tmp/page.html" <<'HTML'
<!doctype html><video id="v" src="cmp.mp4" muted preload="metadata"></video><pre id="out">pending</pre>
<script>
const v = document.getElementById('v'), out = document.getElementById('out');
v.addEventListener('loadedmetadata', () => { out.textContent = `duration=${v.duration.toFixed(2)} size=${v.videoWidth}x${v.videoHeight}`; });
v.addEventListener('error', () => { out.textContent = 'error ' + (v.error && v.error.code); });
</script>
HTML
  port=$((20000 + $$ % 20000))
  /usr/bin/python3 -m http.server "$port" --bind 127.0.0.1 --directory "$tmp" >/dev/null 2>&1 &
  server=$!
  for _ in $(seq 50); do (exec 3<>/dev/tcp/127.0.0.1/"$port") 2>/dev/null && break; sleep 0.1; done
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$tmp/chromium" --virtual-time-budget=5000 \
    --dump-dom "http://127.0.0.1:$port/page.html" >"$tmp/dom.html" 2>/dev/null
  kill "$server" 2>/dev/null
  rm -rf "$tmp/chromium"
  want=$(awk -v n="$frames" 'BEGIN { printf "duration=%.2f size=320x180", n / 25 }')
  check "Chromium plays the MP4 ($want)" grep -qF "$want" "$tmp/dom.html"
  grep -qF "$want" "$tmp/dom.html" || sed -n 's/.*<pre id="out">\(.*\)<\/pre>.*/Chromium said: \1/p' "$tmp/dom.html"
else
  echo "SKIP: browser check (needs Debian's chromium; bash scripts/setup.sh installs it)"
fi

# Reports and figures.
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" >"$tmp/report.out" 2>/dev/null
check "report completes" grep -qF "complete — open $tmp/report/index.html" "$tmp/report.out"
check "report wrote results.json" grep -qF '"lw_rp_h"' "$tmp/report/results.json"
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" >"$tmp/report2.out" 2>/dev/null
check "a rerun skips finished items" grep -qF "0 rendered, 2 already done" "$tmp/report2.out"
# Issue 29: the regression gate. Against itself: nothing regressed, exit 0; against a baseline whose MPJVE was
# 20 % lower: every combination regressed, exit 3, regressions.md/.json naming them; a missing baseline: exit 1.
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" \
  --baseline "$tmp/report" >"$tmp/gate0.out" 2>/dev/null
check "gate: against itself exits 0" test $? -eq 0
check "gate: … and says so" grep -qF "regressions against $tmp/report: 0 of 2 combinations past 5%" "$tmp/gate0.out"
mkdir -p "$tmp/better"
/usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
for c in r["combinations"].values(): c["mpjve_cm"] *= 0.8
json.dump(r, open(sys.argv[2], "w"))' "$tmp/report/results.json" "$tmp/better/results.json"
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" \
  --baseline "$tmp/better" --max-regression 10% >"$tmp/gate1.out" 2>/dev/null
check "gate: a regression exits 3" test $? -eq 3
check "gate: regressions.md names them" grep -q "2 of 2 combinations regressed past 10%" "$tmp/report/regressions.md"
check "gate: regressions.json too" grep -q '"regressed": 2' "$tmp/report/regressions.json"
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" \
  --baseline "$tmp/better" --max-regression 30% >/dev/null 2>&1
check "gate: within a looser threshold exits 0" test $? -eq 0
expect_exit "gate: no baseline results" 1 "$tmp/nothing/results.json" "$bin" report --motions "$tmp/motions/a" --out "$tmp/r_gate" --baseline "$tmp/nothing"
check "… before any work" test ! -e "$tmp/r_gate"
expect_exit "gate: a bad threshold" 2 "--max-regression" "$bin" report --motions "$tmp/motions/a" --out "$tmp/r_gate" --baseline "$tmp/report" --max-regression 5
expect_exit "gate: a threshold without a baseline" 2 "--max-regression" "$bin" report --motions "$tmp/motions/a" --out "$tmp/r_gate" --max-regression 5%
# Issue 29: methods side by side. The report's stored predictions are another method's folder, scored as the model
# (float32 files: 1e-3); `eval --predictions` on them gives the report's numbers; the mean pose beside them.
mkdir -p "$tmp/train_m" && cp "$tmp/motions/b/walk.npz" "$tmp/train_m/walk.npz"
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 320x180 --method tiny=model:"$tmp/m.npz" \
  --method copy=predictions:"$tmp/report/predictions/report" --method mean=mean-pose:"$tmp/train_m" --difference mean,tiny \
  --out "$tmp/methods" >"$tmp/methods.out" 2>/dev/null
check "methods: the report completes" grep -qF "2 rendered, 0 already done; complete" "$tmp/methods.out"
for f in results/tiny.json results/copy.json results/mean.json comparison.json figures/methods.md predictions/mean/walk/lw.npz; do
  check "methods: $f" test -s "$tmp/methods/$f"
done
check "methods: a row per method in the table" test "$(grep -cE '^\| (tiny|copy|mean) \|' "$tmp/methods/figures/methods.md")" -eq 3
"$bin" eval --predictions "$tmp/report/predictions/report" --motions "$tmp/motions/a" --combos lw,lw_rp_h --out "$tmp/ev_rep.json" >/dev/null 2>&1
/usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: methods: one set of numbers inside and outside"; }
import json, sys
t = sys.argv[1]
c = json.load(open(t + "/methods/comparison.json"))["combinations"]
rep = json.load(open(t + "/report/results.json"))["combinations"]
ev = json.load(open(t + "/ev_rep.json"))["combinations"]
for combo in ("lw", "lw_rp_h"):
    for metric in ("mpjve_cm", "mpjpe_cm", "mpjre_deg"):
        a, b, r, e = c[combo]["tiny"][metric], c[combo]["copy"][metric], rep[combo][metric], ev[combo][metric]
        assert abs(a - r) < 1e-9 and abs(b - a) < 1e-3 and abs(e - r) < 1e-3, (combo, metric, a, b, r, e)
PY
if command -v chromium >/dev/null 2>&1; then  # the page's picker: one combination and one method chosen
  sed 's|</body>|<script>document.getElementById("combo").value="lw";document.querySelector("input.method[value=\\"2\\"]").checked=false;pick();</script></body>|' \
    "$tmp/methods/index.html" >"$tmp/methods/picked.html"
  timeout 120 chromium --headless=new --no-sandbox --disable-gpu --allow-file-access-from-files --user-data-dir="$tmp/chromium" \
    --virtual-time-budget=2000 --dump-dom "file://$tmp/methods/picked.html" >"$tmp/picked_dom.html" 2>/dev/null
  rm -rf "$tmp/chromium"
  check "methods: the picker hides the other combinations" grep -qF '<section class="combo" data-combo="lw_rp_h" hidden="">' "$tmp/picked_dom.html"
  check "methods: … and keeps the chosen one" grep -qF '<section class="combo" data-combo="lw">' "$tmp/picked_dom.html"
  check "methods: the unchecked method's columns hidden" grep -qF '<th class="m2" hidden="">' "$tmp/picked_dom.html"
  check "methods: the others shown" grep -qF '<th class="m1">' "$tmp/picked_dom.html"
fi
expect_exit "methods: a bad kind" 2 "'x=film': expected NAME=model" "$bin" report --motions "$tmp/motions/a" --method x=film --out "$tmp/r_m"
expect_exit "methods: a name twice" 2 "--method: the name 'a' is given twice" "$bin" report --motions "$tmp/motions/a" --method a=model --method a=model --out "$tmp/r_m"
expect_exit "methods: five" 2 "at most 4" "$bin" report --motions "$tmp/motions/a" --method a=model --method b=model --method c=model --method d=model --method e=model --out "$tmp/r_m"
expect_exit "methods: a difference of an unknown method" 2 "--difference: 'z' is not one of the report's methods (a, b)" "$bin" report --motions "$tmp/motions/a" --method a=model --method b=model --difference a,z --out "$tmp/r_m"
expect_exit "methods: a predictions folder with a hole" 1 "method 'p': no prediction" "$bin" report --motions "$tmp/motions" --method p=predictions:"$tmp/report/predictions/report" --out "$tmp/r_m"
expect_exit "methods: --model and --method" 2 "--model" "$bin" report --motions "$tmp/motions/a" --model "$tmp/m.npz" --method a=model --out "$tmp/r_m"
check "methods: bad methods leave no folder" test ! -e "$tmp/r_m"
echo '{"sequences": ["walk.npz"], "methods": [{"name": "a", "model": ""}, {"name": "b", "film": "x"}]}' >"$tmp/motions/a/spec_m.json"
expect_exit "methods: a spec's unknown key" 1 "spec_m.json:methods[1]: unknown key 'film'" "$bin" report "$tmp/motions/a/spec_m.json" --out "$tmp/r_m"
rm -f "$tmp/motions/a/spec_m.json"
# The gate's images: two reports of two models, each the other's baseline at 0 %: whichever regressed gets its
# worst frame (1280×720), linked from regressions.md.
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/noisy.npz" --out "$tmp/noisy_report" >/dev/null 2>&1
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/m.npz" --out "$tmp/report" --baseline "$tmp/noisy_report" --max-regression 0% >/dev/null 2>&1
s1=$?
"$bin" report --motions "$tmp/motions/a" --combos lw,lw_rp_h --size 160x90 --model "$tmp/noisy.npz" --out "$tmp/noisy_report" --baseline "$tmp/report" --max-regression 0% >/dev/null 2>&1
s2=$?
check "gate images: one of two different models regressed against the other" test $((s1 + s2)) -ge 3
images=$(find "$tmp/report/regressions" "$tmp/noisy_report/regressions" -name '*.png' 2>/dev/null | wc -l)
check "gate images: one per regressed combination" test "$images" -ge 1
for png in $(find "$tmp/report/regressions" "$tmp/noisy_report/regressions" -name '*.png' 2>/dev/null); do
  check "gate images: $(basename "$png") is 1280x720" test "$(/usr/bin/python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print("%dx%d" % struct.unpack(">II", d[16:24]))' "$png")" = 1280x720
  dir=$(dirname "$(dirname "$png")")
  check "gate images: regressions.md links $(basename "$png")" grep -qF "](regressions/$(basename "$png"))" "$dir/regressions.md"
done
"$bin" figure "$tmp/report/results.json" "$tmp/results.json" --labels mine,eval --out "$tmp/figs" >/dev/null
check "figure → SVG" grep -qF "<svg" "$tmp/figs/accuracy_by_group.svg"
check "figure → PDF" grep -q "^%PDF-1" "$tmp/figs/accuracy_by_region.pdf"
check "figure → CSV table" grep -qF "eval,lw_rp_h," "$tmp/figs/table.csv"
echo '{"sequences": ["walk.npz"], "combinations": ["lw_rw_lp_rp"]}' >"$tmp/motions/a/spec.json"
expect_error "spec: unsupported combination" "'lw_rw_lp_rp' is not one of the 24" "$bin" report "$tmp/motions/a/spec.json" --out "$tmp/r2"
# A flag given with a spec overrides the spec's key (as --out and --model do); one not given leaves it.
echo '{"sequences": ["walk.npz"], "combinations": ["lw"], "size": "160x90", "refine": false}' >"$tmp/motions/a/spec3.json"
"$bin" report "$tmp/motions/a/spec3.json" --combos lw_rp_h --model "$tmp/m.npz" --out "$tmp/r_over" >/dev/null 2>&1
check "report: --combos overrides the spec's combinations" test -s "$tmp/r_over/videos/walk/lw_rp_h.mp4" -a ! -e "$tmp/r_over/videos/walk/lw.mp4"
check "report: the spec's refine stays when --no-refine is not given" grep -q '"refined": false' "$tmp/r_over/results.json"
echo '{"sequences": ["gone.npz"]}' >"$tmp/motions/a/spec2.json"
expect_error "spec: missing file" "gone.npz: no such file" "$bin" report "$tmp/motions/a/spec2.json" --out "$tmp/r2"
expect_exit "report: unknown --aa" 2 "--aa: unknown anti-aliasing 'msaa8'" "$bin" report --motions "$tmp/motions/a" --aa msaa8 --out "$tmp/r2"
expect_exit "demo: unknown --aa" 2 "--aa: unknown anti-aliasing 'msaa8'" "$bin" demo --aa msaa8 --out "$tmp/r2"
expect_error "report: unwritable folder" "cannot create the folder" "$bin" report --motions "$tmp/motions/a" --out /proc/imuposer_report
expect_error "report: a broken model" "junk.pt: not a TorchScript module" "$bin" report --motions "$tmp/motions/a" --model "$tmp/junk.pt" --out "$tmp/r_junk"
check "report: a broken model leaves no folder" test ! -e "$tmp/r_junk"
expect_error "report: bad shard" "K must be 1 … N" "$bin" report --motions "$tmp/motions/a" --out "$tmp/r2" --shard 3/2
expect_error "figure: not results" "missing key 'combinations'" "$bin" figure "$tmp/motions/a/spec.json" --out "$tmp/figs2"
rm -f "$tmp/motions/a/spec.json" "$tmp/motions/a/spec2.json" "$tmp/motions/a/spec3.json"

# A full disk: a 64 KiB tmpfs (needs root; skipped where mounting is not allowed).
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  cp "$tmp/cmp.mp4" "$tmp/full/keep.mp4" 2>/dev/null || true
  expect_error "render: full disk" "cannot write" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 1280x720 --crf 0 --out "$tmp/full/big.mp4"
  check "full disk: no partial output" test ! -e "$tmp/full/big.mp4"
  check "full disk: no temporary left" test -z "$(ls -A "$tmp/full" | grep -v '^keep.mp4$')"
  umount "$tmp/full"
else
  echo "SKIP: full-disk check (mounting a tmpfs needs root)"
fi

# Issue 11: runs sharing a folder, repeated combinations, things that are not files, exit codes.
rep=("$bin" report --motions "$tmp/motions/a" --combos lw,rw,h,lw_rp_h --size 160x90 --model "$tmp/m.npz")
# together NAME LOG1 LOG2 ARGS1 -- ARGS2: the report with each set of extra arguments, both at once; both must exit 0.
together() {
  local name=$1 log1=$2 log2=$3 a=() b=()
  shift 3
  while [ "$1" != -- ]; do a+=("$1"); shift; done
  shift
  b=("$@")
  "${rep[@]}" "${a[@]}" >"$log1" 2>&1 &
  local p1=$!
  "${rep[@]}" "${b[@]}" >"$log2" 2>&1 &
  local p2=$!
  wait $p1; local r1=$?
  wait $p2; local r2=$?
  check "$name: both exit 0" test $r1 -eq 0 -a $r2 -eq 0
  [ $r1 -eq 0 -a $r2 -eq 0 ] || cat "$log1" "$log2"
}
together "two runs on one folder" "$tmp/both1.out" "$tmp/both2.out" --out "$tmp/both" -- --out "$tmp/both"
check "two runs on one folder: the summary is written" test -s "$tmp/both/index.html" -a -s "$tmp/both/results.json"
"${rep[@]}" --out "$tmp/both" >"$tmp/both3.out" 2>&1
check "two runs on one folder: every video parses (a rerun skips all 4)" grep -qF "0 rendered, 4 already done" "$tmp/both3.out"
check "two runs on one folder: no temporary left" test -z "$(find "$tmp/both" -name '*.tmp*')"
together "two shards finishing together" "$tmp/s1.out" "$tmp/s2.out" --out "$tmp/shards2" --shard 1/2 -- --out "$tmp/shards2" --shard 2/2
check "two shards finishing together: figures and index written" test -s "$tmp/shards2/figures/accuracy_by_group.svg" -a -s "$tmp/shards2/index.html"
check "two shards: the last to finish reports completion" grep -qF "complete — open" "$tmp/s1.out" "$tmp/s2.out"
expect_exit "eval: a combination twice" 1 "--combos: combination 'lw' is listed twice" "$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --combos lw,lw --out "$tmp/r.json"
expect_exit "report: the same combination in two spellings" 1 "combination 'h_lw' is listed twice (as lw_h)" "${rep[@]:0:4}" --combos lw_h,h_lw --out "$tmp/r3"
expect_exit "unknown command" 2 "unknown command 'frobnicate'" "$bin" frobnicate
expect_exit "unknown model command" 2 "unknown command 'frobnicate'" "$(dirname "$bin")/imuposer-model" frobnicate
expect_exit "unknown flag" 2 "" "$bin" eval --no-such-flag
expect_exit "train: negative learning rate" 2 "--lr: '-1' is not a number in" "$bin" train --data "$tmp/shards" --out "$tmp/x.npz" --lr -1
expect_exit "report: shard beyond int" 2 "K and N must be at most" "${rep[@]}" --out "$tmp/r3" --shard 1/2147483648
mkfifo "$tmp/fifo.bvh" "$tmp/fifo.json"
expect_exit "motion import of a FIFO" 1 "fifo.bvh: a FIFO, not a regular file" timeout 20 "$bin" motion import "$tmp/fifo.bvh" --out "$tmp/x.npz"
expect_exit "report spec that is a FIFO" 1 "fifo.json: a FIFO, not a regular file" timeout 20 "$bin" report "$tmp/fifo.json"
expect_exit "figure of a FIFO" 1 "fifo.json: a FIFO, not a regular file" timeout 20 "$bin" figure "$tmp/fifo.json" --out "$tmp/figs3"
expect_exit "noise model that is a FIFO" 1 "fifo.json: a FIFO, not a regular file" timeout 20 "$bin" eval --model "$tmp/m.npz" --motions "$tmp/motions" --noise-model "$tmp/fifo.json" --out "$tmp/r.json"
expect_exit "pose from /dev/zero" 1 "/dev/zero: a character device, not a regular file" timeout 20 "$bin" snapshot --pose /dev/zero --out "$tmp/x.png"
expect_exit "report spec that is a folder" 1 "a folder, not a regular file" "$bin" report "$tmp/motions"
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  /usr/bin/python3 -c "import numpy as np; np.savez('$tmp/empty_imu.npz', acc=np.zeros((0, 5, 3), np.float32), ori=np.zeros((0, 5, 9), np.float32))"
  expect_exit "predict on 0 IMU frames" 1 "no IMU frames" "$bin" predict --model "$tmp/m.npz" --imu "$tmp/empty_imu.npz" --combo h --out "$tmp/x.npz"
else
  echo "SKIP: 0-frame IMU check (needs Debian's python3-numpy; bash scripts/setup.sh installs it)"
fi
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  "$bin" synth --motions "$tmp/motions" --out "$tmp/full/shards" --val-subjects b >/dev/null 2>"$tmp/synth_full.err"
  check "synth: full disk exits 1" test $? -eq 1
  check "synth: full disk says cannot write" grep -qF "cannot write" "$tmp/synth_full.err"
  check "synth: full disk leaves no empty manifest" test ! -e "$tmp/full/shards/manifest.json" -o -s "$tmp/full/shards/manifest.json"
  umount "$tmp/full"
fi

# A full disk after good outputs were written: each command fails with one line and exit 1, and what
# was there stays whole (the files are compared before and after).
if mount -t tmpfs -o size=4m tmpfs "$tmp/full" 2>/dev/null; then
  "$bin" synth --motions "$tmp/motions" --out "$tmp/full/shards" --val-subjects b >/dev/null 2>&1
  check "synth into the small disk" test -s "$tmp/full/shards/manifest.json"
  echo old >"$tmp/full/keep.ply"
  echo old >"$tmp/full/keep.pt"
  mkdir -p "$tmp/full/frames" && echo old >"$tmp/full/frames/frame_000000.png"
  (cd "$tmp/full" && find . -type f | sort | xargs md5sum) >"$tmp/full_before.md5"
  dd if=/dev/zero of="$tmp/full/filler" bs=4k 2>/dev/null || true
  expect_exit "full disk: body export" 1 "No space left on device" "$bin" body export --out "$tmp/full/keep.ply"
  expect_exit "full disk: model convert .pt" 1 "No space left on device" "$bin" model convert --model "$tmp/m.npz" --out "$tmp/full/keep.pt"
  expect_exit "full disk: render a PNG sequence" 1 "No space left on device" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 320x180 --out "$tmp/full/frames"
  expect_exit "full disk: render a PNG sequence into a new folder" 1 "No space left on device" "$bin" render --truth "$tmp/motions/a/walk.npz" --pred "$tmp/p.npz" --size 320x180 --out "$tmp/full/new_frames"
  check "full disk: the new frame folder removed" test ! -e "$tmp/full/new_frames"
  "$bin" synth --motions "$tmp/motions" --out "$tmp/full/shards" --val-subjects b --seed 1 >/dev/null 2>"$tmp/synth_full.err"
  check "full disk: synth over a dataset exits 1" test $? -eq 1
  check "full disk: synth says why" grep -qF "No space left on device" "$tmp/synth_full.err"
  expect_exit "full disk: standard output" 1 "cannot write the standard output" sh -c "'$bin' combos --json >'$tmp/full/c.json'"
  rm -f "$tmp/full/filler" "$tmp/full/c.json"
  (cd "$tmp/full" && find . -type f | sort | xargs md5sum) >"$tmp/full_after.md5"
  check "full disk: every earlier output unchanged, nothing else left" cmp -s "$tmp/full_before.md5" "$tmp/full_after.md5"
  check "full disk: no hidden leftovers but the lock" test -z "$(ls -A "$tmp/full" "$tmp/full/frames" "$tmp/full/shards" | grep '^\.' | grep -v '^\.synth\.lock$')"
  umount "$tmp/full"
else
  echo "SKIP: full-disk checks over earlier outputs (mounting a tmpfs needs root)"
fi
expect_exit "standard output to /dev/full" 1 "cannot write the standard output" sh -c "'$bin' combos --json >/dev/full"
# One synth per folder at a time: a second while the first holds the folder's lock is refused.
flock "$tmp/shards/.synth.lock" sleep 30 &
locker=$!
sleep 0.5
expect_exit "synth: a second run into a folder in use" 1 "another \`imuposer synth\` is writing" "$bin" synth --motions "$tmp/motions" --out "$tmp/shards" --val-subjects b
kill "$locker" 2>/dev/null
wait "$locker" 2>/dev/null

# Bad input.
expect_exit "missing model" 1 "$tmp/none.npz: no such model file" "$bin" predict --model "$tmp/none.npz" --motion "$tmp/motions/a/walk.npz" --combo h --out "$tmp/x.npz"
expect_exit "IMU file without acc" 1 "missing key 'acc'" "$bin" predict --model "$tmp/m.npz" --imu "$tmp/motions/a/walk.npz" --combo h --out "$tmp/x.npz"
expect_exit "unknown combination" 2 "unknown location 'lx'" "$bin" predict --model "$tmp/m.npz" --motion "$tmp/motions/a/walk.npz" --combo lx --out "$tmp/x.npz"
expect_exit "a motion file as model" 1 "missing key 'meta'" "$bin" eval --model "$tmp/motions/a/walk.npz" --motions "$tmp/motions" --out "$tmp/r.json"
expect_exit "train without shards" 1 "no manifest.json" "$bin" train --data "$tmp/none" --out "$tmp/x.npz"
expect_exit "eval without motions" 1 "$tmp/none: no such folder" "$bin" eval --model "$tmp/m.npz" --motions "$tmp/none" --out "$tmp/r.json"
check "no failed command wrote x.npz" test ! -e "$tmp/x.npz"

finish
