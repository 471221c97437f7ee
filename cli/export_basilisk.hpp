#pragma once
// Basilisk's radiationPressure lookup-table XML (docs/basilisk-xml.md): body-frame Sun directions with the SRP
// force [N] and torque [N m] at 1 AU, as Basilisk's SRPLookupTableHandler.parseAndLoadXML reads them.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tables/table_data.hpp"

namespace facetray::cli {

// One lookup entry: sHat_B (unit vector toward the Sun, body frame), force_B [N] and torque_B [N m] at 1 AU.
struct BasiliskEntry {
  Eigen::Vector3d s_hat = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

// Radiation pressure at 1 AU [Pa] = solar_flux / c. InputError naming --solar-flux unless it is finite and > 0.
double basilisk_pressure_1au(double solar_flux);

// Every node of the table in TableData order (el -90 row first, azimuth fastest), sHat_B = Grid::direction and
// force/torque = pressure * srp.force/srp.torque. InputError naming `source` for a table without SRP values (a
// SPAD drag import, whose srp channels are zero-filled) or with a non-finite SRP value.
std::vector<BasiliskEntry> basilisk_entries(const TableData& table, double pressure, const std::string& source);

// Writes the entries atomically (temp file beside `path`, then rename) in cube_lookup.xml's element layout;
// `notes` (key, value) go into one XML comment before the root element, which Basilisk's parser skips.
// Numbers are the shortest text that reads back to the same double. InputError on a non-finite value or when
// the folder is not writable.
void write_basilisk_xml(const std::filesystem::path& path, const std::vector<BasiliskEntry>& entries,
                        const std::vector<std::pair<std::string, std::string>>& notes);

}  // namespace facetray::cli
