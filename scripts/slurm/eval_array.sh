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
exec "$bin" eval --motions "$motions" --out "$out" --shard "${SLURM_ARRAY_TASK_ID:?not an array task}/${SLURM_ARRAY_TASK_COUNT:?}" "$@"
