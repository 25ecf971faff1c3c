#!/usr/bin/env bash
# The live mode end to end over loopback, as a user runs it: `imuposer live` receiving what
# `imuposer live replay` streams (a walk with a watch on the left wrist and a phone in the right pocket,
# 5 % loss, duplicates, reordering, jitter; the watch leaving at 3 s) plus malformed datagrams; a phone
# at the ear in a call feeding the head; the JSON
# lines and the official text format it sends; the browser view in headless Chromium (the pose it shows
# equals forward kinematics of the JSON line of the same tick); its recording rendered by `report`; bad
# ports and flags.
# Usage: live_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
base=$((21000 + ($$ % 4000) * 10))  # 5 receiving ports and 2 for the outputs, per test process
# Listeners are killed once what they hear is done (or at exit, by lib.sh); their SECONDS only bound a run
# that dies first. They must outlast a starved machine: a 60 s bound once cut off the JSON lines of a run
# that took 13 minutes.
listen() {  # PORT SECONDS FILE: every datagram received, one per line
  "$py" -c '
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", int(sys.argv[1]))); s.settimeout(0.5)
end = time.time() + float(sys.argv[2])
with open(sys.argv[3], "w") as f:
    while time.time() < end:
        try: d = s.recv(65536)
        except socket.timeout: continue
        f.write(d.decode("utf-8", "replace").rstrip("\n") + "\n"); f.flush()
' "$1" "$2" "$3" &
}
listen $((base + 5)) 1800 "$tmp/json.txt"
listener1=$!
listen $((base + 6)) 1800 "$tmp/official.txt"
listener2=$!
# Until SIGINT (the replay's start-up takes its time, more so under sanitizers).
"$bin" live --bind 127.0.0.1 --ports "$base-$((base + 4))" --out-udp "127.0.0.1:$((base + 5))" \
  --official-out "127.0.0.1:$((base + 6))" --view "127.0.0.1:$((base + 9))" --record "$tmp/rec" \
  >"$tmp/live.out" 2>"$tmp/live.err" &
live=$!
for _ in $(seq 100); do grep -q "receiving on" "$tmp/live.err" 2>/dev/null && break; sleep 0.1; done
# The browser view, while the replay streams: the page closes its event stream after 25 poses with devices.
if command -v chromium >/dev/null; then
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$tmp/chromium" \
    --virtual-time-budget=60000 --dump-dom "http://127.0.0.1:$((base + 9))/?events=25&with-devices" \
    >"$tmp/view.html" 2>/dev/null &
  browser=$!
fi
"$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_rp --to "127.0.0.1:$base" --loss 0.05 \
  --duplicate 0.02 --reorder 0.02 --jitter-ms 10 --duration 5 --leave lw@3 --seed 3 >"$tmp/replay.out"
check "replay streams" grep -q "datagrams sent" "$tmp/replay.out"
"$py" -c '
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); a = ("127.0.0.1", int(sys.argv[1]))
for d in (b"\x00\xff", b"left;phone:1 2", b"x" * 2000, b"up;phone:1 2 0 0 0 0 0 0 1", b"left;phone:1 2 0 nan 0 0 0 0 1",
          b"calibrate worn", b"calibrate\n"):
    s.sendto(d, a)
' $((base + 2))
# The view's other answers (while it serves): the skeleton, and refusals.
"$py" - "127.0.0.1:$((base + 9))" "$tmp/body.json" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the view's HTTP answers"; }
import http.client, json, socket, sys
host, port = sys.argv[1].split(":")
def ask(method, path):
    c = http.client.HTTPConnection(host, int(port), timeout=10); c.request(method, path); r = c.getresponse()
    return r.status, r.read()
