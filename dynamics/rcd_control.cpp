// Reflectivity-control law and per-state tables (dynamics/rcd_control.hpp; docs/simulate.md, "RCD control").
#include "dynamics/rcd_control.hpp"

#include <cmath>

#include "tables/input_error.hpp"

namespace facetray::dyn {

Eigen::Vector3d rcd_command(const RcdSettings& s, const Eigen::Vector3d& theta, const Eigen::Vector3d& rate_error) {
  return -s.kp * theta - s.kd * rate_error;  // PD law (Wie 2008, Sec. 7.2)
}

unsigned rcd_switch(const RcdSettings& s, const Eigen::Vector3d& u) {
  unsigned state = 0;
  for (size_t i = 0; i < s.panels.size(); ++i) {
    const Eigen::Vector3d& axis = s.panels[i].axis;
    int a = 0;
    axis.cwiseAbs().maxCoeff(&a);
    const double sign = axis[a] > 0.0 ? 1.0 : -1.0;
    // Tsuda et al. 2013: a panel turns on when the wanted torque about its axis has its sign and clears the band.
    if (sign * u[a] > s.deadband) state |= 1u << i;
  }
  return state;
}

RcdTables::RcdTables(const Table& basis_table, const RcdSettings& settings,
                     const std::map<std::string, MaterialCoefficients>& fixed) {
  const size_t n = settings.panels.size();
  if (n > static_cast<size_t>(kMaxRcdPanels))
    throw InputError(settings.source + ": " + std::to_string(n) + " panels; at most " + std::to_string(kMaxRcdPanels) +
                     " (each state is a recombined table)");
  if (!basis_table.has_basis())
    throw InputError(settings.source + ": RCD control needs a table with basis channels; build it with `facetray build --basis`");
  const std::vector<std::string> basis = basis_table.basis_materials();
  for (const auto& p : settings.panels) {
    bool found = false;
    for (const auto& m : basis) found = found || m == p.material;
    if (!found) throw InputError(settings.source + ": panel material '" + p.material + "' is not a basis material of the table");
  }
  tables_.reserve(size_t{1} << n);
  for (unsigned state = 0; state < (1u << n); ++state) {
    std::map<std::string, MaterialCoefficients> c;
    for (const auto& m : basis) {
      const auto it = fixed.find(m);
      if (it == fixed.end()) throw InputError(settings.source + ": no model coefficients for the table's basis material '" + m + "'");
      c[m] = it->second;
    }
    for (size_t i = 0; i < n; ++i) {
      const RcdPanel& p = settings.panels[i];
      const bool on = (state >> i) & 1u;
      c[p.material].specular = on ? p.on_specular : p.off_specular;
      c[p.material].diffuse = on ? p.on_diffuse : p.off_diffuse;
    }
    tables_.push_back(basis_table.recombined(c));
  }
}

}  // namespace facetray::dyn
