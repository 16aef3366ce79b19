#!/usr/bin/env bash
# Run a campaign as a Slurm job array, one shard per array task, then merge.
#
#   sbatch --array=0-7 scripts/slurm-campaign.sh campaigns/speed-delay.toml
#   # when the array is done (or chain it with --dependency=afterok:<jobid>):
#   target/release/imcpitch merge results/campaign-speed-delay/shard-*-of-8 \
#       --out results/campaign-speed-delay
#
# Each task runs shard k/N with k = SLURM_ARRAY_TASK_ID and N =
# SLURM_ARRAY_TASK_COUNT, on the CPUs Slurm gave it, with --resume: a
# preempted or requeued task continues where it stopped, no run lost or
# repeated. A second task on the same shard folder (a requeue while the old
# one still runs) is refused by the folder's lock and fails, rather than
# interleave rows. Progress lines (runs done, failed, rate, ETA) go to the
# task's slurm-*.out every 60 s. --no-fail: a task whose shard violates a
# requirement still succeeds, so that the afterok merge runs; the merge
# judges all runs and its exit status is the campaign's verdict. Build once
# beforehand on the shared file system:
#   cargo build --release
# (or point IMCPITCH_BIN at the binary).
#
# CPUs per task: the script asks for none, so each task gets Slurm's default
# (one CPU) and one thread. Ask for more on the command line, sized to your
# nodes, e.g. `sbatch --cpus-per-task=4 --array=0-7 ...`: a request larger
# than every node's CPU count can never be granted and the array pends
# forever (squeue shows Reason=Resources, or the submission is refused), as
# a fixed `#SBATCH --cpus-per-task=4` did on 2-core nodes.
#SBATCH --job-name=imcpitch-campaign
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
spec="${1:?usage: sbatch --array=0-(N-1) scripts/slurm-campaign.sh SPEC.toml}"
k="${SLURM_ARRAY_TASK_ID:?not running inside a Slurm job array}"
n="${SLURM_ARRAY_TASK_COUNT:?not running inside a Slurm job array}"
cd "${SLURM_SUBMIT_DIR:-.}"
bin="${IMCPITCH_BIN:-target/release/imcpitch}"
exec "$bin" campaign "$spec" \
    --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" --resume \
    --no-fail --progress-interval 60