status, body = ask("GET", "/body.json")
assert status == 200 and len(json.loads(body)["parents"]) == 24
open(sys.argv[2], "wb").write(body)
assert ask("GET", "/nothing")[0] == 404 and ask("POST", "/")[0] == 405
status, page = ask("GET", "/")
assert status == 200 and b"EventSource" in page
s = socket.create_connection((host, int(port)), timeout=10); s.sendall(b"GET / HTTP/1.1\r\nX: " + b"y" * 9000)
assert s.recv(100).startswith(b"HTTP/1.1 431"), "an oversized request head"
PY
sleep 1
kill -INT $live
wait $live
check "live exits 0 on SIGINT" test $? -eq 0
check "its counters" grep -q "^live: [0-9]* ticks" "$tmp/live.out"
sleep 0.5
kill $listener1 $listener2 2>/dev/null
check "bad datagrams counted by kind" grep -q "bad: too_long=1 not_text=1 unknown_side=1 wrong_count=1 not_finite=1" "$tmp/live.out"
check "… and logged once per kind" test "$(grep -c 'a bad datagram' "$tmp/live.err")" -eq 5
check "calibration by datagram" grep -q "^live: calibrated [0-9] device" "$tmp/live.err"
check "two-step step 2 without step 1 says so" grep -q 'step 2 (worn): 0 device(s).*send "calibrate lying" first' "$tmp/live.err"
sleep 0.5
"$py" - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the JSON lines and official lines"; }
import json, math, sys
t = sys.argv[1]
lines = [json.loads(l) for l in open(t + "/json.txt") if l.strip()]
ticks = [l["tick"] for l in lines]
assert ticks == list(range(ticks[0], ticks[0] + len(ticks))), "a tick was skipped"  # loopback loses nothing
assert len(lines) >= 150, len(lines)
both = [l for l in lines if l["locations"] == "lw_rp"]
pocket = [l for l in lines if l["locations"] == "rp"]
assert len(both) >= 50 and len(pocket) >= 20, (len(both), len(pocket))  # of ~85 and ~38: a busy machine sends late
with_devices = [l for l in lines if l["locations"] != "none"]
# After it left, the watch never comes back (before, a tick may miss a late sample on a busy machine).
assert all(l["locations"] == "rp" for l in with_devices[-30:]), [l["locations"] for l in with_devices[-30:]]
assert both[0]["feeds"] == {"lw": "Left_watch", "rp": "Right_phone"}, both[0]["feeds"]
for l in lines:
    assert len(l["pose"]) == 72 and all(math.isfinite(x) for x in l["pose"])
moving = [l for l in both if any(abs(x) > 1e-3 for x in l["pose"])]
assert len(moving) == len(both)
# The root (issue 31; the shipped model has root motion): three finite numbers a line, moving while the devices
# stream, and never jumping (the watch leaving restarts the root network: no tick moves it 25 cm, 6 m/s).
for l in lines:
    assert len(l["root"]) == 3 and all(math.isfinite(x) for x in l["root"]), l["root"]
travel = math.hypot(with_devices[-1]["root"][0] - with_devices[0]["root"][0], with_devices[-1]["root"][2] - with_devices[0]["root"][2])
assert travel > 0.3, travel
steps = [math.hypot(b["root"][0] - a["root"][0], b["root"][2] - a["root"][2]) for a, b in zip(lines, lines[1:])]
assert max(steps) < 0.25, max(steps)
off = [l for l in open(t + "/official.txt") if l.strip()]
assert len(off) == len(lines), (len(off), len(lines))
a, q = off[-1].strip().rstrip("$").split("#")
assert len(a.split(",")) == 15 and len(q.split(",")) == 20
PY
if [ -n "${browser:-}" ]; then
  wait $browser
  "$py" - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the browser view shows the pose"; }
