// Basilisk radiationPressure lookup XML writer (cli/export_basilisk.hpp, docs/basilisk-xml.md).
#include "cli/export_basilisk.hpp"

#include <cmath>
#include <ostream>

#include "environment/sun.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

// Printable ASCII only and no "--" (which XML forbids inside a comment), so any note keeps the file well-formed.
std::string comment_text(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    const char ch = (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    if (ch == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += ch;
  }
  if (!out.empty() && out.back() == '-') out += ' ';  // "-->" must not be formed by the closing delimiter
  return out;
}

void write_group(std::ostream& out, const char* group, const char* element, const std::vector<BasiliskEntry>& entries,
                 Eigen::Vector3d BasiliskEntry::*member) {
  out << "   <" << group << ">\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    const Eigen::Vector3d& v = entries[i].*member;
    out << "      <" << element << " index=\"" << i << "\">\n";
    for (int a = 0; a < 3; ++a)
      out << "         <value_" << a + 1 << ">" << text::shortest(v[a]) << "</value_" << a + 1 << ">\n";
    out << "      </" << element << ">\n";
  }
  out << "   </" << group << ">\n";
}

}  // namespace

double basilisk_pressure_1au(double solar_flux) {
  if (!std::isfinite(solar_flux) || !(solar_flux > 0.0))
    throw InputError("--solar-flux: must be a finite number > 0 W/m^2, got " + text::shortest(solar_flux));
  return env::radiation_pressure(solar_flux);
}

std::vector<BasiliskEntry> basilisk_entries(const TableData& table, double pressure, const std::string& source) {
  // A SPAD drag file imports with zero-filled SRP channels: exporting those zeros as SRP would be silently wrong.
  const auto kind = table.metadata.find("spad.kind");
  if (kind != table.metadata.end() && kind->second == "drag")
    throw InputError(source + ": a drag-only table (imported from a SPAD drag file, its srp channels are "
                              "zero-filled): basilisk-xml needs SRP force and torque");
  const Grid& g = table.grid;
  const float* f[3];
  const float* t[3];
  for (int a = 0; a < 3; ++a) {
    f[a] = table.find(channel::srp_force[a]);
    t[a] = table.find(channel::srp_torque[a]);
    if (!f[a] || !t[a]) throw InputError(source + ": the table has no srp.force / srp.torque channels");
  }
  std::vector<BasiliskEntry> out;
  out.reserve(g.size());
  for (int j = 0; j < g.n_el(); ++j) {
    for (int i = 0; i < g.n_az(); ++i) {
      const size_t k = g.index(i, j);
      BasiliskEntry e;
      e.s_hat = g.direction(i, j);
      for (int a = 0; a < 3; ++a) {
        e.force[a] = pressure * static_cast<double>(f[a][k]);
        e.torque[a] = pressure * static_cast<double>(t[a][k]);
      }
      if (!e.force.allFinite() || !e.torque.allFinite())
        throw InputError(source + ": non-finite SRP value at az " + text::shortest(g.az_deg(i)) + ", el " +
                         text::shortest(g.el_deg(j)) + " deg; Basilisk cannot use it");
      out.push_back(e);
    }
  }
  return out;
}

void write_basilisk_xml(const std::filesystem::path& path, const std::vector<BasiliskEntry>& entries,
                        const std::vector<std::pair<std::string, std::string>>& notes) {
  for (size_t i = 0; i < entries.size(); ++i) {
    const BasiliskEntry& e = entries[i];
    if (!e.s_hat.allFinite() || !e.force.allFinite() || !e.torque.allFinite())
      throw InputError(located(path.string(), 0, "entry " + std::to_string(i) + " is not finite"));
  }
  text::write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
    if (!notes.empty()) {
      out << "<!--\n";
      for (const auto& [key, value] : notes) out << "   " << comment_text(key) << ": " << comment_text(value) << "\n";
      out << "-->\n";
    }
    out << "<srp_values>\n";
    write_group(out, "sHatBValues", "sHat_B", entries, &BasiliskEntry::s_hat);
    write_group(out, "forceBValues", "force_B", entries, &BasiliskEntry::force);
    write_group(out, "torqueBValues", "torque_B", entries, &BasiliskEntry::torque);
    out << "</srp_values>\n";
  });
}

}  // namespace facetray::cli
