// Grid geometry and channel bookkeeping for TableData.
#include "tables/table_data.hpp"

#include <algorithm>
#include <set>

#include "tables/input_error.hpp"

namespace facetray {

Eigen::Vector3d Grid::direction(int i, int j) const {
  constexpr double deg = M_PI / 180.0;
  const double az = az_deg(i) * deg, el = el_deg(j) * deg;
  // Exact poles and exact +-180 keep the duplicated grid nodes bit-identical directions.
  if (j == 0) return {0.0, 0.0, -1.0};
  if (j == n_el() - 1) return {0.0, 0.0, 1.0};
  const double ce = std::cos(el);
  if (i == 0 || i == n_az() - 1) return {-ce, 0.0, std::sin(el)};
  return {ce * std::cos(az), ce * std::sin(az), std::sin(el)};
}

bool Grid::valid() const {
  auto divides = [](double range, double step) {
    if (!(step > 0.0) || !std::isfinite(step) || step > range) return false;
    const double n = range / step;
    return std::abs(n - std::round(n)) < 1e-9 * std::max(1.0, n);
  };
  return divides(360.0, az_step_deg) && divides(180.0, el_step_deg);
}

namespace channel {

std::string basis_channel(const std::string& material, const std::string& term, const std::string& quantity,
                          int axis) {
  static const char* const axes[] = {"x", "y", "z"};
  return "basis." + material + "." + term + "." + quantity + "." + axes[axis];
}

std::vector<std::string> required() {
  std::vector<std::string> out;
  for (const auto* group : {&srp_force, &srp_torque, &drag_force, &drag_torque})
    out.insert(out.end(), group->begin(), group->end());
  out.push_back(lit_area);
  return out;
}

std::vector<std::string> drag_rate() {
  static const char* const axes[] = {"x", "y", "z"};
  std::vector<std::string> out;
  for (const char* q : {"force", "torque"})
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) out.push_back(std::string("drag_rate.") + q + "." + axes[i] + "." + axes[k]);
  return out;
}

}  // namespace channel

void TableData::check(const std::string& source) const {
  if (!grid.valid())
    throw InputError(source + ": invalid grid: az_step_deg " + std::to_string(grid.az_step_deg) +
                     " and el_step_deg " + std::to_string(grid.el_step_deg) + " must divide 360 and 180");
  if (grid.az_step_deg < kMinGridStepDeg || grid.el_step_deg < kMinGridStepDeg)
    throw InputError(source + ": grid step below the supported minimum of " + std::to_string(kMinGridStepDeg) +
                     " deg");
  if (values.size() != channels.size() * grid.size())
    throw InputError(source + ": " + std::to_string(values.size()) + " values for " +
                     std::to_string(channels.size()) + " channels of " + std::to_string(grid.size()) + " directions");
  std::set<std::string> seen;
  for (const auto& c : channels) {
    if (c.empty()) throw InputError(source + ": empty channel name");
    if (!seen.insert(c).second) throw InputError(source + ": duplicate channel '" + c + "'");
  }
  for (const auto& c : channel::required())
    if (!seen.count(c)) throw InputError(source + ": missing required channel '" + c + "'");
}

std::vector<std::string> TableData::basis_materials() const {
  // basis.<material>.<term>.<quantity>.<axis>: the material is everything between the prefix and the last three
  // dot-separated parts, so a material name may itself contain dots.
  std::set<std::string> out;
  for (const auto& c : channels) {
    if (c.rfind("basis.", 0) != 0) continue;
    size_t end = c.size();
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      end = c.rfind('.', end - 1);
      ok = end != std::string::npos && end > 6;
    }
    if (ok) out.insert(c.substr(6, end - 6));
  }
  return {out.begin(), out.end()};
}

float* TableData::add_channel(const std::string& name) {
  if (float* p = find(name)) return p;
  channels.push_back(name);
  values.resize(channels.size() * grid.size(), 0.0f);
  return values.data() + (channels.size() - 1) * grid.size();
}

float* TableData::find(const std::string& name) {
  auto it = std::find(channels.begin(), channels.end(), name);
  if (it == channels.end()) return nullptr;
  return values.data() + static_cast<size_t>(it - channels.begin()) * grid.size();
}

const float* TableData::find(const std::string& name) const {
  return const_cast<TableData*>(this)->find(name);
}

}  // namespace facetray