import json, re, sys
import numpy as np
from scipy.spatial.transform import Rotation
t = sys.argv[1]
dom = open(t + "/view.html").read()
m = re.search(r"<body([^>]*)>", dom)
assert m, dom[:500]
attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', m.group(1)))
assert attrs.get("done") == "1", attrs  # it saw 25 poses with devices
lines = {l["tick"]: l for l in map(json.loads, filter(str.strip, open(t + "/json.txt")))}
line = lines[int(attrs["tick"])]
assert attrs["locations"] == line["locations"] != "none", (attrs, line["locations"])
body = json.load(open(t + "/body.json"))
P, J = body["parents"], np.array(body["rest_joints"])
R = Rotation.from_rotvec(np.array(line["pose"]).reshape(24, 3)).as_matrix()
G, p = [None] * 24, [None] * 24
for j in range(24):
    if P[j] < 0:
        G[j], p[j] = R[j], J[j]
    else:
        G[j], p[j] = G[P[j]] @ R[j], p[P[j]] + G[P[j]] @ (J[j] - J[P[j]])
shown_root = [float(x) for x in attrs["root"].split(",")]
assert max(abs(a - b) for a, b in zip(shown_root, line["root"])) < 2e-6, (shown_root, line["root"])
for name, j in (("left-wrist", 20), ("head", 15)):
    shown = np.array([float(x) for x in attrs[name].split(",")])
    assert np.abs(shown - (p[j] - p[0])).max() < 2e-6, (name, shown, p[j] - p[0])
assert np.abs(p[20] - p[0] - (J[20] - J[0])).max() > 0.05  # a pose, not the rest pose
PY
  grep -q 'id="status">tick [0-9]* ' "$tmp/view.html" || sed -n 's/.*<pre id="status">\([^<]*\)<.*/the view said: \1/p' "$tmp/view.html"
  check "the view's status line" grep -q 'id="status">tick [0-9]* ' "$tmp/view.html"
else
  echo "SKIP: the browser view (needs Debian's chromium; bash scripts/setup.sh installs it)"
fi
check "recorded packets" test -s "$tmp/rec/packets.tsv"
check "recorded poses and IMUs" test -s "$tmp/rec/motions/live.npz" -a -s "$tmp/rec/imu/live.npz"
"$bin" report --motions "$tmp/rec/motions" --imu "$tmp/rec/imu" --combos lw_rp --size 160x90 --no-refine --out "$tmp/rep" >/dev/null 2>&1
check "the recording renders with report" test -s "$tmp/rep/videos/live/lw_rp.mp4"

# A phone at the ear in a call (replay --phone-at-head), with UWB ranging: the live mode feeds the head from it.
listen $((base + 5)) 1800 "$tmp/ear.txt"
listener3=$!
"$bin" live --bind 127.0.0.1 --ports "$base" --out-udp "127.0.0.1:$((base + 5))" --duration 7 >"$tmp/ear.out" 2>"$tmp/ear.err" &
live=$!
for _ in $(seq 100); do grep -q "receiving on" "$tmp/ear.err" 2>/dev/null && break; sleep 0.1; done
"$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_h --phone-at-head --uwb-period 0.1 \
  --to "127.0.0.1:$base" --duration 4 >/dev/null
wait $live
sleep 0.5
kill $listener3 2>/dev/null
"$py" - "$tmp/ear.txt" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: a phone at the ear feeds the head"; }
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
ear = [l for l in lines if l["locations"] == "lw_h"]
assert len(ear) >= 50, len(ear)  # of ~100
assert ear[-1]["feeds"] == {"lw": "Left_watch", "h": "Right_phone"}, ear[-1]["feeds"]
PY

# A UWB period shorter than a sample ranges once per sample, and says so.
"$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_rp --uwb-period 0.001 \
  --to "127.0.0.1:$((base + 8))" --duration 0.2 >/dev/null 2>"$tmp/uwb.err"
check "replay: a UWB period below 1/rate is named" grep -q "UWB ranges once per sample (--uwb-period 0.001 s" "$tmp/uwb.err"

