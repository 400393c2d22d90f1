#!/bin/bash
#SBATCH --job-name=rlv-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%j.out
#
# Joins the shards that campaign.sbatch wrote into "$OUT/shard-<i>/" into the campaign's
# tables in "$OUT" (runs.parquet, runs.csv, series.parquet, manifest.json):
#   "$RLV_SIM" campaign merge "$OUT"
# When shards are missing it exits non-zero and prints the missing runs; then
# `rlv-sim campaign resume "$OUT"` computes them and a new merge completes.
#
# Submit it after the array with --dependency=afterok:<array job id> (deploy/slurm/submit
# does), so that it runs only when every task succeeded.
#
# Environment (pass with --export=ALL,OUT=...):
#   OUT       the campaign's output folder (required)
#   RLV_SIM   the rlv-sim binary (default: rlv-sim on PATH)
set -euo pipefail

RLV_SIM=${RLV_SIM:-rlv-sim}

if [[ -z "${OUT:-}" ]]; then
    echo "merge.sbatch: OUT is not set: submit with --export=ALL,OUT=/path/to/out" >&2
    exit 2
fi
if ! command -v "$RLV_SIM" >/dev/null 2>&1; then
    echo "merge.sbatch: rlv-sim not found as '$RLV_SIM': set RLV_SIM to the binary's path or put rlv-sim on PATH" >&2
    exit 2
fi

echo "merge.sbatch: job ${SLURM_JOB_ID:-?} on $(hostname): merging $OUT" >&2
exec "$RLV_SIM" campaign merge "$OUT"
