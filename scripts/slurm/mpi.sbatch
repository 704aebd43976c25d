#!/usr/bin/env bash
# One render across the nodes of a Slurm allocation with MPI: every process loads the scene and
# builds its BVH, the light mesh's bricks and the image's tiles are split between the processes,
# process 0 writes the image (README.md, section MPI; docs/distributed.md).
#
#   sbatch --nodes=4 --export=ALL,SCENE=scenes/paper/spheres_256_lights.json,ARGS="--method lmm" scripts/slurm/mpi.sbatch
#
# SCENE: the scene file; ARGS: further `lmm render` flags; OUT: the image (default
# out/mpi.exr). One process per node, each with all the node's cores (--threads).
#SBATCH --job-name=lmm-mpi
#SBATCH --ntasks-per-node=1
#SBATCH --exclusive
#SBATCH --time=01:00:00
set -euo pipefail
: "${SCENE:?set SCENE to the scene file}"
OUT=${OUT:-out/mpi.exr}
ARGS=${ARGS:-}
LMM=${LMM:-build/lmm}
threads=${SLURM_CPUS_ON_NODE:+--threads $SLURM_CPUS_ON_NODE}
mkdir -p "$(dirname "$OUT")"
# srun starts the processes under Slurm's PMI; `mpirun` works as well inside the allocation.
# shellcheck disable=SC2086  # ARGS is a list of flags
srun "$LMM" render "$SCENE" $ARGS $threads -o "$OUT"
