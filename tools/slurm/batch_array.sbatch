#!/usr/bin/env bash
# One shard of an eyecatch batch, as a Slurm array task. eyecatch reads its slice from
# SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT; a rerun of the same task resumes where it stopped.
# Submitted by tools/slurm/submit, which sets EYECATCH_BIN, EYECATCH_SCENE, EYECATCH_TRIALS,
# EYECATCH_OUT (and optionally EYECATCH_ARGS: extra arguments, shell-quoted).
#SBATCH --job-name=eyecatch-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
eval "extra=(${EYECATCH_ARGS:-})"
exec "$EYECATCH_BIN" batch "$EYECATCH_SCENE" --trials "$EYECATCH_TRIALS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$EYECATCH_OUT/shard-$SLURM_ARRAY_TASK_ID" --quiet --no-plots "${extra[@]}"
