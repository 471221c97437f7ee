// `facetray export TABLE --format spad-srp|spad-drag|csv|basilisk-xml|netcdf --out FILE [--sign ...]
// [--solar-flux W_m2]`: a table file (.exr, .csv or .spo) to a GMAT/STK SPAD file, CSV (docs/spad-and-csv.md),
// Basilisk's radiationPressure lookup XML (docs/basilisk-xml.md) or CF NetCDF-4 (docs/netcdf.md).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/export_basilisk.hpp"
#include "cli/export_netcdf.hpp"
#include "environment/constants.hpp"
#include "facetray/version.hpp"
#include "tables/csv_io.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"
#include "tables/spad_io.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

struct ExportOptions {
  std::string table, format, out, sign, spad_kind = "srp", spad_sign = "positive";
  double solar_flux = env::kSolarFlux1AU;  // W/m^2 at 1 AU, basilisk-xml only
  bool solar_flux_given = false;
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
  const std::vector<std::string> formats{"spad-srp", "spad-drag", "csv", "basilisk-xml", "netcdf"};
  if (std::find(formats.begin(), formats.end(), o.format) == formats.end())
    throw InputError("--format: '" + o.format + "'; expected spad-srp, spad-drag, csv, basilisk-xml or netcdf");
  const bool spad = o.format == "spad-srp" || o.format == "spad-drag", basilisk = o.format == "basilisk-xml";
  if (!spad && !o.sign.empty()) throw InputError("--sign: applies to the spad-srp and spad-drag formats only");
  if (!basilisk && o.solar_flux_given) throw InputError("--solar-flux: applies to the basilisk-xml format only");
  const double sign = o.sign.empty() ? 1.0 : spad_sign_from_string(o.sign, "--sign");
  const double pressure = basilisk ? basilisk_pressure_1au(o.solar_flux) : 0.0;  // checked before any reading
  const TableData t = load_table(o);
  if (o.format == "csv") {
    write_csv(t, o.out);
  } else if (basilisk) {
    const auto meta_of = [&](const std::string& key) {
      const auto it = t.metadata.find(key);
      return it == t.metadata.end() ? std::string("(none)") : it->second;
    };
    write_basilisk_xml(o.out, basilisk_entries(t, pressure, o.table),
                       {{"generator", std::string("facetray ") + FACETRAY_VERSION + " export, format basilisk-xml"},
                        {"table", std::filesystem::path(o.table).filename().string()},
                        {"model_name", meta_of(meta::model_name)},
                        {"model_hash", meta_of(meta::model_hash)},
                        {"solar_flux_1au_W_m2", text::shortest(o.solar_flux)},
                        {"pressure_1au_Pa", text::shortest(pressure)},
                        {"torque_about_m", text::shortest(t.reference_point.x()) + " " +
                                               text::shortest(t.reference_point.y()) + " " +
                                               text::shortest(t.reference_point.z())},
                        {"units", "sHat_B unit vector toward the Sun (body frame); force_B N; torque_B N m; at 1 AU"}});
  } else if (o.format == "netcdf") {
    write_netcdf(t, o.out,
                 std::string("facetray ") + FACETRAY_VERSION + " export " +
                     std::filesystem::path(o.table).filename().string() + " --format netcdf");
  } else {
    write_spad(t, o.out, o.format == "spad-srp" ? SpadKind::srp : SpadKind::drag, sign);
  }
  std::cout << "wrote " << o.out << ": " << o.format << ", " << t.grid.n_az() << " azimuths x " << t.grid.n_el()
            << " elevations = " << t.grid.size() << " directions";
  if (spad) std::cout << ", sign " << (sign > 0 ? "positive (GMAT)" : "negative (STK)");
  if (basilisk) std::cout << ", at 1 AU with solar flux " << text::shortest(o.solar_flux) << " W/m^2";
  std::cout << "\n";
}

const Command kExport("export", "Convert a table (.exr, .csv, .spo) to SPAD, CSV, Basilisk XML or NetCDF",
                      [](CLI::App& sub) {
  auto o = std::make_shared<ExportOptions>();
  sub.add_option("table", o->table, "Table file: OpenEXR (.exr), CSV (.csv) or SPAD (.spo)")->required();
  sub.add_option("--format", o->format, "spad-srp | spad-drag | csv | basilisk-xml | netcdf")->required();
  sub.add_option("--out", o->out, "Output file (written atomically: temp file, then rename)")->required();
  sub.add_option("--sign", o->sign,
                 "SPAD sign: positive (GMAT, area vector along the force; default) | negative (alias stk)");
  sub.add_option("--spad-kind", o->spad_kind, "For a .spo TABLE: read it as srp (default) or drag");
  sub.add_option("--spad-sign", o->spad_sign, "For a .spo TABLE: its sign, positive (default) or negative");
  CLI::Option* flux = sub.add_option("--solar-flux", o->solar_flux,
                                     "Solar flux at 1 AU, W/m^2 (basilisk-xml: force = flux / c * table value)")
                          ->capture_default_str();
  sub.callback([o, flux] {
    o->solar_flux_given = flux->count() > 0;
    run_export(*o);
  });
});

}  // namespace
}  // namespace facetray::cli
