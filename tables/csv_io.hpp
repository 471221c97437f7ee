#pragma once
// The CSV form of a table (docs/spad-and-csv.md): one row per grid direction, a '#' header with the grid,
// reference point, units, conventions and metadata; every float printed so that it reads back bit-exactly.
#include <filesystem>
#include <string_view>

#include "tables/table_data.hpp"

namespace facetray {

// Columns az_deg, el_deg, dir_x, dir_y, dir_z, then every channel in TableData order. Rows elevation-major (el
// ascending from -90), azimuth fastest (ascending from -180): the TableData / EXR scanline order. Atomic write
// (temp file + rename). InputError on an invalid grid, a values size mismatch, a channel name holding ',' or
// whitespace, or an unwritable file.
void write_csv(const TableData& t, const std::filesystem::path& path);

// Reads what write_csv writes. InputError "file:line: ..." on a missing or bad header key, a wrong column title,
// a row with the wrong field count, a non-numeric field, a row off its grid node, or a wrong row count.
TableData read_csv(const std::filesystem::path& path);
// The same from the file's bytes; `path` only labels the messages.
TableData read_csv_text(std::string_view bytes, const std::filesystem::path& path);

}  // namespace facetray
