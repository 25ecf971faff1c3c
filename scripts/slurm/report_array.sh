#!/bin/bash
# A report split over a Slurm job array (issue 30): array task K of N renders items K, K+N, … of the report
# (`imuposer report --shard K/N`); the task that finishes last writes results.json, the figures and
# index.html, byte for byte an unsharded run's. Every task must see OUT (a shared file system).
#   sbatch --array=1-16 scripts/slurm/report_array.sh SPEC.json OUT [more report flags]
# Set IMUPOSER to the binary (default: build/bin/imuposer below the folder sbatch was run from).
#SBATCH --job-name=imuposer-report
#SBATCH --array=1-16            # N tasks; --array on the sbatch line overrides it (the script reads the count)
#SBATCH --cpus-per-task=2       # rendering (OSMesa) and encoding each take a core
#SBATCH --mem=4G                # one item at a time: the motion, its video's frames in flight
#SBATCH --time=04:00:00
#SBATCH --output=imuposer-report-%A_%a.out
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --array=1-N $0 SPEC.json OUT [report flags]" >&2; exit 2; }
spec=$1 out=$2
shift 2
bin=${IMUPOSER:-${SLURM_SUBMIT_DIR:-.}/build/bin/imuposer}
# K of N: the array task's id (arrays start at 1) of the array's task count, or of IMUPOSER_SHARDS when given —
# to run task 3 of 8 again: sbatch --array=3 --export=ALL,IMUPOSER_SHARDS=8 ...
k=${SLURM_ARRAY_TASK_ID:?not an array task (sbatch --array=1-N)}
n=${IMUPOSER_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}
[ "$k" -ge 1 ] || { echo "$0: array task ids start at 1 (--array=1-N), got $k" >&2; exit 2; }
exec "$bin" report "$spec" --out "$out" --shard "$k/$n" "$@"
