#pragma once
// GMAT / STK SPAD area files (.spo): reading, writing and the mapping between SPAD records and facetray tables.
// Every rule, sign and mapping, with the GMAT source lines behind it, is in docs/spad-and-csv.md.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tables/table_data.hpp"

namespace facetray {

// What the area vectors of a SPAD file stand for: GMAT's SPADSRPFile or SPADDragFile.
enum class SpadKind { srp, drag };

// A SPAD file's content as GMAT reads it. Records are in file order: azimuth-major, elevation fastest, both
// ascending, so record (i, j) = az -180 + i*az_step, el -90 + j*el_step is records[index(i, j)].
struct SpadRecords {
  Grid grid;
  std::vector<Eigen::Vector3d> area;              // Force(X,Y,Z) converted to m^2 (GMAT's unit conversions)
  std::vector<Eigen::Vector3d> torque;            // Torque(X,Y,Z) in m^3; empty when the file has no torque columns
  std::map<std::string, std::string> header;      // header "key : value" lines, trimmed (last one wins)
  std::optional<Eigen::Vector3d> center_of_mass;  // parsed "Center of Mass : (x, y, z)", if present and readable
  size_t index(int i, int j) const { return static_cast<size_t>(i) * grid.n_el() + j; }
};

// Parses a SPAD file with GMAT's rules; InputError "file:line: ..." at the first violation (wrong Analysis Type,
// bad Motion block, missing END / Record count, record-count mismatch, rows missing or out of order, non-numeric
// or non-finite fields, unsupported units, truncated file). Stricter than GMAT: rows must be exactly in grid order.
SpadRecords parse_spad(const std::filesystem::path& path);
// The same from the file's bytes; `name` only labels the messages.
SpadRecords parse_spad_text(std::string_view bytes, const std::filesystem::path& name);

// sign = +1: the record at u holds the area vector along the force (GMAT; the JWST file). sign = -1: the opposite
// (STK-style files such as SphericalModel.spo). Anything else is an InputError.
//
// SRP:  record(u) = sign * srp.force(u),   torque likewise (per unit P).
// Drag: record(u) = -sign * drag.force(-u), torque likewise (per unit q): GMAT looks drag up at u = -v_rel and
//       applies a = -(rho/2m)|v|^2 A. The drag mapping needs -u on the grid: an azimuth step that divides 180.
SpadRecords spad_records_from_table(const TableData& t, SpadKind kind, double sign);
// The inverse mapping: a table with every channel::required() channel; the ones the file cannot give (the other
// kind's force and torque, lit_area, torque when the file has none) are zero-filled and noted in metadata.
// reference_point = the file's Center of Mass (taken as metres) when present. `source` names the file.
TableData table_from_spad_records(const SpadRecords& r, SpadKind kind, double sign, const std::string& source);

// parse_spad + table_from_spad_records.
TableData read_spad(const std::filesystem::path& path, SpadKind kind = SpadKind::srp, double sign = 1.0);
// spad_records_from_table, then an atomic write (temp file + rename) in the JWST file's layout. The finished temp
// file must pass check_spad before it is renamed (a logic_error otherwise: a facetray bug, nothing is written).
// InputError if t lacks the kind's force/torque channels, has an invalid grid, or the file cannot be written.
void write_spad(const TableData& t, const std::filesystem::path& path, SpadKind kind, double sign = 1.0);

// "srp" | "drag"; "positive" | "gmat" -> +1, "negative" | "stk" -> -1. InputError naming `where` otherwise.
SpadKind spad_kind_from_string(const std::string& text, const std::string& where);
double spad_sign_from_string(const std::string& text, const std::string& where);

}  // namespace facetray
