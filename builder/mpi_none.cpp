// The MPI driver's stand-in when facetray is built without MPI: a session refuses to start, so that
// `mpirun -n 4 facetray build` never runs four copies of the whole build.

#include "builder/mpi_build.hpp"
#include "tables/input_error.hpp"

namespace facetray {

bool mpi_built() { return false; }

MpiSession::MpiSession() {
  throw InputError("build: this facetray was built without MPI (install libopenmpi-dev and rebuild), so each of "
                   "the ranks mpirun started would build the whole table; use --shard K/N instead");
}
MpiSession::~MpiSession() = default;

BuildOutcome build_table_mpi(const MpiSession&, const std::function<RankSetup()>&, BuildConfig) { return {}; }

}  // namespace facetray
