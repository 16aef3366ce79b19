#!/usr/bin/env bash
# Run a campaign as a Slurm job array, one shard per array task, then merge.
#
#   sbatch --array=0-7 scripts/slurm-campaign.sh campaigns/speed-delay.toml
#   # when the array is done (or chain it with --dependency=afterok:<jobid>):
#   target/release/imcpitch merge results/campaign-speed-delay/shard-*-of-8 \
#       --out results/campaign-speed-delay
#
# Each task runs shard k/N with k = SLURM_ARRAY_TASK_ID and N =
# SLURM_ARRAY_TASK_COUNT, on the cores Slurm gave it, with --resume: a
# preempted or requeued task continues where it stopped, no run lost or
# repeated. Progress lines (runs done, failed, rate, ETA) go to the task's
# slurm-*.out every 60 s. --no-fail: a task whose shard violates a
# requirement still succeeds, so that the afterok merge runs; the merge
# judges all runs and its exit status is the campaign's verdict. Build once
# beforehand on the shared file system:
#   cargo build --release
#SBATCH --job-name=imcpitch-campaign
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
spec="${1:?usage: sbatch --array=0-(N-1) scripts/slurm-campaign.sh SPEC.toml}"
k="${SLURM_ARRAY_TASK_ID:?not running inside a Slurm job array}"
n="${SLURM_ARRAY_TASK_COUNT:?not running inside a Slurm job array}"
cd "${SLURM_SUBMIT_DIR:-.}"
exec target/release/imcpitch campaign "$spec" \
    --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" --resume \
    --no-fail --progress-interval 60
