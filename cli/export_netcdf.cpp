// A table as CF-1.8 NetCDF-4 through libnetcdf's C API (cli/export_netcdf.hpp, docs/netcdf.md).
#include "cli/export_netcdf.hpp"

#include <netcdf.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <map>
#include <set>
#include <system_error>
#include <vector>

#include "facetray/version.hpp"
#include "tables/input_error.hpp"

namespace facetray::cli {
namespace {

namespace fs = std::filesystem;

// One NetCDF variable: a scalar channel (dims az, el) or an x/y/z channel triple (dims az, el, xyz).
struct Quantity {
  std::string base;                  // channel name without the axis ("srp.force", "lit_area")
  std::vector<std::string> channels;  // 1 or 3 table channels
  std::string var;                   // NetCDF variable name
};

struct Description {
  std::string units, long_name, description;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// CF names: letters, digits and '_', starting with a letter (names starting with '_' are NetCDF's own).
std::string cf_name(const std::string& s, const std::string& prefix) {
  std::string out;
  for (unsigned char c : s) out += std::isalnum(c) ? static_cast<char>(c) : '_';
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) out = prefix + out;
  return out;
}

std::string unique_name(std::string name, std::set<std::string>& used) {
  const std::string stem = name;
  for (int k = 2; used.count(name); ++k) name = stem + "_" + std::to_string(k);
  used.insert(name);
  return name;
}

// Channels in table order; an x/y/z triple becomes one vector quantity at the place of its first member.
std::vector<Quantity> quantities(const TableData& t) {
  const std::set<std::string> names(t.channels.begin(), t.channels.end());
  std::set<std::string> done, used{"el", "az", "xyz", "dir"};
  std::vector<Quantity> out;
  for (const std::string& c : t.channels) {
    if (done.count(c)) continue;
    Quantity q;
    const size_t dot = c.rfind('.');
    const std::string base = dot == std::string::npos ? "" : c.substr(0, dot);
    const std::string axis = dot == std::string::npos ? "" : c.substr(dot + 1);
    if ((axis == "x" || axis == "y" || axis == "z") && names.count(base + ".x") && names.count(base + ".y") &&
        names.count(base + ".z")) {
      q.base = base;
      q.channels = {base + ".x", base + ".y", base + ".z"};
    } else {
      q.base = c;
      q.channels = {c};
    }
    for (const auto& m : q.channels) done.insert(m);
    q.var = unique_name(cf_name(q.base, "channel_"), used);
    out.push_back(q);
  }
  return out;
}

Description describe(const Quantity& q) {
  const std::string& b = q.base;
  const std::string per_p = "per unit radiation pressure P = Phi / c (Phi the solar flux at the spacecraft)";
  const std::string per_q = "per unit dynamic pressure q = rho v^2 / 2 (v the velocity relative to the air)";
  const std::string about = " about the point in the global attribute reference_point (m, body frame)";
  if (b == "srp.force")
    return {"m2", "SRP force per unit radiation pressure",
            "Physical SRP force on the spacecraft in the body frame " + per_p + "; the force in N is P times this."};
  if (b == "srp.torque")
    return {"m3", "SRP torque per unit radiation pressure",
            "SRP torque in the body frame" + about + ", " + per_p + "; the torque in N m is P times this."};
  if (b == "drag.force")
    return {"m2", "drag force per unit dynamic pressure",
            "Aerodynamic drag force in the body frame " + per_q + "; the force in N is q times this."};
  if (b == "drag.torque")
    return {"m3", "drag torque per unit dynamic pressure",
            "Drag torque in the body frame" + about + ", " + per_q + "; the torque in N m is q times this."};
  if (b == channel::lit_area)
    return {"m2", "lit cross-section", "Cross-section perpendicular to dir of what the rays hit."};
  if (b.rfind("error.", 0) == 0) {
    const std::string what = b.substr(6);
    return {ends_with(what, "torque") ? "m3" : "m2", "estimated absolute error of " + what,
            "Estimated absolute error of the " + what + " vector (4 sigma of the boundary-cell model; docs/solver.md)."};
  }
  if (b.rfind("basis.", 0) == 0) {
    // basis.<material>.<term>.<force|torque>: the material may contain dots, the last two parts never do.
    const size_t q_dot = b.rfind('.'), t_dot = b.rfind('.', q_dot - 1);
    const std::string quantity = b.substr(q_dot + 1), term = b.substr(t_dot + 1, q_dot - t_dot - 1);
    const std::string material = t_dot > 6 ? b.substr(6, t_dot - 6) : "";
    const bool drag = term == "drag";
    return {quantity == "torque" ? "m3" : "m2",
            term + " basis term of material '" + material + "', " + (drag ? "drag " : "SRP ") + quantity,
            std::string("Linear per-material term, ") + (drag ? per_q : per_p) +
                ": F_srp = sum over materials of absorb + rho_s specular + rho_d diffuse, F_drag = sum of C_D drag "
                "(flat_plate drag model); torques likewise (docs/table-format.md)."};
  }
  const std::string units = ends_with(b, "torque") ? "m3" : ends_with(b, "force") ? "m2" : "";
  return {units, "table channel " + b, "A table channel facetray carries through unchanged."};
}

// Closes (or aborts) the dataset and removes the temp file unless released: no partial file survives an error.
class TempDataset {
 public:
  TempDataset(fs::path final_path) : final_(std::move(final_path)) {
    static std::atomic<unsigned> counter{0};
    const fs::path folder = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw InputError(located(final_.string(), 0, "output folder does not exist"));
    temp_ = folder / ("." + final_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter.fetch_add(1)));
    const int status = nc_create(temp_.c_str(), NC_NETCDF4 | NC_CLOBBER, &id_);
    if (status != NC_NOERR) {
      fs::remove(temp_, ec);
      check(status, "cannot create file (folder not writable?)");
    }
    open_ = true;
  }
  ~TempDataset() {
    if (open_) nc_abort(id_);
    std::error_code ec;
    if (!renamed_) fs::remove(temp_, ec);
  }
  TempDataset(const TempDataset&) = delete;
  TempDataset& operator=(const TempDataset&) = delete;

