#pragma once
// `mpirun -n R facetray build ...` (docs/cluster.md): one table built by R ranks with dynamic load balance. Rank 0
// hands out tiles of the grid, costliest first, to whichever rank asks, solves tiles itself meanwhile, collects
// the results, checkpoints and writes the table; the other ranks solve what they are given with their TBB threads.
// The checkpoint is the one-process build's, so either kind of run resumes the other's.
#include <functional>
#include <memory>
#include <string>

#include "builder/build.hpp"

namespace facetray {

// True when this facetray was built with MPI (CMake found Open MPI).
bool mpi_built();

// How many ranks a launcher (mpirun, mpiexec, srun) started, read from its environment before MPI_Init, so that a
// plain run never initialises MPI; 0 when not launched by one.
int launched_ranks();

// MPI_Init_thread (funnelled: only the thread that made the session calls MPI) .. MPI_Finalize.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_size() const { return local_size_; }  // ranks on this machine

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

// What each rank loads for itself (every rank reads the model and builds its own scene).
struct RankSetup {
  std::unique_ptr<Geometry> geometry;
  SolverSettings settings;
};

// Thrown on ranks other than 0 when the build fails there or elsewhere; rank 0 has reported it. `status` is the
// exit status (2 for bad input, 130 for a stop).
struct RankExit {
  int status = 2;
};

// Builds cfg (a whole table: cfg.shard must be inactive) over every rank. `setup` runs on every rank; an InputError
// there on any rank is thrown on rank 0 (naming the rank) and as RankExit elsewhere, collectively, so no rank is
// left waiting. cfg.threads 0 means the cores of this machine divided by its ranks. cfg.stop and cfg.progress are
// used on rank 0 only; the outcome is rank 0's (grid nodes of the whole run).
BuildOutcome build_table_mpi(const MpiSession& mpi, const std::function<RankSetup()>& setup, BuildConfig cfg);

}  // namespace facetray
