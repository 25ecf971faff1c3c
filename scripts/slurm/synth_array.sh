#!/bin/bash
# Training data made over a Slurm job array (issue 30): task K of N synthesizes clips K, K+N, … into
# OUT/.synth-parts (`imuposer synth --shard K/N`); the task that finishes last packs them into the shards and
# manifest.json, byte for byte an unsharded run's. Pass every task the same flags.
#   sbatch --array=1-32 scripts/slurm/synth_array.sh MOTIONS OUT [more synth flags, e.g. --val-subjects s9]
#SBATCH --job-name=imuposer-synth
#SBATCH --array=1-32
#SBATCH --cpus-per-task=1       # synthesis is single-threaded
#SBATCH --mem=2G                # one clip at a time (a long AMASS clip and its IMUs)
#SBATCH --time=02:00:00
#SBATCH --output=imuposer-synth-%A_%a.out
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --array=1-N $0 MOTIONS OUT [synth flags]" >&2; exit 2; }
motions=$1 out=$2
shift 2
bin=${IMUPOSER:-${SLURM_SUBMIT_DIR:-.}/build/bin/imuposer}
# K of N: the array task's id (arrays start at 1) of the array's task count, or of IMUPOSER_SHARDS when given —
# to run task 3 of 8 again: sbatch --array=3 --export=ALL,IMUPOSER_SHARDS=8 ...
k=${SLURM_ARRAY_TASK_ID:?not an array task (sbatch --array=1-N)}
n=${IMUPOSER_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}
[ "$k" -ge 1 ] || { echo "$0: array task ids start at 1 (--array=1-N), got $k" >&2; exit 2; }
exec "$bin" synth --motions "$motions" --out "$out" --shard "$k/$n" "$@"
