#!/bin/bash
# A sweep over a Slurm job array: one shard per array task, all writing into one dataset
# directory on shared storage. aeolian takes the shard from the environment:
# K = SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN, N = SLURM_ARRAY_TASK_COUNT (so the array must
# be one contiguous range). Each run is single-threaded; --jobs uses the task's CPUs.
#
#   sbatch sweeps/slurm/array.sbatch                              # sweeps/overnight.toml, 16 tasks
#   SWEEP=sweeps/placement.toml OUT=/shared/results/placement sbatch --array=0-3 sweeps/slurm/array.sbatch
#
# Resubmitting the same array after a timeout, a preemption or a node failure resumes: each task
# skips the runs already stored. A task exits 1 when some of its runs diverged or were invalid
# (they are rows with their status and error; look at them, not at Slurm's FAILED alone).
#SBATCH --job-name=aeolian-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=16
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
#SBATCH --output=aeolian-%A_%a.log
#SBATCH --requeue
set -euo pipefail

SWEEP=${SWEEP:-sweeps/overnight.toml}
OUT=${OUT:-results/overnight}          # on storage every node sees
AEOLIAN=${AEOLIAN:-target/release/aeolian}

srun "$AEOLIAN" sweep "$SWEEP" --out "$OUT" --jobs "${SLURM_CPUS_PER_TASK:-1}"
