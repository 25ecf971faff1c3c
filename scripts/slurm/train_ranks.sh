#!/bin/bash
# Data-parallel training as one Slurm job of N tasks (issue 30): `srun` starts a rank per task; each reads
# its rank, the rank count and the master (the job's first node) from Slurm's environment (SLURM_PROCID,
# SLURM_NTASKS, SLURM_JOB_NODELIST, or IMUPOSER_MASTER_ADDR; port IMUPOSER_MASTER_PORT or 29500 + job id
# mod 1000) and they train
# through PyTorch's c10d with Gloo. --batch-size is per rank: N ranks with batch B train as one with N × B.
# Rank 0 writes OUT and OUT.ckpt/ (on a shared file system for --resume).
#   sbatch --ntasks=4 scripts/slurm/train_ranks.sh DATA OUT.npz [train flags, e.g. --batch-size 64 --epochs 100]
#SBATCH --job-name=imuposer-train
#SBATCH --ntasks=4              # ranks (processes); spread over nodes with --nodes
#SBATCH --cpus-per-task=2       # libtorch's threads per rank (--threads, unless given)
#SBATCH --mem-per-cpu=4G        # every rank holds the training shards in memory
#SBATCH --time=12:00:00
#SBATCH --output=imuposer-train-%j.out
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --ntasks=N $0 DATA OUT.npz [train flags]" >&2; exit 2; }
data=$1 out=$2
shift 2
bin=${IMUPOSER:-${SLURM_SUBMIT_DIR:-.}/build/bin/imuposer}
threads=(--threads "${SLURM_CPUS_PER_TASK:-1}")  # libtorch's threads: the task's CPUs, unless given
for a in "$@"; do [ "$a" = --threads ] && threads=(); done
exec srun --kill-on-bad-exit=1 "$bin" train --data "$data" --out "$out" "${threads[@]}" "$@"
