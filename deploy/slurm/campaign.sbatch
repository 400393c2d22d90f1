#!/bin/bash
#SBATCH --job-name=rlv-campaign
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.out
#
# One shard of an rlv-sim campaign per task of a Slurm job array.
#
# Each task runs
#   "$RLV_SIM" campaign "$CAMPAIGN" --out "$OUT" --shard slurm --jobs "$SLURM_CPUS_PER_TASK" [--runs "$RUNS"]
# and `--shard slurm` makes rlv-sim read SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (or
# SLURM_ARRAY_TASK_MIN/MAX) itself: task i of n computes its share of the runs into
# "$OUT/shard-<i>/". `rlv-sim campaign merge "$OUT"` (merge.sbatch) joins the shards into the
# tables of one campaign, byte for byte the same as an unsharded run.
#
# Environment (pass with --export=ALL,CAMPAIGN=...,OUT=...):
#   CAMPAIGN  the campaign file (required)
#   OUT       the output folder, shared by every task (required)
#   RLV_SIM   the rlv-sim binary (default: rlv-sim on PATH)
#   RUNS      only the first RUNS runs of the campaign (default: all planned runs)
#
# There is no --array line here: the array is given when submitting, e.g.
#   sbatch --array=0-99 --export=ALL,CAMPAIGN=$PWD/c.ron,OUT=$PWD/out deploy/slurm/campaign.sbatch
# splits the campaign into 100 shards. A `%` suffix throttles the array:
#   --array=0-99%10   at most 10 of the 100 tasks run at the same time
# (change it later with `scontrol update JobId=<id> ArrayTaskThrottle=<n>`).
# deploy/slurm/submit does both submissions (the array and the dependent merge).
#
# More threads per shard: --cpus-per-task=N at submission (rlv-sim gets --jobs N).
# Site options (--partition, --account, --time, --mem) go on the sbatch command line or in
# SBATCH_OPTIONS for deploy/slurm/submit. Log files are written to the submission's working
# directory as <job name>-<array job id>_<task id>.out.
set -euo pipefail

RLV_SIM=${RLV_SIM:-rlv-sim}

if [[ -z "${CAMPAIGN:-}" ]]; then
    echo "campaign.sbatch: CAMPAIGN is not set: submit with --export=ALL,CAMPAIGN=/path/to/campaign.ron,OUT=/path/to/out" >&2
    exit 2
fi
if [[ -z "${OUT:-}" ]]; then
    echo "campaign.sbatch: OUT is not set: submit with --export=ALL,CAMPAIGN=/path/to/campaign.ron,OUT=/path/to/out" >&2
    exit 2
fi
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
    echo "campaign.sbatch: not a task of a job array: submit with --array=0-<shards-1> (or use deploy/slurm/submit)" >&2
    exit 2
fi
if ! command -v "$RLV_SIM" >/dev/null 2>&1; then
    echo "campaign.sbatch: rlv-sim not found as '$RLV_SIM': set RLV_SIM to the binary's path or put rlv-sim on PATH" >&2
    exit 2
fi

echo "campaign.sbatch: job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID} (task count ${SLURM_ARRAY_TASK_COUNT:-?}) on $(hostname): $CAMPAIGN -> $OUT" >&2

# exec: a scancel's SIGTERM goes straight to rlv-sim, which writes the runs done so far.
exec "$RLV_SIM" campaign "$CAMPAIGN" --out "$OUT" --shard slurm --jobs "${SLURM_CPUS_PER_TASK:-1}" ${RUNS:+--runs "$RUNS"}
