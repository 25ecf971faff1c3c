#!/usr/bin/env bash
# The live mode against hostile input (issue 28), over loopback as an attacker on the network would try it:
# a datagram that overflows float32, a flood of tiny sensor steps, a garbage flood with --record, a flood of
# calibration commands, sources outside --allow, the browser view held by idle and slow clients, --record
# into an earlier recording, kill -9 while recording, malformed ports, and `live replay`'s bounds. Each
# defect the issue names fails here on the code before its fix. Throughput under the floods (25 ticks/s
# held) is measured by bench/live_hostile_bench.sh, not asserted here.
# Usage: live_hostile_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
base=$((31000 + ($$ % 3000) * 10))
walk="$src/samples/mocap/walk.npz"

started() {  # ERRFILE: wait for "receiving on"
  for _ in $(seq 200); do grep -q "receiving on" "$1" 2>/dev/null && return 0; sleep 0.1; done
  return 1
}
# send PORT SECONDS RATE KIND: KIND datagrams at RATE a second for SECONDS (bounded, loopback only).
send() {
  "$py" - "$@" <<'PY'
import socket, sys, time
port, seconds, rate, kind = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
a = ("127.0.0.1", port)
end = time.time() + seconds
i = 0
while time.time() < end:
    for _ in range(int(rate / 100)):
        if kind == "tiny":  # one watch, sensor times 1 us apart
            d = b"left;watch:1700000000 %.6f 0.1 0.2 9.8 0 0 0 1" % (100 + i * 1e-6)
        elif kind == "garbage":
            d = b"left;phone:1 2 x" + str(i).encode()
        elif kind == "lying":
            d = b"calibrate lying"
        else:
            raise SystemExit("unknown kind " + kind)
        try: s.sendto(d, a)
        except OSError: pass
        i += 1
    time.sleep(0.01)
PY
}

# 1. One datagram overflowing float32 (1e60) among a real stream: live stays up, counts it, records all.
"$bin" live --bind 127.0.0.1 --ports "$base" --duration 6 --no-refine --record "$tmp/rec1" \
  >"$tmp/l1.out" 2>"$tmp/l1.err" &
live=$!
started "$tmp/l1.err"
"$bin" live replay --motion "$walk" --combo lw --to "127.0.0.1:$base" --duration 3 >/dev/null &
replay=$!
sleep 1.5
"$py" -c '
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.sendto(b"left;watch:1700000000 1.5 1e60 0 0 0 0 0 1", ("127.0.0.1", int(sys.argv[1])))' "$base"
wait $replay
wait $live
check "1e60: live exits 0" test $? -eq 0
check "1e60: counted as out_of_range" grep -q "out_of_range=1" "$tmp/l1.out"
check "1e60: the recording is complete" test -s "$tmp/rec1/motions/live.npz" -a -s "$tmp/rec1/imu/live.npz"
check "1e60: every tick recorded" grep -q "recorded 150 ticks" "$tmp/l1.out"

# 9. --record into a folder holding a recording: refused, nothing touched; --replace replaces it.
before=$(md5sum "$tmp/rec1/packets.tsv" "$tmp/rec1/motions/live.npz")
expect_exit "record: an earlier recording is refused" 1 "holds files (an earlier recording?)" \
  "$bin" live --bind 127.0.0.1 --ports "$base" --duration 1 --record "$tmp/rec1"
check "… and left as it was" test "$(md5sum "$tmp/rec1/packets.tsv" "$tmp/rec1/motions/live.npz")" = "$before"
"$bin" live --bind 127.0.0.1 --ports "$base" --duration 1 --no-refine --record "$tmp/rec1" --replace >/dev/null 2>&1
check "record: --replace replaces it" test "$(md5sum <"$tmp/rec1/packets.tsv")" != "$(echo "$before" | head -1 | cut -d' ' -f1)  -"
expect_exit "record: --replace alone" 2 "--replace" "$bin" live --bind 127.0.0.1 --ports "$base" --duration 1 --replace

# 6 and 8. A flood of tiny steps (20,000/s) and of garbage (20,000/s) with --record, and calibration
# commands (5,000/s): live keeps ticking, counts them, and packets.tsv stays small.
"$bin" live --bind 127.0.0.1 --ports "$base-$((base + 2))" --duration 5 --no-refine --record "$tmp/rec2" \
  >"$tmp/l2.out" 2>"$tmp/l2.err" &
live=$!
started "$tmp/l2.err"
send "$base" 3 20000 tiny &
send "$((base + 1))" 3 20000 garbage &
send "$((base + 2))" 3 5000 lying &
wait $live
check "floods: live exits 0" test $? -eq 0
check "floods: every tick ran" grep -q "^live: 125 ticks" "$tmp/l2.out"
check "floods: the tiny steps beyond a tick's share counted" grep -q "too_frequent=" "$tmp/l2.out"
check "floods: calibration repeats ignored" grep -q "calibration commands ignored (within 1 s)" "$tmp/l2.out"
check "floods: a calibration logged at most once a second" test "$(grep -c 'step 1 (lying flat)' "$tmp/l2.err")" -le 6
size=$(stat -c %s "$tmp/rec2/packets.tsv")
check "floods: packets.tsv stays small ($size bytes)" test "$size" -lt 3000000
check "floods: the bad datagrams not written are counted" grep -q "^# [0-9]* bad datagrams not written" "$tmp/rec2/packets.tsv"

# --allow: datagrams from other sources are counted and dropped.
"$bin" live --bind 127.0.0.1 --ports "$base" --duration 3 --no-refine --allow 10.0.0.0/8,fd00::/8 \
  >"$tmp/l3.out" 2>"$tmp/l3.err" &
