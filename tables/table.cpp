// Runtime Table: loading, channel indexing, and the table transforms (about a new point, basis recombination).
// The interpolation kernels live in tables/interpolate.cpp.
#include "tables/table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "tables/csv_io.hpp"
#include "tables/exr_io.hpp"
#include "tables/builder_files.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace {

size_t plane_offset(const TableData& d, const std::string& name) {
  const auto it = std::find(d.channels.begin(), d.channels.end(), name);
  return static_cast<size_t>(it - d.channels.begin()) * d.grid.size();
}

// Reads three float planes at node k as a vector.
Eigen::Vector3d vec_at(const float* const p[3], size_t k) { return {p[0][k], p[1][k], p[2][k]}; }

void planes3(TableData& d, const std::string& prefix, float* out[3]) {
  static const char* const axes[] = {".x", ".y", ".z"};
  for (int a = 0; a < 3; ++a) out[a] = d.find(prefix + axes[a]);
}

// Adds (r_ref - c) x F to the torque planes of one force/torque pair (Wrench::about, per node).
void shift_torque(TableData& d, const std::string& force_prefix, const std::string& torque_prefix,
                  const Eigen::Vector3d& arm) {
  float *f[3], *t[3];
  planes3(d, force_prefix, f);
  planes3(d, torque_prefix, t);
  if (!f[0] || !f[1] || !f[2] || !t[0] || !t[1] || !t[2]) return;
  const float* const fc[3] = {f[0], f[1], f[2]};
  for (size_t k = 0; k < d.grid.size(); ++k) {
    const Wrench w = Wrench{vec_at(fc, k), {t[0][k], t[1][k], t[2][k]}}.about(arm, Eigen::Vector3d::Zero());
    for (int a = 0; a < 3; ++a) t[a][k] = static_cast<float>(w.torque[a]);
  }
}

// Removes a channel and its plane, if present.
void drop_channel(TableData& d, const std::string& name) {
  const auto it = std::find(d.channels.begin(), d.channels.end(), name);
  if (it == d.channels.end()) return;
  const size_t c = static_cast<size_t>(it - d.channels.begin());
  d.values.erase(d.values.begin() + static_cast<std::ptrdiff_t>(c * d.grid.size()),
                 d.values.begin() + static_cast<std::ptrdiff_t>((c + 1) * d.grid.size()));
  d.channels.erase(it);
}

}  // namespace

Table Table::load(const std::filesystem::path& path) {
  if (is_exr_file(path)) return Table(read_exr(path));
  refuse_builder_file(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string() + ": no such table file");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return Table(read_csv(path));
  throw InputError(path.string() + ": unrecognised table file format (expected OpenEXR, magic 76 2f 31 01, or .csv)");
}

Table::Table(TableData data) : data_(std::move(data)) {
  data_.check("table");
  index_channels();
}

void Table::index_channels() {
  // The hot channels in NodeRecord slot order: srp force, srp torque, drag force, drag torque, lit_area.
  const float* hot[13];
  int slot = 0;
  for (const auto* group : {&channel::srp_force, &channel::srp_torque, &channel::drag_force, &channel::drag_torque})
    for (const auto& name : *group) hot[slot++] = data_.find(name);
  hot[slot] = data_.find(channel::lit_area);
  lookup_ = GridLookup(data_.grid);
  records_.assign(data_.grid.size(), NodeRecord{});
  for (size_t k = 0; k < records_.size(); ++k)
    for (int c = 0; c < 13; ++c) records_[k].v[c] = hot[c][k];
  for (int e = 0; e < 4; ++e) {
    error_present_[e] = data_.has(channel::error[e]);
    error_planes_[e] = error_present_[e] ? plane_offset(data_, channel::error[e]) : 0;
  }
  const std::vector<std::string> rate = channel::drag_rate();
  drag_rate_present_ = true;
  for (size_t c = 0; c < rate.size(); ++c) {
    drag_rate_present_ = drag_rate_present_ && data_.has(rate[c]);
    drag_rate_planes_[c] = data_.has(rate[c]) ? plane_offset(data_, rate[c]) : 0;
  }
}

