#pragma once
// Reflectivity-control devices (RCD): the IKAROS-style sign logic that picks which panels turn specular, and the
// recombined tables that give every panel state's SRP without a re-trace (docs/simulate.md, "RCD control").
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "tables/table.hpp"

namespace facetray::dyn {

// One switchable panel: a basis material of the table whose optical coefficients flip between two states.
struct RcdPanel {
  std::string material;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // the signed body axis (+-x, +-y, +-z) its "on" torque adds to
  double on_specular = 0.0, on_diffuse = 0.0;       // switched on (reflective)
  double off_specular = 0.0, off_diffuse = 0.0;     // switched off (diffuse)
};

struct RcdSettings {
  std::string target = "sun:axis=+x";  // the attitude the law points at (orbit --attitude syntax)
  double kp = 0.0;                     // N m / rad
  double kd = 0.0;                     // N m s / rad
  double deadband = 0.0;               // N m
  double update_interval = 10.0;       // s
  std::vector<RcdPanel> panels;        // at most kMaxRcdPanels
  std::string source = "rcd";          // names the settings in messages: the control file's path
};
inline constexpr int kMaxRcdPanels = 6;

// The commanded torque u = -kp theta - kd (omega - omega_target) (N m, body axes), theta the small-angle rotation
// vector from the target to the body (PD law; Wie 2008, Sec. 7.2).
Eigen::Vector3d rcd_command(const RcdSettings& s, const Eigen::Vector3d& theta, const Eigen::Vector3d& rate_error);

// The sign logic (Tsuda et al. 2013, IKAROS attitude control by RCD): for each body axis a, |u_a| <= deadband turns
// every panel whose axis is +-a off; u_a > deadband turns the +a panels on and the -a panels off; u_a < -deadband the
// reverse. Bit i of the result is panel i's state (1 = on).
unsigned rcd_switch(const RcdSettings& s, const Eigen::Vector3d& u);

// The table of every panel state: 2^N tables recombined from a basis table, the panels' materials set to their on
// or off coefficients and every other basis material to its model value (`fixed`). Built once; lookups are then as
// cheap as the rigid table's. InputError when the table has no basis, a panel's material is not a basis material,
// a basis material has no coefficients, or there are more than kMaxRcdPanels panels.
class RcdTables {
 public:
  RcdTables(const Table& basis_table, const RcdSettings& settings,
            const std::map<std::string, MaterialCoefficients>& fixed);
  const Table& table(unsigned state) const { return tables_.at(state); }
  unsigned states() const { return static_cast<unsigned>(tables_.size()); }

 private:
  std::vector<Table> tables_;
};

}  // namespace facetray::dyn
