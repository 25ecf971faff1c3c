#!/usr/bin/env bash
# The Slurm job scripts (scripts/slurm/) on a real single-node cluster (issue 30): munge with a key made here,
# slurmctld and slurmd on loopback with a slurm.conf written in a temporary folder (Debian's slurm-wlm and
# munge; scripts/setup.sh installs them). Submits the report array (2 shards), the synth array, the eval array
# with its merge as a dependent job, and a 2-task training job; checks each against an unsharded run; stops
# every daemon it started (by its pid). Needs root (the daemons run as root here); without it or the packages
# it says so and exits 77 (ctest: skipped).
# Usage: slurm_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$(realpath "$1")
src=$(realpath "$2")
source "$(dirname "$0")/lib.sh"
for c in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v $c >/dev/null || { echo "SKIP: no $c (apt-get install slurm-wlm munge; scripts/setup.sh does)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: the test cluster's daemons need root"; exit 77; }

c=$tmp/cluster
mkdir -p "$c/state" "$c/spool" "$c/log" "$c/run"
stop_cluster() {  # the daemons this test started, by their pid files; then lib.sh's cleanup
  for p in "$c/run/slurmd.pid" "$c/run/slurmctld.pid" "$c/run/munged.pid"; do
    [ -s "$p" ] && kill "$(cat "$p")" 2>/dev/null
  done
  for _ in $(seq 50); do
    alive=0
    for p in "$c/run/slurmd.pid" "$c/run/slurmctld.pid" "$c/run/munged.pid"; do
      [ -s "$p" ] && kill -0 "$(cat "$p")" 2>/dev/null && alive=1
    done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  kill $(jobs -p) 2>/dev/null
  rm -rf "$tmp"
}
trap stop_cluster EXIT
head -c 1024 /dev/urandom >"$c/munge.key"
chmod 400 "$c/munge.key"
munged --key-file "$c/munge.key" --socket "$c/munge.sock" --pid-file "$c/run/munged.pid" --log-file "$c/log/munged.log" \
  --seed-file "$c/munge.seed" --force || { echo "FAIL: munged did not start"; exit 1; }
