#pragma once
// The OpenEXR table file (docs/table-format.md): a lat-long image, one pixel per direction, one FLOAT channel
// per table channel, typed "facetray:" header attributes.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tables/table_data.hpp"

namespace facetray {

// The format version this facetray writes and the only one it reads.
inline constexpr int kTableFormatVersion = 1;

// Writes t atomically (a temp file in the same folder, then rename), ZIP-compressed, deterministic bytes (no
// timestamps; the same TableData always gives the same file). Throws InputError if t fails TableData::check or the
// file cannot be written.
void write_exr(const TableData& t, const std::filesystem::path& path);

// Reads and validates a table file; InputError naming the file on any problem (not EXR, truncated, corrupted,
// wrong format_version, grid inconsistent with the data window, missing required or non-FLOAT channels).
// Channels come back in EXR order (sorted by name).
TableData read_exr(const std::filesystem::path& path);
// The same from the file's bytes; `name` labels the messages.
TableData read_exr_bytes(const std::string& bytes, const std::string& name);

// True when the file starts with the OpenEXR magic number 76 2f 31 01 (no other check; false if unreadable).
bool is_exr_file(const std::filesystem::path& path);

// Every header attribute as (name, printable value), sorted by name, for `facetray info`. InputError as read_exr.
std::vector<std::pair<std::string, std::string>> read_exr_attributes(const std::filesystem::path& path);

}  // namespace facetray