DragRate Table::drag_rate(const Eigen::Vector3d& dir) const {
  if (!drag_rate_present_) throw InputError("table has no drag_rate.* channels (build it with --rate-derivatives)");
  double v[18];
  sample(dir, drag_rate_planes_, 18, v);
  DragRate r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      r.force(i, k) = v[3 * i + k];
      r.torque(i, k) = v[9 + 3 * i + k];
    }
  return r;
}

double Table::channel(const std::string& name, const Eigen::Vector3d& dir) const {
  const auto it = std::find(data_.channels.begin(), data_.channels.end(), name);
  if (it == data_.channels.end()) throw InputError("table has no channel '" + name + "'");
  const size_t plane = static_cast<size_t>(it - data_.channels.begin()) * data_.grid.size();
  double v;
  sample(dir, &plane, 1, &v);
  return v;
}

bool Table::has_errors() const {
  return error_present_[0] && error_present_[1] && error_present_[2] && error_present_[3];
}

Eigen::Vector4d Table::errors(const Eigen::Vector3d& dir) const {
  double v[4];
  sample(dir, error_planes_, 4, v);
  for (int e = 0; e < 4; ++e)
    if (!error_present_[e]) v[e] = std::numeric_limits<double>::quiet_NaN();
  return {v[0], v[1], v[2], v[3]};
}

void Table::srp_batch(const double* dirs, size_t n, double* force, double* torque) const {
  wrench_batch(false, dirs, n, force, torque);
}

void Table::drag_batch(const double* dirs, size_t n, double* force, double* torque) const {
  wrench_batch(true, dirs, n, force, torque);
}

Table Table::about(const Eigen::Vector3d& centre_of_mass) const {
  if (!centre_of_mass.allFinite()) throw InputError("centre of mass must be finite");
  TableData d = data_;
  // Rate derivatives about another point need the moments of the lit area about it, which the table does not
  // hold: u = dir + Omega x (x - c) and the arm x - c both change, so they cannot be moved (docs/runtime.md).
  if (centre_of_mass != d.reference_point)
    for (const auto& name : channel::drag_rate()) drop_channel(d, name);
  const Eigen::Vector3d arm = d.reference_point - centre_of_mass;
  shift_torque(d, "srp.force", "srp.torque", arm);
  shift_torque(d, "drag.force", "drag.torque", arm);
  for (const auto& m : d.basis_materials())
    for (const auto& term : channel::basis_terms) {
      const std::string base = "basis." + m + "." + term;
      shift_torque(d, base + ".force", base + ".torque", arm);
    }
  // |dT_c| <= |dT_ref| + |arm| |dF|: the error bound moves with the torque.
  const double lever = arm.norm();
  for (const auto& [ef, et] : {std::pair{"error.srp_force", "error.srp_torque"},
                               std::pair{"error.drag_force", "error.drag_torque"}}) {
    const float* f = d.find(ef);
    float* t = d.find(et);
    if (!f || !t) continue;
    for (size_t k = 0; k < d.grid.size(); ++k) t[k] = static_cast<float>(t[k] + lever * f[k]);
  }
  d.reference_point = centre_of_mass;
  Table out(std::move(d));
  out.interpolation_ = interpolation_;
  return out;
}

bool Table::has_basis() const { return !data_.basis_materials().empty(); }

std::vector<std::string> Table::basis_materials() const { return data_.basis_materials(); }

