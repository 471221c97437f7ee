// The C API (tables/facetray_c.h): a thin exception-free shell around facetray::Table.
#include <cmath>
#include <exception>
#include <optional>
#include <string>

#include "tables/facetray_c.h"
#include "tables/table.hpp"

struct facetray_table {
  facetray::Table table;                 // what queries read: `loaded` moved to the centre of mass set last
  std::optional<facetray::Table> loaded;  // the file's table, kept once a centre is set, so moves never compound
};

namespace {

thread_local std::string last_error;

int fail(const std::string& message) {
  last_error = message;
  return 1;
}

// Runs f, turning any exception into a nonzero return and a thread-local message: no exception crosses into C.
template <class F>
int guarded(F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown error");
  }
}

bool finite_nonzero(const double d[3]) {
  const bool finite = std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]);
  return finite && (d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0);
}

void put(const Eigen::Vector3d& v, double out[3]) {
  for (int a = 0; a < 3; ++a) out[a] = v[a];
}

// One direction through the batch kernel b: it writes straight into force and torque, with no Vector3d or Wrench
// temporaries whose element-wise stores a wide load could not forward from.
template <class Batch>
int wrench_query(const facetray_table* t, const double dir[3], double force[3], double torque[3], Batch b) {
  if (!t || !dir || !force || !torque) return fail("null argument");
  b(t->table, dir, 1, force, torque);
  return finite_nonzero(dir) ? 0 : fail("direction must be finite and nonzero");
}

void srp_kernel(const facetray::Table& t, const double* dirs, size_t n, double* force, double* torque) {
  t.srp_batch(dirs, n, force, torque);
}

void drag_kernel(const facetray::Table& t, const double* dirs, size_t n, double* force, double* torque) {
  t.drag_batch(dirs, n, force, torque);
}

// Status of a batch already computed: the first degenerate direction, if any, is the error.
int batch_status(const double* dirs, size_t n) {
  for (size_t k = 0; k < n; ++k)
    if (!finite_nonzero(dirs + 3 * k))
      return fail("direction " + std::to_string(k) + " must be finite and nonzero");
  return 0;
}

template <class Batch>
int batch_query(const facetray_table* t, const double* dirs, size_t n, double* force, double* torque, Batch b) {
  if (!t || (n > 0 && (!dirs || !force || !torque))) return fail("null argument");
  b(t->table, dirs, n, force, torque);
  return batch_status(dirs, n);
}

}  // namespace

extern "C" {

facetray_table* facetray_open(const char* path) {
  if (!path) {
    fail("null path");
    return nullptr;
  }
  try {
    return new facetray_table{facetray::Table::load(path)};
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (...) {
    fail("unknown error");
  }
  return nullptr;
}

void facetray_close(facetray_table* table) { delete table; }

int facetray_srp(const facetray_table* t, const double dir[3], double force[3], double torque[3]) {
  return wrench_query(t, dir, force, torque, srp_kernel);
}

int facetray_drag(const facetray_table* t, const double dir[3], double force[3], double torque[3]) {
  return wrench_query(t, dir, force, torque, drag_kernel);
}

int facetray_lit_area(const facetray_table* t, const double dir[3], double* area) {
  if (!t || !dir || !area) return fail("null argument");
  *area = t->table.lit_area({dir[0], dir[1], dir[2]});
  return finite_nonzero(dir) ? 0 : fail("direction must be finite and nonzero");
}

int facetray_channel(const facetray_table* t, const char* name, const double dir[3], double* value) {
  if (!t || !name || !dir || !value) return fail("null argument");
  return guarded([&] {
    *value = t->table.channel(name, {dir[0], dir[1], dir[2]});
    return finite_nonzero(dir) ? 0 : fail("direction must be finite and nonzero");
  });
}

int facetray_srp_batch(const facetray_table* t, const double* dirs, size_t n, double* force, double* torque) {
  return batch_query(t, dirs, n, force, torque, srp_kernel);
}

int facetray_drag_batch(const facetray_table* t, const double* dirs, size_t n, double* force, double* torque) {
  return batch_query(t, dirs, n, force, torque, drag_kernel);
}

int facetray_srp_drag(const facetray_table* t, const double dir[3], double srp_force[3], double srp_torque[3],
                      double drag_force[3], double drag_torque[3]) {
  if (!t || !dir || !srp_force || !srp_torque || !drag_force || !drag_torque) return fail("null argument");
  t->table.srp_drag_batch(dir, 1, srp_force, srp_torque, drag_force, drag_torque);
  return finite_nonzero(dir) ? 0 : fail("direction must be finite and nonzero");
}

int facetray_srp_drag_batch(const facetray_table* t, const double* dirs, size_t n, double* srp_force,
                            double* srp_torque, double* drag_force, double* drag_torque) {
  if (!t || (n > 0 && (!dirs || !srp_force || !srp_torque || !drag_force || !drag_torque)))
    return fail("null argument");
  t->table.srp_drag_batch(dirs, n, srp_force, srp_torque, drag_force, drag_torque);
  return batch_status(dirs, n);
}

int facetray_set_center_of_mass(facetray_table* t, const double c[3]) {
  if (!t || !c) return fail("null argument");
  return guarded([&] {
    // Always from the file's table: moving a moved table would grow the torque error bounds and re-round.
    if (!t->loaded) t->loaded = t->table;
    facetray::Table moved = t->loaded->about({c[0], c[1], c[2]});
    moved.set_interpolation(t->table.interpolation());
    t->table = std::move(moved);
    return 0;
  });
}

int facetray_set_interpolation(facetray_table* t, int mode) {
  if (!t) return fail("null argument");
  if (mode != 0 && mode != 1) return fail("interpolation mode must be 0 (bilinear) or 1 (bicubic)");
  t->table.set_interpolation(mode == 1 ? facetray::Interpolation::bicubic : facetray::Interpolation::bilinear);
  return 0;
}

int facetray_reference_point(const facetray_table* t, double point[3]) {
  if (!t || !point) return fail("null argument");
  put(t->table.reference_point(), point);
  return 0;
}

const char* facetray_last_error(void) { return last_error.c_str(); }

}  // extern "C"
