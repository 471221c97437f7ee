// The `facetray` Python module (docs/python.md): the runtime Table with vectorised numpy queries, and direct
// ray-traced solves. Bad input raises facetray.InputError (a ValueError) with the C++ message unchanged.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include "facetray/version.hpp"
#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"

namespace py = pybind11;
using namespace facetray;

namespace {

using Dirs = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Directions as (n, 3) contiguous doubles; `single` when given as one (3,) vector (results are then unbatched).
struct DirView {
  const double* data;
  size_t n;
  bool single;
};

DirView view_of(const Dirs& dirs) {
  if (dirs.ndim() == 1 && dirs.shape(0) == 3) return {dirs.data(), 1, true};
  if (dirs.ndim() == 2 && dirs.shape(1) == 3) return {dirs.data(), size_t(dirs.shape(0)), false};
  std::string shape = "(";
  for (py::ssize_t k = 0; k < dirs.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(dirs.shape(k));
  throw InputError("dirs: expected an array of shape (3,) or (N, 3), got shape " + shape + (dirs.ndim() == 1 ? ",)" : ")"));
}

py::array_t<double> vectors(const DirView& v, size_t width = 3) {
  if (v.single) return py::array_t<double>(std::vector<py::ssize_t>{py::ssize_t(width)});
  return py::array_t<double>(std::vector<py::ssize_t>{py::ssize_t(v.n), py::ssize_t(width)});
}

py::array_t<double> scalars(const DirView& v) {
  return py::array_t<double>(v.single ? std::vector<py::ssize_t>{} : std::vector<py::ssize_t>{py::ssize_t(v.n)});
}

// Runs f(begin, end) over [0, n) in parallel chunks without the GIL; Table queries are const and thread-safe.
template <class F>
void for_chunks(size_t n, F&& f) {
  py::gil_scoped_release release;
  if (n < 16384) {
    f(size_t(0), n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192),
                    [&](const tbb::blocked_range<size_t>& r) { f(r.begin(), r.end()); });
}

py::tuple wrench_batch(const Table& t, const Dirs& dirs, bool drag) {
  const DirView v = view_of(dirs);
  py::array_t<double> force = vectors(v), torque = vectors(v);
  double *F = force.mutable_data(), *T = torque.mutable_data();
  for_chunks(v.n, [&](size_t b, size_t e) {
    if (drag) t.drag_batch(v.data + 3 * b, e - b, F + 3 * b, T + 3 * b);
    else t.srp_batch(v.data + 3 * b, e - b, F + 3 * b, T + 3 * b);
  });
  return py::make_tuple(force, torque);
}

template <class Q>
py::array_t<double> scalar_batch(const Dirs& dirs, Q&& query) {
  const DirView v = view_of(dirs);
  py::array_t<double> out = scalars(v);
  double* o = out.mutable_data();
  for_chunks(v.n, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) o[k] = query(Eigen::Vector3d(v.data[3 * k], v.data[3 * k + 1], v.data[3 * k + 2]));
  });
  return out;
}

