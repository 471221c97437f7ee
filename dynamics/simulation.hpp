#pragma once
// A free-attitude run (`facetray simulate`): the torque model (tables, environment, damping, control) wired into
// the rigid-body propagator, and the recorded history (docs/simulate.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/rcd_control.hpp"
#include "dynamics/rigid_body.hpp"
#include "environment/attitude.hpp"
#include "environment/disturbances.hpp"

namespace facetray::dyn {

// The torque sources, in CSV and summary order. drag_damping is the rate-dependent part of drag (table channels
// drag_rate.*), kept apart from the rate-free drag of the table.
enum class Source { srp, albedo, ir, drag, drag_damping, gravity_gradient, magnetic, total };
inline constexpr int kSourceCount = 8;
const char* source_name(Source s);

struct SimulationSettings {
  std::string initial_attitude = "nadir";
  std::optional<Eigen::Vector3d> initial_rate;  // rad/s, body; default: the initial attitude law's own rate
  Eigen::Vector3d initial_offset = Eigen::Vector3d::Zero();  // roll, pitch, yaw (rad), 3-2-1 from the law
  std::array<bool, kSourceCount - 1> enabled{};              // by Source, total excluded
  bool damping = true;                                       // add drag_damping when the table has drag_rate.*
  std::optional<RcdSettings> rcd;
  std::string reference;                                     // pointing reference law (default: initial_attitude)
  std::optional<Eigen::Vector3d> pointing_axis;              // body axis whose direction is compared; none: all
  double step = 10.0;                                        // s between output rows
  IntegratorSettings integrator;
};

// One output row.
struct SimulateRow {
  AttitudeState state;
  Eigen::Vector3d r = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();  // ECI
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // rad, relative to LVLH (3-2-1)
  double pointing_error = 0.0;                    // rad, to the reference law
  double lit = 1.0, density = 0.0;
  Eigen::Vector3d field_body = Eigen::Vector3d::Zero();  // T, geomagnetic field in body axes (0 with mag off)
  std::array<Eigen::Vector3d, kSourceCount> torque{};  // N m, body, about the centre of mass
  unsigned rcd_state = 0;
  Eigen::Vector3d rcd_command = Eigen::Vector3d::Zero();  // N m, body
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();      // N m s, ECI: int A_BN^T T dt since t = 0
  double work = 0.0;                                      // J: int w . T dt since t = 0
};

struct SimulateResult {
  std::vector<SimulateRow> rows;
  bool damping_used = false;
  std::string damping_note;  // why damping is off, when it is
  std::string initial_description, reference_description;
  long long steps = 0, evaluations = 0;
  double wall_seconds = 0.0;
};

// What the run flies: the loads' inputs (table about the centre of mass, orbit, Sun, atmosphere, shadow, flux,
// inertia, dipole; the attitude provider unused), the body, the span and, for RCD control, every basis
// material's coefficients. The pointers must outlive the run.
struct SimulationInputs {
  env::DisturbanceSetup loads;
  RigidBody body;
  double duration = 0.0;                                  // s
  std::map<std::string, MaterialCoefficients> materials;  // the model's, by name
  std::string drag_rate_note;  // why the table lacks drag_rate channels when the caller knows (it moved the table)
};

// Progress: (simulated t, total duration), called between integration segments.
using SimulateProgress = std::function<void(double, double)>;

// Runs the whole span. Throws InputError for a table the control needs but lacks (no basis), an attitude law that
// fails, or a state that leaves the tables' or models' range.
SimulateResult run_simulation(const SimulationInputs& in, const SimulationSettings& s,
                              const SimulateProgress& progress = {});

// The rate of an attitude law at t (body axes, rad/s), from its quaternion at t, t +- 1 s and t +- 2 s (fourth-order
// central difference), one-sided near the ends of a history file; InputError for a file shorter than 4 s there.
Eigen::Vector3d attitude_rate(const env::AttitudeProvider& law, const env::KeplerOrbit& orbit,
                              const env::SunModel& sun, double t);

}  // namespace facetray::dyn