  int id() const { return id_; }
  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw InputError(located(final_.string(), 0, what + ": NetCDF: " + nc_strerror(status)));
  }
  // nc_close flushes everything; only a complete file is renamed into place.
  void commit() {
    open_ = false;
    check(nc_close(id_), "write failed (disk full?)");
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec) throw InputError(located(final_.string(), 0, "cannot replace file: " + ec.message()));
    renamed_ = true;
  }

 private:
  fs::path final_, temp_;
  int id_ = -1;
  bool open_ = false, renamed_ = false;
};

void put_text(const TempDataset& ds, int var, const std::string& name, const std::string& value) {
  ds.check(nc_put_att_text(ds.id(), var, name.c_str(), value.size(), value.data()), "attribute " + name);
}

}  // namespace

bool netcdf_available() { return true; }

void write_netcdf(const TableData& t, const std::filesystem::path& path, const std::string& history) {
  t.check(path.string());
  const Grid& g = t.grid;
  const std::vector<Quantity> qs = quantities(t);
  TempDataset ds(path);
  const int id = ds.id();
  int old_fill = 0;
  ds.check(nc_set_fill(id, NC_NOFILL, &old_fill), "set fill");  // every value is written below

  // (az, el[, xyz]) as the format's contract names them (docs/netcdf.md): the el-major table planes are transposed
  // on writing. Further axes (articulation joints) will go in front of az.
  int d_el = 0, d_az = 0, d_xyz = 0;
  ds.check(nc_def_dim(id, "az", static_cast<size_t>(g.n_az()), &d_az), "dimension az");
  ds.check(nc_def_dim(id, "el", static_cast<size_t>(g.n_el()), &d_el), "dimension el");
  ds.check(nc_def_dim(id, "xyz", 3, &d_xyz), "dimension xyz");
  const int dims_scalar[2] = {d_az, d_el};
  const int dims_vector[3] = {d_az, d_el, d_xyz};

  int v_el = 0, v_az = 0, v_xyz = 0, v_dir = 0;
  ds.check(nc_def_var(id, "el", NC_DOUBLE, 1, &d_el, &v_el), "variable el");
  put_text(ds, v_el, "units", "degrees");
  put_text(ds, v_el, "long_name", "elevation of dir above the body x-y plane, asin(z)");
  put_text(ds, v_el, "axis", "Y");
  put_text(ds, v_el, "comment", "-90 to +90, both ends included; each pole row holds one direction");
  ds.check(nc_def_var(id, "az", NC_DOUBLE, 1, &d_az, &v_az), "variable az");
  put_text(ds, v_az, "units", "degrees");
  put_text(ds, v_az, "long_name", "azimuth of dir in the body frame, atan2(y, x)");
  put_text(ds, v_az, "axis", "X");
  put_text(ds, v_az, "comment", "-180 to +180, both ends included; the -180 and +180 columns are one direction");
  ds.check(nc_def_var(id, "xyz", NC_STRING, 1, &d_xyz, &v_xyz), "variable xyz");
  put_text(ds, v_xyz, "long_name", "body-frame vector component");
  ds.check(nc_def_var(id, "dir", NC_DOUBLE, 3, dims_vector, &v_dir), "variable dir");
  put_text(ds, v_dir, "units", "1");
  put_text(ds, v_dir, "long_name", "body-frame unit vector of the grid node");
  put_text(ds, v_dir, "description",
           "(cos el cos az, cos el sin az, sin el): toward the Sun (SRP) or along the velocity relative to the air "
           "(drag)");

  std::vector<int> vars;
  for (const Quantity& q : qs) {
    const bool vector = q.channels.size() == 3;
    int v = 0;
    ds.check(nc_def_var(id, q.var.c_str(), NC_FLOAT, vector ? 3 : 2, vector ? dims_vector : dims_scalar, &v),
             "variable " + q.var);
    ds.check(nc_def_var_deflate(id, v, 1, 1, 4), "compression of " + q.var);  // lossless: floats round-trip
    const Description d = describe(q);
    if (!d.units.empty()) put_text(ds, v, "units", d.units);
    put_text(ds, v, "long_name", d.long_name);
    put_text(ds, v, "description", d.description);
    std::string names;
    for (const auto& c : q.channels) names += (names.empty() ? "" : " ") + c;
    put_text(ds, v, "facetray_channels", names);
    vars.push_back(v);
  }

  // Global attributes: CF's, the grid and reference point, then every metadata entry under its own name.
  const auto meta_of = [&](const std::string& key) {
    const auto it = t.metadata.find(key);
    return it == t.metadata.end() ? std::string() : it->second;
  };
  const std::string name = meta_of(meta::model_name);
  const std::string written_by = t.written_by.empty() ? std::string(FACETRAY_VERSION) : t.written_by;
  std::set<std::string> reserved{"Conventions", "title", "history", "source", "references", "comment",
                                 "facetray_version", "table_written_by", "az_step_deg", "el_step_deg",
                                 "reference_point", "units_note", "conventions_note"};
  put_text(ds, NC_GLOBAL, "Conventions", "CF-1.8");
  put_text(ds, NC_GLOBAL, "title", "facetray attitude table" + (name.empty() ? "" : ": " + name));
  put_text(ds, NC_GLOBAL, "history", history);
  put_text(ds, NC_GLOBAL, "source",
           meta_of(meta::source).empty() ? "facetray " + written_by + " (ray-traced SRP and drag facet solver)"
                                      : "facetray " + written_by + ": " + meta_of(meta::source));
  put_text(ds, NC_GLOBAL, "references", "facetray docs/netcdf.md and docs/table-format.md");
  put_text(ds, NC_GLOBAL, "facetray_version", FACETRAY_VERSION);
  if (!t.written_by.empty()) put_text(ds, NC_GLOBAL, "table_written_by", t.written_by);
  ds.check(nc_put_att_double(id, NC_GLOBAL, "az_step_deg", NC_DOUBLE, 1, &g.az_step_deg), "attribute az_step_deg");
  ds.check(nc_put_att_double(id, NC_GLOBAL, "el_step_deg", NC_DOUBLE, 1, &g.el_step_deg), "attribute el_step_deg");
  ds.check(nc_put_att_double(id, NC_GLOBAL, "reference_point", NC_DOUBLE, 3, t.reference_point.data()),
           "attribute reference_point");
  put_text(ds, NC_GLOBAL, "units_note",
           "Values are per unit pressure: *_force in m2 (N per Pa), *_torque in m3 (N m per Pa) about "
           "reference_point (m, body frame), lit_area in m2. SRP is per P = Phi / c, drag per q = rho v^2 / 2.");
  put_text(ds, NC_GLOBAL, "conventions_note",
           "dir = (cos el cos az, cos el sin az, sin el) in the body frame, az = atan2(y, x), el = asin(z); dir "
           "points toward the Sun (SRP) or along the velocity relative to the air (drag). Dimensions (az, el, xyz).");
  for (const auto& [key, value] : t.metadata) {
    std::string attr = cf_name(key, "meta_");
    if (reserved.count(attr)) attr = "meta_" + attr;
    put_text(ds, NC_GLOBAL, unique_name(attr, reserved), value);
  }
  ds.check(nc_enddef(id), "define mode");

  std::vector<double> el(g.n_el()), az(g.n_az());
  for (int j = 0; j < g.n_el(); ++j) el[j] = g.el_deg(j);
  for (int i = 0; i < g.n_az(); ++i) az[i] = g.az_deg(i);
  ds.check(nc_put_var_double(id, v_el, el.data()), "write el");
  ds.check(nc_put_var_double(id, v_az, az.data()), "write az");
  const char* components[3] = {"x", "y", "z"};
  ds.check(nc_put_var_string(id, v_xyz, components), "write xyz");
  // Node (i, j) sits at (i n_el + j) in (az, el) order.
  const size_t n_el = static_cast<size_t>(g.n_el());
  auto at = [&](int i, int j) { return static_cast<size_t>(i) * n_el + static_cast<size_t>(j); };
  std::vector<double> dir(g.size() * 3);
  for (int j = 0; j < g.n_el(); ++j)
    for (int i = 0; i < g.n_az(); ++i) {
      const Eigen::Vector3d d = g.direction(i, j);
      for (int a = 0; a < 3; ++a) dir[at(i, j) * 3 + a] = d[a];
    }
  ds.check(nc_put_var_double(id, v_dir, dir.data()), "write dir");

  std::vector<float> buffer(g.size() * 3);
  for (size_t n = 0; n < qs.size(); ++n) {
    const Quantity& q = qs[n];
    const size_t width = q.channels.size();  // 1 (scalar) or 3 (x, y, z together per node)
    for (size_t a = 0; a < width; ++a) {
      const float* plane = t.find(q.channels[a]);
      for (int j = 0; j < g.n_el(); ++j)
        for (int i = 0; i < g.n_az(); ++i) buffer[at(i, j) * width + a] = plane[g.index(i, j)];
    }
    ds.check(nc_put_var_float(id, vars[n], buffer.data()), "write " + q.var);
  }
  ds.commit();
}

}  // namespace facetray::cli
