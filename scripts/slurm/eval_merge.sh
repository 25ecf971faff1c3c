#!/bin/bash
# The merge of eval_array.sh's shards into results.json (`imuposer eval --merge`), as a job that runs once
# the array succeeded:
#   sbatch --dependency=afterok:$jid scripts/slurm/eval_merge.sh MOTIONS OUT.json [the array's eval flags]
#SBATCH --job-name=imuposer-eval-merge
#SBATCH --cpus-per-task=1       # reads the shards' records and aggregates: seconds
#SBATCH --mem=1G
#SBATCH --time=00:10:00
#SBATCH --output=imuposer-eval-merge-%j.out
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --dependency=afterok:JOB $0 MOTIONS OUT.json [eval flags]" >&2; exit 2; }
motions=$1 out=$2
shift 2
bin=${IMUPOSER:-${SLURM_SUBMIT_DIR:-.}/build/bin/imuposer}
exec "$bin" eval --motions "$motions" --out "$out" --merge "$@"
