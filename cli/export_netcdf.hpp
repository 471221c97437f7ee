#pragma once
// A table as a CF-1.8 NetCDF-4 file (docs/netcdf.md), for xarray and the other NetCDF readers. Built only with
// FACETRAY_WITH_NETCDF and libnetcdf found (cli/export_netcdf.cpp); otherwise cli/export_netcdf_none.cpp refuses.
#include <filesystem>
#include <string>

#include "tables/table_data.hpp"

namespace facetray::cli {

// True when this facetray was built with NetCDF support.
bool netcdf_available();

// Writes `table` atomically (a temp file in the same folder, nc_close, then rename; the temp file is removed on
// any error): dimensions az, el, xyz; one variable per channel or x/y/z channel triple, in the table's units per
// unit pressure; global attributes for the metadata. `history` is recorded in the `history` attribute.
// InputError naming the file on any failure, or when NetCDF support is not built in.
void write_netcdf(const TableData& table, const std::filesystem::path& path, const std::string& history);

}  // namespace facetray::cli
