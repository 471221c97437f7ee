#!/usr/bin/env bash
# One facetray table over every rank of one Slurm allocation, with Open MPI's mpirun (docs/cluster.md).
#
#   sbatch [--nodes N] examples/cluster/slurm-mpi.sh MODEL STEP OUT.exr
#
# One rank per node, each with all of that node's cores as TBB threads; rank 0 also solves. A job that dies or
# runs out of time leaves OUT.exr.partial; submitting the same command again resumes it (--resume starts from
# scratch when there is no checkpoint), on any number of nodes.
#SBATCH --job-name=facetray-mpi
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=64
#SBATCH --time=12:00:00
#SBATCH --output=facetray-mpi-%j.log
set -euo pipefail
if [ $# -lt 3 ]; then sed -n '2,9p' "$0" >&2; exit 2; fi
facetray="${FACETRAY:-facetray}"
# mpirun reads the allocation from Slurm; --bind-to none lets each rank's threads use all the cores it was given.
exec mpirun -n "$SLURM_NTASKS" --map-by ppr:1:node --bind-to none \
  "$facetray" build "$1" --step "$2" --out "$3" --threads "$SLURM_CPUS_PER_TASK" --resume