live=$!
started "$tmp/l3.err"
"$bin" live replay --motion "$walk" --combo lw --to "127.0.0.1:$base" --duration 1 >/dev/null
wait $live
check "allow: others are not_allowed" grep -q "bad: not_allowed=10[01]$" "$tmp/l3.out"
check "allow: no pose from them" grep -q "^live: 75 ticks (.* late, 75 without devices)" "$tmp/l3.out"
"$bin" live --bind 127.0.0.1 --ports "$base" --duration 2 --no-refine --allow 127.0.0.0/8 >"$tmp/l4.out" 2>"$tmp/l4.err" &
live=$!
started "$tmp/l4.err"
"$bin" live replay --motion "$walk" --combo lw --to "127.0.0.1:$base" --duration 1 >/dev/null
wait $live
check "allow: the allowed source is taken" grep -q "bad: none" "$tmp/l4.out"
expect_exit "allow: a bad network" 2 "--allow" "$bin" live --ports "$base" --allow 10.0.0.1/8 --duration 1
expect_exit "allow: not an address" 2 "--allow" "$bin" live --ports "$base" --allow phone.local --duration 1

# 10. The view: 32 idle connections, then 32 /events clients reading 2 KB every 5 s; a real viewer still
# gets the page and its events.
"$bin" live --bind 127.0.0.1 --ports "$base" --duration 40 --no-refine --view "127.0.0.1:$((base + 9))" \
  >"$tmp/l5.out" 2>"$tmp/l5.err" &
live=$!
started "$tmp/l5.err"
"$bin" live replay --motion "$walk" --combo lw --to "127.0.0.1:$base" --duration 30 >/dev/null &
"$py" - "$((base + 9))" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: the view serves a viewer beside idle and slow clients"; }
import http.client, socket, sys, time
port = int(sys.argv[1])
def viewer():  # the page, then 5 events, as a browser would
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10); c.request("GET", "/"); r = c.getresponse()
    assert r.status == 200, r.status
    r.read()
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10); c.request("GET", "/events"); r = c.getresponse()
    assert r.status == 200, r.status
    got = 0
    while got < 5:
        if r.fp.readline().startswith(b"data: "): got += 1
    c.close()
idle = [socket.create_connection(("127.0.0.1", port)) for _ in range(32)]
time.sleep(0.5)
ok = 0
for _ in range(5):
    try:
        viewer(); ok += 1
    except Exception as e:
        print("idle:", e)
    time.sleep(0.3)
assert ok == 5, "with 32 idle connections: %d of 5" % ok
for s in idle: s.close()
slow = []
for _ in range(32):
    s = socket.create_connection(("127.0.0.1", port)); s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.sendall(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n"); slow.append(s)
start = time.time()
ok = tries = 0
last_read = 0
while time.time() < start + 22:
    if time.time() - last_read >= 5:  # 2 KB every 5 s each
        last_read = time.time()
        for s in slow:
            try:
                s.setblocking(False); s.recv(2048)
            except OSError: pass
    if time.time() > start + 10:  # once the slow readers have fallen behind
        tries += 1
        try:
            viewer(); ok += 1
        except Exception as e:
            print("slow:", e)
    time.sleep(1)
assert tries >= 5 and ok == tries, "with 32 slow readers: %d of %d" % (ok, tries)
PY
kill -INT $live 2>/dev/null
wait $live
check "view: live exits 0" test $? -eq 0

# 14. kill -9 while recording: packets.tsv holds whole lines only.
"$bin" live --bind 127.0.0.1 --ports "$base" --no-refine --record "$tmp/rec6" >/dev/null 2>"$tmp/l6.err" &
live=$!
started "$tmp/l6.err"
"$bin" live replay --motion "$walk" --combo lw_rp --to "127.0.0.1:$base" --duration 2 >/dev/null
kill -9 $live
wait $live 2>/dev/null
check "kill -9: packets.tsv was written" test "$(wc -l <"$tmp/rec6/packets.tsv")" -gt 100
check "kill -9: its last line is whole" test "$(tail -c 1 "$tmp/rec6/packets.tsv" | od -An -c | tr -d ' ')" = '\n'

# 13. Malformed ports are usage errors.
expect_exit "ports: 18001x" 2 "--ports" "$bin" live --ports 18001x,18003-18004zz --duration 1
expect_exit "ports: 80a1" 2 "--ports" "$bin" live --ports 80a1 --duration 1
expect_exit "ports: a trailing comma" 2 "--ports" "$bin" live --ports 18001, --duration 1
# 14. NaN and infinite numbers: usage errors, one rule.
expect_exit "live: --duration nan" 2 "--duration" "$bin" live --ports "$base" --duration nan
expect_exit "live: --delay-ms inf" 2 "--delay-ms" "$bin" live --ports "$base" --delay-ms inf

# 11. live replay: nothing sent is a failure; unbounded flags are usage errors.
expect_exit "replay: a broadcast address" 1 "no datagram could be sent" \
  "$bin" live replay --motion "$walk" --combo lw --to 255.255.255.255:9 --duration 0.2
for flag in "--delay-ms 1e9" "--jitter-ms 1e9" "--duration inf" "--duration 1e9" "--loss 1" "--rate nan"; do
  # shellcheck disable=SC2086
  expect_exit "replay: $flag" 2 "${flag%% *}" "$bin" live replay --motion "$walk" --combo lw --to "127.0.0.1:$base" $flag
done
finish