host=$(hostname -s)
port=$((16817 + ($$ % 1000) * 2))
cat >"$c/slurm.conf" <<CONF
ClusterName=imuposertest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$c/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$c/state
SlurmdSpoolDir=$c/spool
SlurmctldPidFile=$c/run/slurmctld.pid
SlurmdPidFile=$c/run/slurmd.pid
SlurmctldLogFile=$c/log/slurmctld.log
SlurmdLogFile=$c/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=4096 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$c/slurm.conf
slurmctld -i || { echo "FAIL: slurmctld did not start"; cat "$c/log/slurmctld.log"; exit 1; }
slurmd || { echo "FAIL: slurmd did not start"; cat "$c/log/slurmd.log"; exit 1; }
for _ in $(seq 150); do [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break; sleep 0.2; done
check "the test cluster's node is idle" test "$(sinfo -h -o %T 2>/dev/null)" = idle

# Inputs: five sample clips of three subjects.
mkdir -p "$tmp/motions/s1" "$tmp/motions/s2" "$tmp/motions/s3"
cp "$src/samples/mocap/walk.npz" "$src/samples/mocap/jog.npz" "$tmp/motions/s1/"
cp "$src/samples/mocap/kick.npz" "$tmp/motions/s2/"
cp "$src/samples/mocap/squat.npz" "$src/samples/mocap/reach.npz" "$tmp/motions/s3/"
echo '{"sequences": [{"motions": "motions"}], "combinations": ["lw", "lw_rp_h"], "size": "160x90"}' >"$tmp/spec.json"
export IMUPOSER=$bin
getent hosts "$host" >/dev/null || export IMUPOSER_MASTER_ADDR=127.0.0.1  # the node's name does not resolve here
cd "$tmp" || exit 1
sub() { sbatch --parsable --chdir="$tmp" "$@"; }

# The unsharded runs to compare with (while the cluster works, these take the same cores: run them first).
"$bin" report "$tmp/spec.json" --out "$tmp/report_one" >/dev/null 2>&1
"$bin" eval --motions "$tmp/motions" --combos lw,lw_rp_h --out "$tmp/eval_one.json" >/dev/null 2>&1
"$bin" synth --motions "$tmp/motions" --out "$tmp/synth_one" --shard-frames 100 --val-subjects s2 >/dev/null 2>&1
"$bin" train --data "$tmp/synth_one" --out "$tmp/train_one.npz" --hidden 16 --epochs 2 --batch-size 6 --threads 1 --dropout 0 >/dev/null 2>&1

report=$(sub --mem=500M --array=1-2 --cpus-per-task=1 -o "$tmp/report-%a.out" "$src/scripts/slurm/report_array.sh" "$tmp/spec.json" "$tmp/report_two")
synth=$(sub --mem=500M --array=1-2 --cpus-per-task=1 -o "$tmp/synth-%a.out" "$src/scripts/slurm/synth_array.sh" "$tmp/motions" "$tmp/synth_two" --shard-frames 100 --val-subjects s2)
evals=$(sub --mem=500M --array=1-2 --cpus-per-task=1 -o "$tmp/eval-%a.out" "$src/scripts/slurm/eval_array.sh" "$tmp/motions" "$tmp/eval_two.json" --combos lw,lw_rp_h)
merge=$(sub --mem=500M --dependency=afterok:$evals -o "$tmp/merge.out" "$src/scripts/slurm/eval_merge.sh" "$tmp/motions" "$tmp/eval_two.json" --combos lw,lw_rp_h)
train=$(sub --mem-per-cpu=250M --ntasks=2 --cpus-per-task=1 --dependency=afterok:$synth -o "$tmp/train.out" --export=ALL,IMUPOSER_MASTER_PORT=$((port + 2)) \
  "$src/scripts/slurm/train_ranks.sh" "$tmp/synth_two" "$tmp/train_two.npz" --hidden 16 --epochs 2 --batch-size 3 --dropout 0)
check "sbatch took the five jobs" test -n "$report" -a -n "$synth" -a -n "$evals" -a -n "$merge" -a -n "$train"
start=$(date +%s)
while [ -n "$(squeue -h -o %i 2>/dev/null)" ] && [ $(($(date +%s) - start)) -lt 200 ]; do sleep 1; done
check "every job ended within 200 s" test -z "$(squeue -h -o %i 2>/dev/null)"
for job in "$report" "$synth" "$evals" "$merge" "$train"; do
  states=$(scontrol show job "$job" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' ')
  check "job $job completed ($states)" test "$states" = "COMPLETED "
done
for f in results.json index.html figures/table.csv videos/s1_walk/lw.mp4 videos/s3_reach/lw_rp_h.mp4; do
  check "report array: $f as one run's" cmp -s "$tmp/report_one/$f" "$tmp/report_two/$f"
done
check "eval array + dependent merge: results.json as one run's" cmp -s "$tmp/eval_one.json" "$tmp/eval_two.json"
same=1
for f in $(cd "$tmp/synth_one" && ls); do cmp -s "$tmp/synth_one/$f" "$tmp/synth_two/$f" || same=0; done
check "synth array: every file as one run's" test $same -eq 1
/usr/bin/python3 - "$tmp" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: srun training (2 tasks x batch 3) = one rank x batch 6"; cat "$tmp/train.out"; }
import io, sys, zipfile
import numpy as np
t = sys.argv[1]
def load(p):
    z = zipfile.ZipFile(p)
    return {n: np.load(io.BytesIO(z.read(n))) for n in z.namelist() if n != "meta.npy"}
a, b = load(t + "/train_one.npz"), load(t + "/train_two.npz")
worst = max(float(np.abs(a[k] - b[k]).max()) for k in a)
assert worst < 1e-5, worst
PY
[ $fail -eq 0 ] || { for f in "$tmp"/*.out; do echo "== $f"; tail -5 "$f"; done; tail -20 "$c/log/slurmctld.log"; }
scancel $(squeue -h -o %i 2>/dev/null) 2>/dev/null
finish
