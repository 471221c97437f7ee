// Attitude conventions and providers against their geometric definitions; the CSV history against analytic slerp
// and its input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "environment/attitude.hpp"
#include "environment/frames.hpp"
#include "tables/input_error.hpp"
#include "env_test_support.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

namespace {

constexpr double kD = M_PI / 180.0;

// Body axis k (0 = x) expressed in ECI for attitude q: row k of A_BN.
Eigen::Vector3d body_axis(const Eigen::Quaterniond& q, int k) { return dcm_from_quaternion(q).row(k).transpose(); }

AttitudeInput state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Eigen::Vector3d& sun) {
  AttitudeInput in;
  in.r = r;
  in.v = v;
  in.r_sun = sun;
  return in;
}

}  // namespace

TEST(Quaternion, ShusterAttitudeMatrix) {
  // A_BN written out for q = [w, x, y, z] (Shuster 1993, scalar first).
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  Eigen::Matrix3d a;
  a << w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y),  //
      2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x),   //
      2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z;
  EXPECT_LT((dcm_from_quaternion(q) - a).norm(), 1e-15);
  EXPECT_LT((dcm_from_quaternion(quaternion_from_dcm(a)) - a).norm(), 1e-14);
  // A body turned by +30 deg about ECI +Z has its +X axis at (cos 30, sin 30, 0) in ECI.
  const Eigen::Quaterniond turn(std::cos(15 * kD), 0, 0, std::sin(15 * kD));
  EXPECT_LT((body_axis(turn, 0) - Eigen::Vector3d(std::cos(30 * kD), std::sin(30 * kD), 0)).norm(), 1e-15);
}

