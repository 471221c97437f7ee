// Telling from the environment whether an MPI launcher started this process (built with or without MPI).
#include <cstdlib>

#include "builder/mpi_build.hpp"

namespace facetray {

int launched_ranks() {
  // Open MPI's mpirun, then PMI / PMIx launchers (Slurm's srun, MPICH's hydra).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 0;
}

}  // namespace facetray
