#pragma once
// The runtime attitude table: loads a table file and interpolates SRP / drag wrenches for any direction.
// Light: Eigen + OpenEXR only (docs/runtime.md). Queries are const, lock-free and allocation-free.
#include <Eigen/Core>
#include <Eigen/Geometry>  // Wrench::about uses cross(); tables/wrench.hpp includes only Core
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tables/grid_lookup.hpp"
#include "tables/table_data.hpp"
#include "tables/wrench.hpp"

namespace facetray {

// New optical / drag coefficients of one material for Table::recombined.
struct MaterialCoefficients {
  double specular, diffuse, drag_cd;
};

// SRP and drag wrenches and the lit area at one direction, as Table::srp_drag returns them.
struct SrpDrag {
  Wrench srp;   // per unit P, about Table::reference_point()
  Wrench drag;  // per unit q, about Table::reference_point()
  double lit_area = 0.0;
};

// bilinear: C0, error O(h^2). bicubic: Catmull-Rom (C1), azimuth periodic, rows past a pole reflected (az + 180).
enum class Interpolation { bilinear, bicubic };

class Table {
 public:
  // Opens a table file by its magic number (OpenEXR; other formats later). InputError naming the file on failure.
  static Table load(const std::filesystem::path& path);
  // Validates (TableData::check) and indexes the channels; InputError on bad data.
  explicit Table(TableData data);

  // All queries: dir in the body frame, need not be normalised. A zero, infinite or NaN dir gives NaN results
  // (no throw: this is the hot path; validate directions upstream). Thread-safe, no allocation.
  Wrench srp(const Eigen::Vector3d& dir) const;   // per unit P, about reference_point()
  Wrench drag(const Eigen::Vector3d& dir) const;  // per unit q, about reference_point()
  double lit_area(const Eigen::Vector3d& dir) const;
  // srp(dir), drag(dir) and lit_area(dir) at once, bit-identical to them, for about the cost of one: the direction
  // is converted once and each stencil node is one 64-byte read.
  SrpDrag srp_drag(const Eigen::Vector3d& dir) const;
  // Any stored channel; InputError if the table has no channel of that name.
  double channel(const std::string& name, const Eigen::Vector3d& dir) const;
  // True if error.srp_force, error.srp_torque, error.drag_force, error.drag_torque are all stored.
  bool has_errors() const;
  // Estimated absolute errors, in channel::error order; NaN for absent channels.
  Eigen::Vector4d errors(const Eigen::Vector3d& dir) const;
  // True if all 18 channel::drag_rate() channels are stored (build --rate-derivatives).
  bool has_drag_rate() const { return drag_rate_present_; }
  // The aerodynamic rate derivatives at dir (docs/runtime.md), interpolated like every channel: d(F/q)/dOmega
  // (m^3) and d(T/q)/dOmega (m^4) about reference_point(), Omega = omega / V. InputError without has_drag_rate().
  DragRate drag_rate(const Eigen::Vector3d& dir) const;

  // n directions (n,3) row-major in; force and torque (n,3) row-major out. Same results as the single queries.
  void srp_batch(const double* dirs, size_t n, double* force, double* torque) const;
  void drag_batch(const double* dirs, size_t n, double* force, double* torque) const;
  // srp_drag for n directions, each output (n,3) row-major (lit_area: n values, or nullptr to skip it).
  void srp_drag_batch(const double* dirs, size_t n, double* srp_force, double* srp_torque, double* drag_force,
                      double* drag_torque, double* lit_area = nullptr) const;

  // The same table with every torque (srp, drag, basis) moved to centre_of_mass:
  // T_c = T_ref + (r_ref - c) x F; error.*_torque grows by |r_ref - c| error.*_force (triangle inequality).
  // The drag_rate.* channels are dropped when centre_of_mass differs from reference_point(): they are
  // derivatives for a body turning about the reference point (the flow Omega x (x - p) and the arm change).
  Table about(const Eigen::Vector3d& centre_of_mass) const;

  bool has_basis() const;
  std::vector<std::string> basis_materials() const;
  // A table for new material coefficients from the basis channels (docs/runtime.md): every basis material must
  // be given, and only those (InputError otherwise). Drag is recombined only for flat_plate tables (metadata
  // drag_model absent or "flat_plate") with drag basis channels; otherwise it is kept. error.* channels are dropped,
  // and the drag_rate.* channels too when the drag is recombined (they hold no per-material terms).
  Table recombined(const std::map<std::string, MaterialCoefficients>& coefficients) const;

  void set_interpolation(Interpolation mode) { interpolation_ = mode; }
  Interpolation interpolation() const { return interpolation_; }
  const TableData& data() const { return data_; }
  const Grid& grid() const { return data_.grid; }
  const Eigen::Vector3d& reference_point() const { return data_.reference_point; }
  const std::vector<std::string>& channels() const { return data_.channels; }
  bool has_channel(const std::string& name) const { return data_.has(name); }

 private:
  void index_channels();
  // Interpolates `count` planes (given by plane offsets) at dir into out[0..count).
  void sample(const Eigen::Vector3d& dir, const size_t* planes, int count, double* out) const;
  // srp_batch (drag = false) and drag_batch.
  void wrench_batch(bool drag, const double* dirs, size_t n, double* force, double* torque) const;

  TableData data_;
  size_t error_planes_[4] = {};
  bool error_present_[4] = {};
  size_t drag_rate_planes_[18] = {};  // channel::drag_rate() order
  bool drag_rate_present_ = false;
  Interpolation interpolation_ = Interpolation::bilinear;
  GridLookup lookup_;                 // grid constants of data_.grid for the hot path
  std::vector<NodeRecord> records_;   // srp, drag, lit_area of each node, interleaved (copies of data_ planes)
};

}  // namespace facetray
