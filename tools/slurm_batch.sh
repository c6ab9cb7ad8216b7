#!/bin/bash
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
# apfsim batch as a Slurm job array: array task K of N runs shard K/N of the
# batch into $OUT/shard-K. Submit it from the apfsim checkout:
#   sbatch tools/slurm_batch.sh
# and when every task is done:
#   build/apfsim merge runs/batch/shard-* --out runs/batch
# The environment picks the batch (sbatch exports it): APFSIM (the binary),
# SCENARIOS, METHODS, SEEDS, OUT. tools/slurm_test.sh submits this very file.
set -euo pipefail
APFSIM="${APFSIM:-build/apfsim}"
SCENARIOS="${SCENARIOS:-scenarios/random_forest.yaml scenarios/random_walls.yaml}"
METHODS="${METHODS:-modified,conventional,khatib}"
SEEDS="${SEEDS:-1-200}"
OUT="${OUT:-runs/batch}"
# shellcheck disable=SC2086  # SCENARIOS is a list of files
"$APFSIM" batch $SCENARIOS --methods "$METHODS" --seeds "$SEEDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --quiet --out "$OUT/shard-$SLURM_ARRAY_TASK_ID"
