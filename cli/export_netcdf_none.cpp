// Built when NetCDF is off or not found (CMake option FACETRAY_WITH_NETCDF): `export --format netcdf` is refused.
#include "cli/export_netcdf.hpp"
#include "tables/input_error.hpp"

namespace facetray::cli {

bool netcdf_available() { return false; }

void write_netcdf(const TableData&, const std::filesystem::path& path, const std::string&) {
  throw InputError(path.string() +
                   ": --format netcdf: this facetray was built without NetCDF (install libnetcdf-dev and "
                   "reconfigure with -DFACETRAY_WITH_NETCDF=ON)");
}

}  // namespace facetray::cli