# Bad input: one line, exit 1.
"$py" -c '
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", int(sys.argv[1])))
open(sys.argv[2], "w").close(); time.sleep(20)
' $((base + 7)) "$tmp/bound" &
binder=$!
for _ in $(seq 100); do [ -e "$tmp/bound" ] && break; sleep 0.1; done
expect_exit "a port in use" 1 "127.0.0.1:$((base + 7)) is in use" "$bin" live --bind 127.0.0.1 --ports $((base + 7)) --duration 1
expect_exit "bad ports" 2 "abc: expected ports" "$bin" live --bind 127.0.0.1 --ports abc --duration 1
expect_exit "a bad output address" 1 "--out-udp nowhere: expected HOST:PORT" "$bin" live --bind 127.0.0.1 --ports $((base + 8)) --out-udp nowhere --duration 1
expect_exit "replay: two phones" 1 "needs two phones" "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lp_rp --to 127.0.0.1:$((base + 8))
expect_exit "replay: leaving where no device is" 1 "no device at h" "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw --leave h@1 --to 127.0.0.1:$((base + 8))
expect_exit "replay: a phone at the head without h" 1 "--phone-at-head: --combo lw has no device at the head" "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw --phone-at-head --to 127.0.0.1:$((base + 8))
expect_exit "replay: a negative UWB period" 2 "--uwb-period" "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_rp --uwb-period -1 --to 127.0.0.1:$((base + 8))
kill $binder 2>/dev/null

# The replayed tracking study and the IMU-only placement model.
"$bin" live study --participants 1 --out "$tmp/study.json" >"$tmp/study.out" 2>&1
check "live study runs" grep -q "^  earbuds 100.0 % of ticks" "$tmp/study.out"
check "… with status and IMU only" test "$(grep -c '^  watch   100.0 %' "$tmp/study.out")" -eq 2
"$py" -c 'import json, sys; r = json.load(open(sys.argv[1])); assert set(r) >= {"with_status", "imu_only"}; assert r["with_status"]["devices"]["phone"]["ticks"] > 1000' "$tmp/study.json" &&
  pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the study's JSON"; }
expect_exit "study: a bad trial" 2 "" "$bin" live study --trial walk
"$bin" live study --trial walk 2>&1 | grep -q "walk: expected NAME=MOTION.npz" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the bad trial named"; }
expect_exit "study: two trials of one name" 2 "" "$bin" live study --trial "a=$src/samples/mocap/walk.npz" --trial "a=$src/samples/mocap/jog.npz"
expect_exit "study: --out a folder" 1 "is a folder" "$bin" live study --out "$tmp"
expect_exit "study: a negative seed" 2 "" "$bin" live study --seed -1 --out "$tmp/neg.json"
"$bin" live study --seed -1 2>&1 | grep -q "^imuposer: error: --seed: expected an integer 0 to 18446744073709551615, got -1" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the negative seed named"; }
expect_exit "study: a seed beyond 2^64 - 1" 2 "" "$bin" live study --seed 18446744073709551616 --out "$tmp/neg.json"
check "… and nothing written" test ! -e "$tmp/neg.json"
expect_exit "a view port out of range" 1 "the port must be a number 1–65535" "$bin" live --bind 127.0.0.1 --ports $((base + 8)) --view 127.0.0.1:91636 --duration 1
expect_exit "study: a missing trial file" 1 "$tmp/none.npz" "$bin" live study --trial "walk=$tmp/none.npz"
expect_exit "study: no folder for --out" 1 "no such folder" "$bin" live study --out "$tmp/nowhere/s.json"
"$bin" live placement --eval "$src/samples/mocap" >"$tmp/placement.out" 2>&1
check "live placement scores the shipped model" grep -q "% right (pocket" "$tmp/placement.out"
expect_exit "placement: nothing to do" 2 "" "$bin" live placement
expect_exit "placement: no motions" 1 "no such folder" "$bin" live placement --motions "$tmp/none" --out "$tmp/p.json"
wait
finish
