// Gravity-gradient pitch libration in a circular orbit against linear theory, and the LVLH 3-2-1 angles against
// the nadir attitude and rotations built independently with Eigen's AngleAxis.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dyn_test_support.hpp"
#include "dynamics/rigid_body.hpp"
#include "environment/attitude.hpp"
#include "environment/frames.hpp"
#include "environment/orbit.hpp"
#include "environment/torques.hpp"

using namespace facetray;
using namespace facetray::dyn;
using namespace facetray::dyn_test;

namespace {

env::KeplerOrbit circular_orbit() {
  env::KeplerElements el;
  el.a = 7000e3;
  el.i = 0.9;
  el.raan = 0.4;
  el.argp = 0.3;
  el.nu = 0.2;
  return env::KeplerOrbit(el, false);
}

// A_LN: rows are the LVLH axes in ECI, from the nadir attitude (body = LVLH).
Eigen::Matrix3d lvlh_dcm(const env::OrbitState& o) {
  env::AttitudeInput in;
  in.r = o.r;
  in.v = o.v;
  return env::dcm_from_quaternion(env::NadirAttitude().attitude(in));
}

// q_BN of a body whose 3-2-1 angles relative to LVLH are (roll, pitch, yaw): the body axes are the LVLH axes
// turned about z by yaw, then about the new y by pitch, then about the newest x by roll (intrinsic rotations,
// so A_LB = Rz Ry Rx as active rotations and A_BL = A_LB^T).
Eigen::Quaterniond from_roll_pitch_yaw(const env::OrbitState& o, double roll, double pitch, double yaw) {
  const Eigen::Matrix3d a_lb =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return env::quaternion_from_dcm(a_lb.transpose() * lvlh_dcm(o));
}

struct Libration {
  std::vector<double> t, roll, pitch, yaw;
};

// Gravity gradient only, principal axes on LVLH but for a pitch offset, body at rest in LVLH: w = -n y_b
// (LVLH turns about the orbit normal r x v at n, and y_LVLH = -orbit normal).
// The run ends at dt floor(duration / dt), with a sample every dt.
Libration librate(const Eigen::Vector3d& principal, double pitch0, double duration, double dt) {
  const env::KeplerOrbit orbit = circular_orbit();
  RigidBody body;
  body.inertia = principal.asDiagonal();
  auto gg = [&](const AttitudeState& s) {
    const Eigen::Vector3d r = orbit.at(s.t).r;
    return env::gravity_gradient_torque(env::dcm_from_quaternion(s.q_bn) * r, r.norm(), body.inertia);
  };
  const AttitudePropagator prop(body, gg, IntegratorSettings{});
  AttitudeState s;
  s.q_bn = from_roll_pitch_yaw(orbit.at(0.0), 0.0, pitch0, 0.0);
  s.omega = Eigen::Vector3d(0.0, -orbit.mean_motion(), 0.0);
  Libration out;
  const int n = static_cast<int>(duration / dt);
  prop.advance(s, n * dt, grid(0.0, dt, n), [&](const AttitudeState& o) {
    const env::OrbitState st = orbit.at(o.t);
    const Eigen::Vector3d rpy = lvlh_roll_pitch_yaw(o.q_bn, st.r, st.v);
    out.t.push_back(o.t);
    out.roll.push_back(rpy.x());
    out.pitch.push_back(rpy.y());
    out.yaw.push_back(rpy.z());
  });
  return out;
}

}  // namespace

TEST(GravityGradient, NadirWithOrbitRateIsAnEquilibrium) {
  // The sign of the initial rate: w = -n y_b keeps a principal-axis nadir attitude fixed in LVLH (with +n the
  // pitch would run off at 2 n, a degree in 30 s).
  const Libration lib = librate({100.0, 110.0, 20.0}, 0.0, 6000.0, 20.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < lib.t.size(); ++k)
    worst = std::max({worst, std::abs(lib.roll[k]), std::abs(lib.pitch[k]), std::abs(lib.yaw[k])});
  EXPECT_LT(worst, 1e-8);
}

