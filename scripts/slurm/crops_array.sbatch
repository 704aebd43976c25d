#!/usr/bin/env bash
# A render farm without MPI: a Slurm job array renders one crop of the image per task
# (`lmm render --crop`), and a job that waits for the whole array merges them (`lmm merge`,
# which checks that the parts tile the image exactly and come from the same scene and flags).
#
#   sbatch --export=ALL,SCENE=scenes/paper/spheres_256_lights.json,TILES=4 scripts/slurm/crops_array.sbatch
#
# SCENE: the scene file; TILES: the image is cut into TILES x TILES crops (the array has
# TILES^2 tasks); ARGS: further `lmm render` flags, the same for every task (e.g. "--method lmm
# --res 3840x2160"); OUT: the folder for the parts and the whole image (default out/farm).
# Submitting this script submits the array and the merge; each task then runs the script again
# with SLURM_ARRAY_TASK_ID set.
#SBATCH --job-name=lmm-crops
#SBATCH --cpus-per-task=16
#SBATCH --time=01:00:00
set -euo pipefail
: "${SCENE:?set SCENE to the scene file}"
TILES=${TILES:-4}
OUT=${OUT:-out/farm}
ARGS=${ARGS:-}
LMM=${LMM:-build/lmm}

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # The submitting call: the array, then the merge that runs once every task succeeded.
  mkdir -p "$OUT"
  array=$(sbatch --parsable --array=0-$((TILES * TILES - 1)) --export=ALL "$0")
  sbatch --dependency=afterok:"$array" --job-name=lmm-merge --cpus-per-task=1 --export=ALL \
    --wrap="$LMM merge $OUT/part_*.exr -o $OUT/whole.exr"
  exit 0
fi

# One task: crop (i, j) of the TILES x TILES grid, as fractions of the image.
i=$((SLURM_ARRAY_TASK_ID % TILES))
j=$((SLURM_ARRAY_TASK_ID / TILES))
crop=$(awk -v i="$i" -v j="$j" -v n="$TILES" \
  'BEGIN { printf "%.17g,%.17g,%.17g,%.17g", i / n, (i + 1) / n, j / n, (j + 1) / n }')
# shellcheck disable=SC2086  # ARGS is a list of flags
threads=${SLURM_CPUS_PER_TASK:+--threads $SLURM_CPUS_PER_TASK}
# shellcheck disable=SC2086
"$LMM" render "$SCENE" $ARGS $threads --crop "$crop" --no-preview -q \
  -o "$OUT/part_${SLURM_ARRAY_TASK_ID}.exr"