TEST(Attitude, NadirLvlhAxes) {
  const Eigen::Vector3d r(7e6, 0, 0), v(0, 7.5e3 * std::cos(0.5), 7.5e3 * std::sin(0.5));
  const auto q = NadirAttitude().attitude(state(r, v, {1, 0, 0}));
  EXPECT_LT((body_axis(q, 2) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);  // +Z to nadir
  EXPECT_LT((body_axis(q, 0) - v.normalized()).norm(), 1e-15);             // +X along v (circular)
  EXPECT_LT((body_axis(q, 1) + r.cross(v).normalized()).norm(), 1e-15);    // +Y = -orbit normal
  // Yaw 90 deg: body +X turns to LVLH +Y (= -orbit normal), nadir unchanged.
  const auto qy = NadirAttitude(90 * kD).attitude(state(r, v, {1, 0, 0}));
  EXPECT_LT((body_axis(qy, 0) + r.cross(v).normalized()).norm(), 1e-15);
  EXPECT_LT((body_axis(qy, 2) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
}

TEST(Attitude, SunPointingAndVelocityAligned) {
  const Eigen::Vector3d r(7e6, 0, 0), v(0, 7.5e3, 0), sun(-1e11, 1e11, 0);  // Sun in the orbit plane
  const auto q = SunPointingAttitude().attitude(state(r, v, sun));
  EXPECT_LT((body_axis(q, 2) - (sun - r).normalized()).norm(), 1e-12);    // +Z to the Sun (from the spacecraft)
  EXPECT_LT((body_axis(q, 1) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);  // +Y on the orbit normal
  const auto qx = SunPointingAttitude(-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()).attitude(state(r, v, sun));
  EXPECT_LT((body_axis(qx, 0) + (sun - r).normalized()).norm(), 1e-12);
  // Sun along the orbit normal: the fallback secondary still gives a valid attitude pointing at the Sun.
  const auto qn = SunPointingAttitude().attitude(state(r, v, Eigen::Vector3d(7e6, 0, 1e11)));
  EXPECT_LT((body_axis(qn, 2) - Eigen::Vector3d(0, 0, 1e11).normalized()).norm(), 1e-12);
  // Velocity aligned: +X along v - omega x r, +Z towards nadir.
  const auto qv = VelocityAttitude().attitude(state(r, v, sun));
  const Eigen::Vector3d vrel = v - Eigen::Vector3d(0, 0, 7.2921e-5).cross(r);
  EXPECT_LT((body_axis(qv, 0) - vrel.normalized()).norm(), 1e-15);
  EXPECT_LT((body_axis(qv, 2) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
  expect_input_error([] { SunPointingAttitude(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()); }, {"parallel"});
}

TEST(Attitude, CsvSlerpMidpoint) {
  // Identity to 90 deg about ECI +Z over 10 s: at 5 s slerp gives 45 deg about +Z; the second row is written as -q
  // (same attitude), which must not send the interpolation the long way round.
  const double h = std::sqrt(0.5);
  const auto path = write_temp("att_ok.csv", "time_s,q0,q1,q2,q3\n0,1,0,0,0\n10,-" + std::to_string(h) + ",0,0,-" +
                                                 std::to_string(h) + "\n20,1.0004,0,0,0\n");
  const CsvAttitude att(path);
  AttitudeInput in;
  in.t = 5.0;
  const auto q = att.attitude(in);
  EXPECT_LT((body_axis(q, 0) - Eigen::Vector3d(std::cos(45 * kD), std::sin(45 * kD), 0)).norm(), 1e-6);
  in.t = 20.0;
  EXPECT_NEAR(att.attitude(in).w(), 1.0, 1e-12);  // within tolerance: normalised
  in.t = 20.5;
  expect_input_error([&] { att.attitude(in); }, {path.string(), "outside", "[0, 20]"});
}

TEST(Attitude, CsvErrorsNameFileAndLine) {
  const auto unnormalised = write_temp("att_bad1.csv", "0,1,0,0,0\n1,1.1,0,0,0\n");
  expect_input_error([&] { CsvAttitude a(unnormalised); }, {unnormalised.string() + ":2", "norm"});
  const auto times = write_temp("att_bad2.csv", "# t, q\n0,1,0,0,0\n5,1,0,0,0\n5,1,0,0,0\n");
  expect_input_error([&] { CsvAttitude a(times); }, {times.string() + ":4", "does not increase"});
  const auto text = write_temp("att_bad3.csv", "0,1,0,0,0\n1,1,0,x,0\n");
  expect_input_error([&] { CsvAttitude a(text); }, {text.string() + ":2", "'x'"});
  const auto short_row = write_temp("att_bad4.csv", "0,1,0,0,0\n1,1,0,0\n");
  expect_input_error([&] { CsvAttitude a(short_row); }, {short_row.string() + ":2", "expected 5"});
  const auto single = write_temp("att_bad5.csv", "0,1,0,0,0\n");
  expect_input_error([&] { CsvAttitude a(single); }, {"at least two"});
  expect_input_error([] { CsvAttitude a("/nonexistent/att.csv"); }, {"/nonexistent/att.csv"});
}

TEST(Attitude, SpecParser) {
  const Eigen::Vector3d r(7e6, 0, 0), v(0, 7.5e3, 0);
  const auto in = state(r, v, Eigen::Vector3d(1e11, 0, 0));
  EXPECT_LT(
      (body_axis(make_attitude("nadir:yaw=90", "--attitude")->attitude(in), 0) - Eigen::Vector3d(0, 0, -1)).norm(),
      1e-12);
  const auto qi = make_attitude("inertial:q=0.5,0.5,0.5,0.5", "--attitude")->attitude(in);
  EXPECT_NEAR(qi.w(), 0.5, 1e-15);
  EXPECT_NEAR(qi.z(), 0.5, 1e-15);
  EXPECT_LT((body_axis(make_attitude("sun:axis=-x", "--attitude")->attitude(in), 0) + Eigen::Vector3d(1, 0, 0)).norm(),
            1e-12);
  EXPECT_NO_THROW(make_attitude("velocity:axis=+y,secondary=-z", "--attitude"));
  expect_input_error([] { make_attitude("nadir:roll=3", "--attitude"); }, {"--attitude", "roll"});
  expect_input_error([] { make_attitude("sun:axis=+w", "--attitude"); }, {"+w"});
  expect_input_error([] { make_attitude("inertial:q=1,0,0", "--attitude"); }, {"four numbers"});
  expect_input_error([] { make_attitude("inertial:q=2,0,0,0", "--attitude"); }, {"norm"});
  expect_input_error([] { make_attitude("inertial", "--attitude"); }, {"needs q"});
  expect_input_error([] { make_attitude("velocity:axis=+x,secondary=-x", "--attitude"); }, {"parallel"});
  expect_input_error([] { make_attitude("tumbling", "--attitude"); }, {"unknown attitude 'tumbling'"});
  expect_input_error([] { make_attitude("file:", "--attitude"); }, {"needs a path"});
}