Table Table::recombined(const std::map<std::string, MaterialCoefficients>& coefficients) const {
  const std::vector<std::string> materials = basis_materials();
  if (materials.empty()) throw InputError("table has no basis.* channels (build it with --basis)");
  for (const auto& m : materials)
    if (!coefficients.count(m)) throw InputError("recombine: no coefficients given for basis material '" + m + "'");
  for (const auto& [m, c] : coefficients) {
    if (!std::binary_search(materials.begin(), materials.end(), m))
      throw InputError("recombine: material '" + m + "' has no basis channels in this table");
    if (!std::isfinite(c.specular) || !std::isfinite(c.diffuse) || !std::isfinite(c.drag_cd))
      throw InputError("recombine: material '" + m + "': coefficients must be finite");
  }
  auto basis_name = [](const std::string& m, const std::string& term, int q, int a) {
    return channel::basis_channel(m, term, q == 0 ? "force" : "torque", a);
  };
  auto have_term = [&](const std::string& term) {
    for (const auto& m : materials)
      for (int q = 0; q < 2; ++q)
        for (int a = 0; a < 3; ++a)
          if (!data_.has(basis_name(m, term, q, a))) return false;
    return true;
  };
  if (!have_term("absorb") || !have_term("specular") || !have_term("diffuse"))
    throw InputError("recombine: table lacks some basis absorb/specular/diffuse channels");
  const auto dm = data_.metadata.find(meta::drag_model);
  const bool flat_plate = dm == data_.metadata.end() || dm->second == "flat_plate";
  const bool drag_too = flat_plate && have_term("drag");

  TableData d = data_;
  // Estimated errors belong to the original coefficients: drop them rather than mislabel them.
  for (const auto& e : channel::error) {
    const auto it = std::find(d.channels.begin(), d.channels.end(), e);
    if (it == d.channels.end()) continue;
    const size_t c = static_cast<size_t>(it - d.channels.begin());
    d.values.erase(d.values.begin() + static_cast<std::ptrdiff_t>(c * d.grid.size()),
                   d.values.begin() + static_cast<std::ptrdiff_t>((c + 1) * d.grid.size()));
    d.channels.erase(it);
  }
  // The rate derivatives belong to the original drag coefficients and have no per-material basis.
  if (drag_too)
    for (const auto& name : channel::drag_rate()) drop_channel(d, name);
  const size_t n = d.grid.size();
  for (int q = 0; q < 2; ++q)
    for (int a = 0; a < 3; ++a) {
      // F_srp = sum_m [absorb + rho_s specular + rho_d diffuse]; F_drag = sum_m C_D drag (docs/physics.md, basis).
      std::vector<double> srp(n, 0.0), drag(n, 0.0);
      for (const auto& m : materials) {
        const MaterialCoefficients& c = coefficients.at(m);
        const float* ab = d.find(basis_name(m, "absorb", q, a));
        const float* sp = d.find(basis_name(m, "specular", q, a));
        const float* df = d.find(basis_name(m, "diffuse", q, a));
        for (size_t k = 0; k < n; ++k) srp[k] += ab[k] + c.specular * sp[k] + c.diffuse * df[k];
        if (drag_too) {
          const float* dr = d.find(basis_name(m, "drag", q, a));
          for (size_t k = 0; k < n; ++k) drag[k] += c.drag_cd * dr[k];
        }
      }
      float* out = d.find(q == 0 ? channel::srp_force[a] : channel::srp_torque[a]);
      for (size_t k = 0; k < n; ++k) out[k] = static_cast<float>(srp[k]);
      if (drag_too) {
        float* od = d.find(q == 0 ? channel::drag_force[a] : channel::drag_torque[a]);
        for (size_t k = 0; k < n; ++k) od[k] = static_cast<float>(drag[k]);
      }
    }
  std::ostringstream note;
  note.precision(17);
  for (const auto& [m, c] : coefficients)
    note << m << ": specular=" << c.specular << " diffuse=" << c.diffuse << " drag_cd=" << c.drag_cd
         << (drag_too ? "" : " (drag kept)") << "; ";
  d.metadata["recombined"] = note.str();
  Table out(std::move(d));
  out.interpolation_ = interpolation_;
  return out;
}

}  // namespace facetray
