// `facetray info TABLE [--json]`: grid, reference point, metadata, channels and their value ranges.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

#include "cli/command.hpp"
#include "cli/json_out.hpp"
#include "tables/exr_io.hpp"
#include "tables/table.hpp"

namespace facetray::cli {
namespace {

struct Range {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  size_t non_finite = 0;
};

// Finite minimum and maximum of one plane; NaN / inf values are counted, not ranged.
Range range_of(const float* p, size_t n) {
  Range r;
  bool any = false;
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(p[k])) {
      ++r.non_finite;
      continue;
    }
    if (!any || p[k] < r.min) r.min = p[k];
    if (!any || p[k] > r.max) r.max = p[k];
    any = true;
  }
  return r;
}

void run_info(const std::string& path, bool json) {
  const bool exr = is_exr_file(path);
  const Table table = Table::load(path);
  const TableData& d = table.data();
  const std::vector<std::pair<std::string, std::string>> attributes =
      exr ? read_exr_attributes(path) : std::vector<std::pair<std::string, std::string>>{};

  if (json) {
    nlohmann::json channels = nlohmann::json::array();
    for (const auto& c : d.channels) {
      const Range r = range_of(d.find(c), d.grid.size());
      channels.push_back({{"name", c}, {"min", r.min}, {"max", r.max}, {"non_finite", r.non_finite}});
    }
    nlohmann::json attrs = nlohmann::json::object();
    for (const auto& [k, v] : attributes) attrs[k] = v;
    const nlohmann::json out = {
        {"file", path},
        {"format", exr ? "openexr" : "csv"},
        {"format_version", exr ? nlohmann::json(kTableFormatVersion) : nlohmann::json()},
        {"written_by", d.written_by},
        {"grid",
         {{"az_step_deg", d.grid.az_step_deg},
          {"el_step_deg", d.grid.el_step_deg},
          {"n_az", d.grid.n_az()},
          {"n_el", d.grid.n_el()},
          {"directions", d.grid.size()}}},
        {"reference_point", vec_json(d.reference_point)},
        {"metadata", d.metadata},
        {"basis_materials", table.basis_materials()},
        {"has_errors", table.has_errors()},
        {"channels", channels},
        {"attributes", attrs}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "table      " << path << " (" << (exr ? "OpenEXR, format version " + std::to_string(kTableFormatVersion) : std::string("CSV"))
            << (d.written_by.empty() ? "" : ", written by facetray " + d.written_by) << ")\n"
            << "grid       az step " << d.grid.az_step_deg << " deg x el step " << d.grid.el_step_deg << " deg: "
            << d.grid.n_az() << " azimuths x " << d.grid.n_el() << " elevations = " << d.grid.size()
            << " directions\n"
            << std::setprecision(9) << "reference  (" << d.reference_point.x() << ", " << d.reference_point.y()
            << ", " << d.reference_point.z() << ") m (torques are about this point)\n";
  if (table.has_basis()) {
    std::cout << "basis      ";
    for (const auto& m : table.basis_materials()) std::cout << m << " ";
    std::cout << "\n";
  }
  std::cout << "metadata   " << d.metadata.size() << " entries\n";
  for (const auto& [k, v] : d.metadata) std::cout << "  " << k << ": " << v << "\n";
  std::cout << "channels   " << d.channels.size() << " (name, min, max)\n";
  for (const auto& c : d.channels) {
    const Range r = range_of(d.find(c), d.grid.size());
    std::cout << "  " << std::left << std::setw(36) << c << std::right << std::setprecision(6) << std::setw(14)
              << r.min << " " << std::setw(14) << r.max;
    if (r.non_finite) std::cout << "  (" << r.non_finite << " non-finite)";
    std::cout << "\n";
  }
}

const Command kInfo("info", "Describe a table file: grid, metadata, channels and value ranges", [](CLI::App& sub) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub.add_option("table", *path, "Table file (OpenEXR or CSV)")->required();
  sub.add_flag("--json", *json, "Print JSON");
  sub.callback([path, json] { run_info(*path, *json); });
});

}  // namespace
}  // namespace facetray::cli
