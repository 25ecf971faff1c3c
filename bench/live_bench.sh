#!/usr/bin/env bash
# The live mode's targets, measured end to end over loopback as a user runs it (issue 15):
#   packet in → pose out at H = 512 with refinement: median ≤ 30 ms, 99th percentile ≤ 45 ms, at 25 Hz;
#   minutes of replay at 5 % loss with 3 devices (lw_rp_h): no tick skipped, no memory growth, no crash.
# `imuposer live` measures the latency itself: each datagram's arrival is the kernel's receive stamp
# (SO_TIMESTAMPNS), each pose's departure the clock after its sendto; it reports both the age of the newest
# datagram in each pose and every datagram's wait for the pose it first appears in (the second includes the
# wait for the next 40 ms tick, ~20 ms on average at any model size). The baseline, in the same run: the
# shipped model (H = 128) over 60 s. The H = 512 network has the paper's shape with weights from one short
# training epoch (latency does not depend on the weights); it runs on two threads (`live --threads 2`), so
# the targets are for a machine whose two cores are otherwise idle, with fp16 recurrent weights
# (`live --fp16`; the long run the targets are checked on), and for comparison 2 minutes with float32 ones.
# Usage: bench/live_bench.sh [--minutes M (10)] [--build DIR (build)]   Exit: 0 targets met, 3 missed.
set -u
minutes=10
build=build
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) minutes=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "live_bench: unknown argument $1 (usage: bench/live_bench.sh [--minutes M] [--build DIR])" >&2; exit 2 ;;
  esac
done
bin=$build/bin/imuposer
[ -x "$bin" ] || { echo "live_bench: $bin: not built (cmake --build $build)" >&2; exit 1; }
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/imuposer-live-bench.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
base=$((24000 + ($$ % 500) * 10))

mkdir -p "$work/motions/a" "$work/motions/b"
cp "$src/samples/mocap/walk.npz" "$work/motions/a/"
cp "$src/samples/mocap/walk.npz" "$work/motions/b/"
"$bin" synth --motions "$work/motions" --val-subjects b --out "$work/shards" >/dev/null 2>&1 &&
  "$bin" train --data "$work/shards" --hidden 512 --epochs 1 --out "$work/h512.npz" >/dev/null 2>&1 ||
  { echo "live_bench: could not make the H = 512 model" >&2; exit 1; }

# run NAME SECONDS [live flags…]: a live instance fed by a replay for SECONDS; VmRSS sampled every 5 s.
run() {
  local name=$1 seconds=$2
  shift 2
  "$bin" live --bind 127.0.0.1 --ports "$base-$((base + 4))" --duration $((seconds + 4)) "$@" \
    >"$work/$name.out" 2>"$work/$name.err" &
  local live=$!
  for _ in $(seq 200); do grep -q "receiving on" "$work/$name.err" 2>/dev/null && break; sleep 0.1; done
  (while kill -0 $live 2>/dev/null; do
    awk -v t="$SECONDS" '/^VmRSS/ { print t "\t" $2 }' /proc/$live/status 2>/dev/null
    sleep 5
  done) >"$work/$name.rss" &
  "$bin" live replay --motion "$src/samples/mocap/walk.npz" --combo lw_rp_h --to "127.0.0.1:$base" --loss 0.05 \
    --jitter-ms 5 --duration "$seconds" --seed 1 >"$work/$name.replay" 2>&1
  wait $live
  echo $? >"$work/$name.rc"
}
echo "live_bench: the baseline (the shipped model, 60 s)…"
run baseline 60
fp32_s=$((minutes < 2 ? minutes * 60 : 120))
echo "live_bench: H = 512, refined, two threads, float32 weights, $fp32_s s…"
run h512_fp32 $fp32_s --model "$work/h512.npz" --threads 2
echo "live_bench: H = 512, refined, two threads, fp16 recurrent weights, $minutes min…"
run h512 $((minutes * 60)) --model "$work/h512.npz" --threads 2 --fp16

# The summary: latency per run, ticks, memory over the long run (first vs last minute, past the start-up).
python3 - "$work" "$minutes" <<'PY'
import re, sys
work, minutes = sys.argv[1], float(sys.argv[2])
def parse(name):
    out = open(f"{work}/{name}.out").read()
    r = {"rc": int(open(f"{work}/{name}.rc").read())}
    m = re.search(r"live: (\d+) ticks \((\d+) late", out)
    r["ticks"], r["late"] = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
    m = re.search(r"pose out: ([\d.]+) ms median, ([\d.]+) ms 99th percentile \(each pose.*?; ([\d.]+) ms median, "
                  r"([\d.]+) ms 99th", out)
    r["newest"], r["newest99"], r["every"], r["every99"] = map(float, m.groups()) if m else (float("nan"),) * 4
    m = re.search(r"a tick took ([\d.]+) ms median, ([\d.]+) ms 99th", out)
    r["tick"], r["tick99"] = map(float, m.groups()) if m else (float("nan"),) * 2
    r["replay"] = open(f"{work}/{name}.replay").read().strip()
    r["rss"] = [tuple(map(float, l.split())) for l in open(f"{work}/{name}.rss") if l.strip()]
    return r
b, h, f = parse("baseline"), parse("h512"), parse("h512_fp32")
for name, r in (("shipped model (baseline), 60 s", b), ("H = 512 refined, 2 threads, float32, up to 2 min", f),
                (f"H = 512 refined, 2 threads, --fp16, {minutes:g} min", h)):
    print(f"{name}: exit {r['rc']}, {r['ticks']} ticks ({r['late']} late); a tick computes in {r['tick']} ms median, "
          f"{r['tick99']} ms p99; packet in -> pose out {r['newest']} ms median, {r['newest99']} ms p99 (newest datagram), "
          f"{r['every']} ms median, {r['every99']} ms p99 (every datagram); {r['replay']}")
rss = h["rss"]
t0 = rss[0][0] if rss else 0
first = [kb for t, kb in rss if 60 <= t - t0 < 120]
last = [kb for t, kb in rss if t - t0 >= rss[-1][0] - t0 - 60] if rss else []
growth = (sum(last) / len(last) - sum(first) / len(first)) / 1024 if first and last else float("nan")
print(f"memory (VmRSS): {first[0] / 1024 if first else float('nan'):.1f} MiB in the second minute, "
      f"{last[-1] / 1024 if last else float('nan'):.1f} MiB at the end: growth {growth:+.2f} MiB")
want_ticks = int(round((minutes * 60 + 4) * 25))
checks = [
    ("median <= 30 ms (newest datagram)", h["newest"] <= 30),
    ("p99 <= 45 ms (newest datagram)", h["newest99"] <= 45),
    (f"every tick ran ({h['ticks']} of {want_ticks}, {h['late']} late)", h["ticks"] == want_ticks and h["rc"] == 0),
    ("no memory growth (< 2 MiB over the run)", growth < 2),
]
print(f"ratio H = 512 --fp16 / baseline: tick compute {h['tick'] / b['tick']:.2f}x, packet in -> pose out {h['newest'] / b['newest']:.2f}x")
print(f"ratio H = 512 --fp16 / float32: tick compute {h['tick'] / f['tick']:.2f}x, packet in -> pose out {h['newest'] / f['newest']:.2f}x")
for what, ok in checks:
    print(f"target {'met' if ok else 'MISSED'}: {what}")
sys.exit(0 if all(ok for _, ok in checks) else 3)
PY