TEST(GravityGradient, PitchLibrationPeriodMatchesLinearTheory) {
  // I_y theta'' + 3 n^2 (I_x - I_z) theta = 0, linearised about nadir in a circular orbit (Hughes 1986; Wie 2008):
  // period 2 pi / (n sqrt(3 (I_x - I_z)/I_y)); measured from the zero crossings of the pitch over ~5 cycles. The
  // body is in the Lagrange region (I_y > I_x > I_z), so roll and yaw stay at zero.
  const double ix = 100.0, iy = 110.0, iz = 20.0, pitch0 = M_PI / 180.0;
  const double n = circular_orbit().mean_motion();
  const double expected = 2.0 * M_PI / (n * std::sqrt(3.0 * (ix - iz) / iy));
  const Libration lib = librate({ix, iy, iz}, pitch0, 5.2 * expected, 10.0);
  std::vector<double> crossings;
  double amplitude = 0.0, off_axis = 0.0;
  for (std::size_t k = 1; k < lib.t.size(); ++k) {
    const double p0 = lib.pitch[k - 1], p1 = lib.pitch[k];
    if ((p0 < 0.0) != (p1 < 0.0)) crossings.push_back(lib.t[k - 1] + (lib.t[k] - lib.t[k - 1]) * p0 / (p0 - p1));
    amplitude = std::max(amplitude, std::abs(p1));
    off_axis = std::max({off_axis, std::abs(lib.roll[k]), std::abs(lib.yaw[k])});
  }
  ASSERT_GE(crossings.size(), 9u);
  const double period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  std::printf(
      "pitch libration: period %.3f s, linear theory %.3f s (%+.2e), with the amplitude term %+.2e, %zu "
      "zero crossings\n",
      period, expected, period / expected - 1.0, period / (expected * (1.0 + pitch0 * pitch0 / 4.0)) - 1.0,
      crossings.size());
  EXPECT_NEAR(period / expected, 1.0, 5e-3);
  // Sharper: the equation is a pendulum in 2 theta, theta'' = -(w0^2 / 2) sin 2 theta, whose period grows with the
  // amplitude as 1 + (2 theta0)^2 / 16 + O(theta0^4) (the complete elliptic integral's series): 7.6e-5 here.
  EXPECT_NEAR(period / (expected * (1.0 + pitch0 * pitch0 / 4.0)), 1.0, 2e-6);
  // Undamped: the amplitude stays at the initial offset (a conservative pendulum); the planar motion stays planar.
  EXPECT_NEAR(amplitude / pitch0, 1.0, 1e-3);
  EXPECT_LT(off_axis, 1e-8);
}

TEST(LvlhAngles, NadirAttitudeIsZero) {
  // An eccentric orbit (r and v not perpendicular): LVLH is built from r and the orbit normal, like nadir.
  env::KeplerElements el;
  el.a = 8000e3;
  el.e = 0.15;
  el.i = 1.2;
  el.raan = -0.7;
  el.argp = 2.0;
  el.nu = 1.0;
  const env::KeplerOrbit orbit(el, false);
  for (const double t : {0.0, 1234.0, 4321.0}) {
    const env::OrbitState o = orbit.at(t);
    env::AttitudeInput in;
    in.r = o.r;
    in.v = o.v;
    EXPECT_LT(lvlh_roll_pitch_yaw(env::NadirAttitude().attitude(in), o.r, o.v).norm(), 1e-12);
    // nadir:yaw=DEG turns about body +Z, +X towards +Y: a pure 3-2-1 yaw.
    const Eigen::Vector3d rpy = lvlh_roll_pitch_yaw(env::NadirAttitude(0.6).attitude(in), o.r, o.v);
    EXPECT_NEAR(rpy.x(), 0.0, 1e-12);
    EXPECT_NEAR(rpy.y(), 0.0, 1e-12);
    EXPECT_NEAR(rpy.z(), 0.6, 1e-12);
  }
}

TEST(LvlhAngles, KnownRotationsComeBack) {
  const env::OrbitState o = circular_orbit().at(777.0);
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.2, -0.4, 1.1), Eigen::Vector3d(-2.5, 1.2, -3.0),
                                     Eigen::Vector3d(1e-3, 2e-3, -3e-3), Eigen::Vector3d(3.0, -1.5, 0.1)}) {
    const Eigen::Quaterniond q = from_roll_pitch_yaw(o, rpy.x(), rpy.y(), rpy.z());
    const Eigen::Vector3d back = lvlh_roll_pitch_yaw(q, o.r, o.v);
    EXPECT_NEAR(angle_diff(back.x(), rpy.x()), 0.0, 1e-9) << rpy.transpose();
    EXPECT_NEAR(back.y(), rpy.y(), 1e-9) << rpy.transpose();
    EXPECT_NEAR(angle_diff(back.z(), rpy.z()), 0.0, 1e-9) << rpy.transpose();
    // -q is the same attitude.
    const Eigen::Quaterniond neg(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((lvlh_roll_pitch_yaw(neg, o.r, o.v) - back).norm(), 1e-12);
  }
  // A positive pitch (about LVLH y = -orbit normal) raises the nose: body x = cos x_L - sin z_L, and z_L = -r_hat.
  const Eigen::Quaterniond q = from_roll_pitch_yaw(o, 0.0, 0.3, 0.0);
  const Eigen::Vector3d nose = env::dcm_from_quaternion(q).row(0).transpose();
  EXPECT_NEAR(nose.dot(o.r.normalized()), std::sin(0.3), 1e-12);
}
