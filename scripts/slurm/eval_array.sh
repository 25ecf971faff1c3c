#!/bin/bash
# An evaluation over a Slurm job array (issue 30): task K of N scores motions K, K+N, … into OUT.parts
# (`imuposer eval --shard K/N`); submit eval_merge.sh after it with --dependency=afterok so that results.json
# is written once every task succeeded (the last task also writes it; the merge then writes the same bytes
# and fails, naming the shard, if one is missing):
#   jid=$(sbatch --parsable --array=1-8 scripts/slurm/eval_array.sh MOTIONS OUT.json [eval flags])
#   sbatch --dependency=afterok:$jid scripts/slurm/eval_merge.sh MOTIONS OUT.json [the same eval flags]
#SBATCH --job-name=imuposer-eval
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2       # libtorch's threads for the network
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=imuposer-eval-%A_%a.out
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --array=1-N $0 MOTIONS OUT.json [eval flags]" >&2; exit 2; }
motions=$1 out=$2
shift 2
bin=${IMUPOSER:-${SLURM_SUBMIT_DIR:-.}/build/bin/imuposer}
# K of N: the array task's id (arrays start at 1) of the array's task count, or of IMUPOSER_SHARDS when given —
# to run task 3 of 8 again: sbatch --array=3 --export=ALL,IMUPOSER_SHARDS=8 ...
k=${SLURM_ARRAY_TASK_ID:?not an array task (sbatch --array=1-N)}
n=${IMUPOSER_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}
[ "$k" -ge 1 ] || { echo "$0: array task ids start at 1 (--array=1-N), got $k" >&2; exit 2; }
exec "$bin" eval --motions "$motions" --out "$out" --shard "$k/$n" "$@"
