#!/usr/bin/env bash
# The live mode under attack (issue 28), measured end to end over loopback: a real replay (lw_rp_h at 100 Hz)
# into `imuposer live --record --view`, first alone (the baseline, in the same run), then beside
#   a flood of one watch's samples 1 µs apart (20,000 datagrams/s), a garbage flood (20,000/s),
#   "calibrate lying" 2,000/s, a 1e60 acceleration every second, and 32 /events clients reading 2 KB every 5 s.
# Target: the process alive (exit 0), every tick run, at most 5 % of ticks late (25 ticks/s held), and a viewer
# served; packet-in → pose-out within 2× the baseline's median.
# Usage: bench/live_hostile_bench.sh [--seconds S (20)] [--build DIR (build)]   Exit: 0 targets met, 3 missed.
set -u
seconds=20
build=build
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "live_hostile_bench: unknown argument $1 (usage: bench/live_hostile_bench.sh [--seconds S] [--build DIR])" >&2; exit 2 ;;
  esac
done
bin=$build/bin/imuposer
[ -x "$bin" ] || { echo "live_hostile_bench: $bin: not built (cmake --build $build)" >&2; exit 1; }
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/imuposer-live-hostile.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
base=$((26000 + ($$ % 400) * 10))
py=/usr/bin/python3

attack() {  # SECONDS: the floods and the slow viewers, bounded in time, loopback only
  "$py" - "$base" "$1" <<'PY' &
import socket, sys, time
base, seconds = int(sys.argv[1]), float(sys.argv[2])
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
slow = []
for _ in range(32):
    try:
        c = socket.create_connection(("127.0.0.1", base + 9)); c.sendall(b"GET /events HTTP/1.1\r\n\r\n"); slow.append(c)
    except OSError:
        pass
end, i, last_read, last_big = time.time() + seconds, 0, 0, 0
while time.time() < end:
    for _ in range(200):  # per 10 ms: 20,000/s of each flood
        s.sendto(b"left;watch:1700000000 %.6f 0.1 0.2 9.8 0 0 0 1" % (1000 + i * 1e-6), ("127.0.0.1", base + 1))
        s.sendto(b"right;phone:1 2 x%d" % i, ("127.0.0.1", base + 2))
        if i % 10 == 0: s.sendto(b"calibrate lying", ("127.0.0.1", base + 3))
        i += 1
    if time.time() - last_big > 1:
        last_big = time.time(); s.sendto(b"right;watch:1700000000 5 1e60 0 0 0 0 0 1", ("127.0.0.1", base + 4))
    if time.time() - last_read > 5:
        last_read = time.time()
        for c in slow:
            try: c.setblocking(False); c.recv(2048)
            except OSError: pass
    time.sleep(0.01)
PY
}

# run NAME ATTACK(0|1): live for $seconds beside a replay, and a viewer's check at the end.
run() {
  local name=$1
  rm -rf "$work/rec_$name"
  "$bin" live --bind 127.0.0.1 --ports "$base-$((base + 4))" --view "127.0.0.1:$((base + 9))" --duration "$seconds" \
    --record "$work/rec_$name" >"$work/$name.out" 2>"$work/$name.err" &
  local live=$!
  for _ in $(seq 200); do grep -q "receiving on" "$work/$name.err" 2>/dev/null && break; sleep 0.1; done
  "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_rp_h --to "127.0.0.1:$base" \
    --duration "$((seconds - 2))" >/dev/null &
  [ "$2" = 1 ] && attack "$((seconds - 2))"
  sleep "$((seconds - 4))"
  if "$py" -c '
import http.client, sys
c = http.client.HTTPConnection("127.0.0.1", int(sys.argv[1]), timeout=5); c.request("GET", "/"); r = c.getresponse()
sys.exit(0 if r.status == 200 else 1)' "$((base + 9))"; then
    echo "$name: a viewer was served" >>"$work/$name.view"
  fi
  wait $live
  echo $? >"$work/$name.rc"
  wait
}

run baseline 0
run hostile 1
echo "live_hostile_bench: $seconds s each, 2 cores, $(date -u +%F)"
for name in baseline hostile; do
  echo "-- $name (exit $(cat "$work/$name.rc"))"
  grep -E "^live: [0-9]+ ticks|a tick took|packet in|peak memory" "$work/$name.out" | sed 's/^/   /'
  printf '   packets.tsv %s bytes\n' "$(stat -c %s "$work/rec_$name/packets.tsv" 2>/dev/null || echo 0)"
done
ticks=$(sed -n 's/^live: \([0-9]*\) ticks.*/\1/p' "$work/hostile.out")
late=$(sed -n 's/^live: [0-9]* ticks (\([0-9]*\) late.*/\1/p' "$work/hostile.out")
base_ms=$(sed -n 's/.*packet in → pose out: \([0-9.]*\) ms median.*/\1/p' "$work/baseline.out")
host_ms=$(sed -n 's/.*packet in → pose out: \([0-9.]*\) ms median.*/\1/p' "$work/hostile.out")
met=1
[ "$(cat "$work/hostile.rc")" = 0 ] || { echo "MISSED: live exited $(cat "$work/hostile.rc") under attack"; met=0; }
[ "${ticks:-0}" -eq $((seconds * 25)) ] || { echo "MISSED: $ticks ticks, wanted $((seconds * 25))"; met=0; }
[ -n "$late" ] && [ $((late * 20)) -le "${ticks:-0}" ] || { echo "MISSED: $late of $ticks ticks late (> 5 %)"; met=0; }
[ -s "$work/hostile.view" ] || { echo "MISSED: no viewer served under attack"; met=0; }
if [ -n "$base_ms" ] && [ -n "$host_ms" ]; then
  ratio=$("$py" -c "print(round($host_ms / $base_ms, 2))")
  echo "packet in → pose out, median: $host_ms ms under attack, $base_ms ms alone (×$ratio)"
  "$py" -c "import sys; sys.exit(0 if $host_ms <= 2 * $base_ms else 1)" || { echo "MISSED: latency over 2× the baseline"; met=0; }
fi
[ $met = 1 ] && echo "targets met: alive, $ticks ticks, $late late, a viewer served" && exit 0
exit 3
