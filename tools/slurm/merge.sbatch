#!/usr/bin/env bash
# Joins the shards of an eyecatch batch once every array task succeeded (submitted with
# --dependency=afterok:<array job> by tools/slurm/submit).
#SBATCH --job-name=eyecatch-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%j.out
set -euo pipefail
shopt -s nullglob
shards=("$EYECATCH_OUT"/shard-*)
"$EYECATCH_BIN" merge "${shards[@]}" --out "$EYECATCH_OUT/merged"
exec "$EYECATCH_BIN" verify "$EYECATCH_OUT/merged"