Eigen::Vector3d vec3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw InputError(std::string(what) + ": expected 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

py::list list3(const Eigen::Vector3d& v) {
  py::list l;
  for (int k = 0; k < 3; ++k) l.append(v[k]);
  return l;
}

py::dict info(const Table& t) {
  py::dict metadata;
  for (const auto& [k, v] : t.data().metadata) metadata[py::str(k)] = v;
  py::dict grid;
  grid["az_step_deg"] = t.grid().az_step_deg;
  grid["el_step_deg"] = t.grid().el_step_deg;
  grid["n_az"] = t.grid().n_az();
  grid["n_el"] = t.grid().n_el();
  grid["directions"] = t.grid().size();
  py::dict d;
  d["metadata"] = metadata;
  d["grid"] = grid;
  d["channels"] = t.channels();
  d["reference_point"] = list3(t.reference_point());
  d["written_by"] = t.data().written_by;
  d["has_basis"] = t.has_basis();
  d["basis_materials"] = t.basis_materials();
  d["has_errors"] = t.has_errors();
  d["interpolation"] = t.interpolation() == Interpolation::bicubic ? "bicubic" : "bilinear";
  return d;
}

py::dict solve(const std::filesystem::path& model, const Dirs& dirs, std::optional<double> pixel,
               std::optional<double> tolerance, std::optional<int> max_depth, std::optional<std::string> method,
               std::optional<int> bounces, std::optional<int> diffuse_samples) {
  const DirView v = view_of(dirs);
  std::vector<Eigen::Vector3d> d(v.n);
  for (size_t k = 0; k < v.n; ++k) {
    d[k] = Eigen::Vector3d(v.data[3 * k], v.data[3 * k + 1], v.data[3 * k + 2]);
    const double m = d[k].cwiseAbs().maxCoeff();
    if (!d[k].allFinite() || !(m > 0.0))
      throw InputError("dirs[" + std::to_string(k) + "]: direction must be finite and nonzero");
    d[k] = (d[k] / m).normalized();
  }
  if (pixel && !(*pixel > 0.0 && std::isfinite(*pixel))) throw InputError("pixel: must be a positive number (model units)");
  if (tolerance && !(*tolerance > 0.0 && std::isfinite(*tolerance))) throw InputError("tolerance: must be a positive number");
  if (max_depth && *max_depth < 0) throw InputError("max_depth: must be >= 0");
  if (bounces && (*bounces < 0 || *bounces > 16)) throw InputError("bounces: expected an integer from 0 to 16");
  if (diffuse_samples && (*diffuse_samples < 0 || *diffuse_samples > 1024))
    throw InputError("diffuse_samples: expected an integer from 0 to 1024");
  std::optional<SolverMethod> how;
  if (method && !(how = solver_method_from_string(*method)))
    throw InputError("method: expected 'auto', 'first-hit' or 'exact-sum', got '" + *method + "'");

  std::vector<DirectionResult> results(v.n);
  {
    py::gil_scoped_release release;
    const Geometry geometry = load_geometry(model);
    RayOverrides over;  // as `facetray solve --pixel --tolerance --max-depth`; the pixel in model units
    if (pixel) over.pixel = *pixel * geometry.spec.unit_scale;
    over.tolerance = tolerance;
    over.max_depth = max_depth;
    over.method = how;
    over.bounces = bounces;
    over.diffuse_samples = diffuse_samples;
    const Solver solver(geometry, settings_from_model(geometry.spec, over));
    for (size_t k = 0; k < v.n; ++k) results[k] = solver.solve(d[k]);
  }
  py::array_t<double> sf = vectors(v), st = vectors(v), df = vectors(v), dt = vectors(v), errors = vectors(v, 4);
  py::array_t<double> lit = scalars(v), energy = vectors(v, 4);
  const std::vector<py::ssize_t> shape = v.single ? std::vector<py::ssize_t>{} : std::vector<py::ssize_t>{py::ssize_t(v.n)};
  py::array_t<uint64_t> rays(shape);
  py::array_t<uint32_t> deepest(shape);
  py::array_t<bool> met(shape);
  double *psf = sf.mutable_data(), *pst = st.mutable_data(), *pdf = df.mutable_data(), *pdt = dt.mutable_data();
  double *pe = errors.mutable_data(), *pl = lit.mutable_data();
  uint64_t* pr = rays.mutable_data();
  for (size_t k = 0; k < v.n; ++k) {
    const DirectionResult& r = results[k];
    for (int a = 0; a < 3; ++a) {
      psf[3 * k + a] = r.srp.force[a];
      pst[3 * k + a] = r.srp.torque[a];
      pdf[3 * k + a] = r.drag.force[a];
      pdt[3 * k + a] = r.drag.torque[a];
    }
    pl[k] = r.lit_area;
    pr[k] = r.rays;
    deepest.mutable_data()[k] = r.deepest_stack;
    met.mutable_data()[k] = r.tolerance_met;
    pe[4 * k] = r.err_srp_force;
    pe[4 * k + 1] = r.err_srp_torque;
    pe[4 * k + 2] = r.err_drag_force;
    pe[4 * k + 3] = r.err_drag_torque;
    const EnergyBudget& e = r.energy;
    double* pn = energy.mutable_data() + 4 * k;
    pn[0] = e.retained, pn[1] = e.reflected_escaped, pn[2] = e.emitted_escaped, pn[3] = e.in_flight;
  }
  py::dict out;
  out["srp_force"] = sf;
  out["srp_torque"] = st;
  out["drag_force"] = df;
  out["drag_torque"] = dt;
  out["lit_area"] = lit;
  out["rays"] = rays;
  out["errors"] = errors;
  out["energy"] = energy;  // retained, reflected_escaped, emitted_escaped, in_flight (docs/physics.md)
  out["deepest_stack"] = deepest;
  out["tolerance_met"] = met;
  // The ray method each direction used (docs/solver.md, "Two ray methods"): a string, or a list of them.
  if (v.single) {
    out["method"] = std::string(to_string(results[0].method));
  } else {
    py::list methods;
    for (const DirectionResult& r : results) methods.append(std::string(to_string(r.method)));
    out["method"] = methods;
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(facetray, m) {
  m.doc() = "facetray: ray-traced SRP and drag tables for spacecraft (docs/python.md)";
  m.attr("__version__") = FACETRAY_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Table>(m, "Table", "An attitude table: SRP and drag per unit pressure for any body-frame direction")
      .def(py::init([](const std::filesystem::path& path) {
             py::gil_scoped_release release;
             return Table::load(path);
           }),
           py::arg("path"), "Load a table file (OpenEXR or CSV). Raises InputError naming the file.")
      .def("srp", [](const Table& t, const Dirs& d) { return wrench_batch(t, d, false); }, py::arg("dirs"),
           "(force, torque) per unit radiation pressure, each (N, 3) for dirs (N, 3), or (3,) for one (3,) dir")
      .def("drag", [](const Table& t, const Dirs& d) { return wrench_batch(t, d, true); }, py::arg("dirs"),
           "(force, torque) per unit dynamic pressure q, shaped as srp()")
      .def("lit_area", [](const Table& t, const Dirs& d) {
             return scalar_batch(d, [&](const Eigen::Vector3d& x) { return t.lit_area(x); });
           }, py::arg("dirs"), "Lit cross-section (m^2), shape (N,) (or a 0-d array for one (3,) dir)")
      .def("channel", [](const Table& t, const std::string& name, const Dirs& d) {
             if (!t.has_channel(name)) t.channel(name, Eigen::Vector3d::UnitX());  // raises the C++ message
             return scalar_batch(d, [&](const Eigen::Vector3d& x) { return t.channel(name, x); });
           }, py::arg("name"), py::arg("dirs"), "Any stored channel, interpolated; shape as lit_area()")
      .def("errors", [](const Table& t, const Dirs& d) {
             const DirView v = view_of(d);
             py::array_t<double> out = vectors(v, 4);
             double* o = out.mutable_data();
             for_chunks(v.n, [&](size_t b, size_t e) {
               for (size_t k = b; k < e; ++k) {
                 const Eigen::Vector4d x = t.errors({v.data[3 * k], v.data[3 * k + 1], v.data[3 * k + 2]});
                 for (int a = 0; a < 4; ++a) o[4 * k + a] = x[a];
               }
             });
             return out;
           }, py::arg("dirs"), "Estimated errors (srp_force, srp_torque, drag_force, drag_torque); NaN if absent")
      .def("about", [](const Table& t, const std::vector<double>& com) { return t.about(vec3(com, "com")); },
           py::arg("com"), "The same table with torques about centre of mass com = (x, y, z) m")
      .def("recombined", [](const Table& t, const std::map<std::string, std::tuple<double, double, double>>& c) {
             std::map<std::string, MaterialCoefficients> coefficients;
             for (const auto& [name, v] : c)
               coefficients[name] = {std::get<0>(v), std::get<1>(v), std::get<2>(v)};
             return t.recombined(coefficients);
           }, py::arg("coefficients"), "A table for new {material: (rho_s, rho_d, C_D)} from the basis channels")
      .def_property_readonly("info", &info, "Metadata, grid, channels, reference point (dict)")
      .def_property_readonly("has_basis", &Table::has_basis)
      .def_property_readonly("has_errors", &Table::has_errors)
      .def_property_readonly("basis_materials", &Table::basis_materials)
      .def_property_readonly("channels", &Table::channels)
      .def_property_readonly("reference_point", [](const Table& t) { return list3(t.reference_point()); })
      .def_property("interpolation",
                    [](const Table& t) { return t.interpolation() == Interpolation::bicubic ? "bicubic" : "bilinear"; },
                    [](Table& t, const std::string& mode) {
                      if (mode == "bilinear") t.set_interpolation(Interpolation::bilinear);
                      else if (mode == "bicubic") t.set_interpolation(Interpolation::bicubic);
                      else throw InputError("interpolation: expected 'bilinear' or 'bicubic', got '" + mode + "'");
                    })
      .def("__repr__", [](const Table& t) {
             const auto it = t.data().metadata.find("model_name");
             return "<facetray.Table " + (it == t.data().metadata.end() ? std::string("?") : it->second) + ", " +
                    std::to_string(t.grid().n_az()) + " x " + std::to_string(t.grid().n_el()) + " directions, " +
                    std::to_string(t.channels().size()) + " channels>";
           });

  m.def("solve", &solve, py::arg("model_path"), py::arg("dirs"), py::arg("pixel") = py::none(),
        py::arg("tolerance") = py::none(), py::arg("max_depth") = py::none(), py::arg("method") = py::none(),
        py::arg("bounces") = py::none(), py::arg("diffuse_samples") = py::none(),
        "Ray-trace a model for each direction (as `facetray solve`); dict of numpy arrays: srp_force, "
        "srp_torque, drag_force, drag_torque, lit_area, rays, errors, energy");
}
