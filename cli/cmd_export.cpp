// `facetray export TABLE --format spad-srp|spad-drag|csv --out FILE [--sign positive|negative]`: a table file
// (.exr, .csv or .spo) to a GMAT/STK SPAD file or CSV (docs/spad-and-csv.md).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "tables/csv_io.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"
#include "tables/spad_io.hpp"

namespace facetray::cli {
namespace {

struct ExportOptions {
  std::string table, format, out, sign, spad_kind = "srp", spad_sign = "positive";
};

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// By extension: .csv, .spo (read as --spad-kind / --spad-sign), .exr; any other name must be an OpenEXR file.
TableData load_table(const ExportOptions& o) {
  const std::string ext = extension(o.table);
  if (ext == ".csv") return read_csv(o.table);
  if (ext == ".spo")
    return read_spad(o.table, spad_kind_from_string(o.spad_kind, "--spad-kind"),
                     spad_sign_from_string(o.spad_sign, "--spad-sign"));
  if (ext == ".exr" || is_exr_file(o.table)) return read_exr(o.table);
  std::error_code ec;
  if (!std::filesystem::exists(o.table, ec)) throw InputError(o.table + ": no such file");
  throw InputError(o.table + ": unknown table format; expected an .exr, .csv or .spo file");
}

void run_export(const ExportOptions& o) {
  if (o.format != "spad-srp" && o.format != "spad-drag" && o.format != "csv")
    throw InputError("--format: '" + o.format + "'; expected spad-srp, spad-drag or csv");
  const bool csv = o.format == "csv";
  if (csv && !o.sign.empty()) throw InputError("--sign: applies to the spad-srp and spad-drag formats only");
  const double sign = o.sign.empty() ? 1.0 : spad_sign_from_string(o.sign, "--sign");
  const TableData t = load_table(o);
  if (csv) {
    write_csv(t, o.out);
  } else {
    write_spad(t, o.out, o.format == "spad-srp" ? SpadKind::srp : SpadKind::drag, sign);
  }
  std::cout << "wrote " << o.out << ": " << o.format << ", " << t.grid.n_az() << " azimuths x " << t.grid.n_el()
            << " elevations = " << t.grid.size() << " directions";
  if (!csv) std::cout << ", sign " << (sign > 0 ? "positive (GMAT)" : "negative (STK)");
  std::cout << "\n";
}

const Command kExport("export", "Convert a table (.exr, .csv, .spo) to a GMAT/STK SPAD file or CSV", [](CLI::App& sub) {
  auto o = std::make_shared<ExportOptions>();
  sub.add_option("table", o->table, "Table file: OpenEXR (.exr), CSV (.csv) or SPAD (.spo)")->required();
  sub.add_option("--format", o->format, "spad-srp | spad-drag | csv")->required();
  sub.add_option("--out", o->out, "Output file (written atomically: temp file, then rename)")->required();
  sub.add_option("--sign", o->sign,
                 "SPAD sign: positive (GMAT, area vector along the force; default) | negative (alias stk)");
  sub.add_option("--spad-kind", o->spad_kind, "For a .spo TABLE: read it as srp (default) or drag");
  sub.add_option("--spad-sign", o->spad_sign, "For a .spo TABLE: its sign, positive (default) or negative");
  sub.callback([o] { run_export(*o); });
});

}  // namespace
}  // namespace facetray::cli
