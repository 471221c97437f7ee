// `facetray simulate` end to end on an analytic cube table: the orbit rate a nadir start inherits, the 3-2-1
// offset, the gravity-gradient pitch period of linear theory, the momentum and energy balances of an SRP-driven
// tumble, and the errors for bad input (exit status 2, the option or file:line named).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tables/exr_io.hpp"
#include "tables/table_data.hpp"
#include "tests/csv_columns.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kMu = 3.986004418e14, kRe = 6378137.0, kDeg = M_PI / 180.0;

// An offset unit cube (centre kCentre, torques about the origin) with closed-form flat-plate SRP and drag laws:
// F = -A c [(1 - rho_s) d + 2 (rho_s c + rho_d / 3) n] and F = -C_D A c d per lit face (convex: no shadowing).
const Eigen::Vector3d kCentre(0.3, -0.2, 0.1);
constexpr double kRhoS = 0.2, kRhoD = 0.3, kCd = 2.2;

void cube(const Eigen::Vector3d& d, bool drag, Eigen::Vector3d& force, Eigen::Vector3d& torque) {
  force.setZero();
  torque.setZero();
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * Eigen::Vector3d::Unit(axis);
      const double c = n.dot(d);
      if (c <= 0.0) continue;
      const Eigen::Vector3d f = drag ? Eigen::Vector3d(-kCd * c * d)
                                     : Eigen::Vector3d(-c * ((1.0 - kRhoS) * d + 2.0 * (kRhoS * c + kRhoD / 3.0) * n));
      force += f;
      torque += (kCentre + 0.5 * n).cross(f);
    }
}

// What an analytic table holds at one direction.
struct Node {
  Eigen::Vector3d srp_force = Eigen::Vector3d::Zero(), srp_torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d drag_force = Eigen::Vector3d::Zero(), drag_torque = Eigen::Vector3d::Zero();
  double lit_area = 0.0;
  Eigen::Matrix3d drag_rate_torque = Eigen::Matrix3d::Zero();  // m^4; stored when the table has drag_rate.*
};

// A 2 deg table whose every node is `law` at the node's direction, with or without the drag_rate.* channels.
facetray::TableData analytic_table(const std::function<Node(const Eigen::Vector3d&)>& law, bool drag_rate) {
  facetray::TableData t;
  t.grid.az_step_deg = 2.0;
  t.grid.el_step_deg = 2.0;
  for (const auto& names : {facetray::channel::srp_force, facetray::channel::srp_torque, facetray::channel::drag_force,
                            facetray::channel::drag_torque})
    for (const auto& n : names) t.add_channel(n);
  t.add_channel(facetray::channel::lit_area);
  const std::vector<std::string> rate = facetray::channel::drag_rate();  // force 3x3, then torque 3x3, row-major
  if (drag_rate)
    for (const auto& n : rate) t.add_channel(n);
  for (int j = 0; j < t.grid.n_el(); ++j)
    for (int i = 0; i < t.grid.n_az(); ++i) {
      const Node v = law(t.grid.direction(i, j));
      const size_t k = t.grid.index(i, j);
      for (int a = 0; a < 3; ++a) {
        t.find(facetray::channel::srp_force[a])[k] = static_cast<float>(v.srp_force[a]);
        t.find(facetray::channel::srp_torque[a])[k] = static_cast<float>(v.srp_torque[a]);
        t.find(facetray::channel::drag_force[a])[k] = static_cast<float>(v.drag_force[a]);
        t.find(facetray::channel::drag_torque[a])[k] = static_cast<float>(v.drag_torque[a]);
      }
      t.find(facetray::channel::lit_area)[k] = static_cast<float>(v.lit_area);
      if (drag_rate)
        for (int e = 0; e < 9; ++e) t.find(rate[9 + e])[k] = static_cast<float>(v.drag_rate_torque(e / 3, e % 3));
    }
  return t;
}

facetray::TableData cube_table() {
  return analytic_table(
      [](const Eigen::Vector3d& d) {
        Node v;
        cube(d, false, v.srp_force, v.srp_torque);
        cube(d, true, v.drag_force, v.drag_torque);
        v.lit_area = 1.0;
        return v;
      },
      false);
}

// An analytic dart: drag torque T/q = k_d (x x dir) restores the nose (+x) into the flow, rate derivatives
// D_T = -d_d (I - x x^T) damp pitch and yaw, zero SRP. Exactly symmetric: a pitch release stays planar.
constexpr double kDartK = 0.05, kDartD = 40.0, kDartIy = 0.07;  // m^3/rad, m^4, kg m^2
facetray::TableData dart_table() {
  return analytic_table(
      [](const Eigen::Vector3d& d) {
        Node v;
        v.drag_force = -0.1 * d;
        v.drag_torque = kDartK * Eigen::Vector3d::UnitX().cross(d);
        v.lit_area = 0.05;
        v.drag_rate_torque = Eigen::Vector3d(0.0, -kDartD, -kDartD).asDiagonal();
        return v;
      },
      true);
}

using facetray::test::read_csv_rows;

Eigen::Vector3d vec(const std::map<std::string, double>& row, const std::string& a, const std::string& b,
                    const std::string& c) {
  return {row.at(a), row.at(b), row.at(c)};
}

using facetray::test::CliRun;
using facetray::test::quoted;

class SimulateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("facetray_simulate_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    facetray::write_exr(cube_table(), dir_ / "cube.exr");
    std::ofstream(dir_ / "cube.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";  // only needs to exist
    const std::string head = "name = \"cube\"\n[materials.skin]\nspecular = 0.2\ndiffuse = 0.3\ndrag_cd = 2.2\n"
                             "[[components]]\nname = \"cube\"\nmesh = \"cube.obj\"\nmaterial = \"skin\"\n";
    std::ofstream(dir_ / "cube.toml") << head << "[mass]\nmass = 100.0\ninertia = [[100, 0, 10], [0, 120, 0], [10, 0, 80]]\n";
    // Gravity-gradient stable with z to nadir: I_x > I_y > I_z, principal axes on the body axes.
    std::ofstream(dir_ / "boom.toml") << head << "[mass]\nmass = 50.0\ninertia = [[120, 0, 0], [0, 100, 0], [0, 0, 20]]\n";
    std::ofstream(dir_ / "massless.toml") << head;
    facetray::write_exr(dart_table(), dir_ / "dart.exr");
    std::ofstream(dir_ / "dart.toml") << head << "[mass]\nmass = 4.0\ninertia = [[0.02, 0, 0], [0, 0.07, 0], [0, 0, 0.07]]\n";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string base(const std::string& model = "cube.toml") {
    return "simulate " + quoted(dir_ / "cube.exr") + " --model " + quoted(dir_ / model) +
           " --epoch 2026-03-20T00:00:00 --quiet ";
  }
  static fs::path dir_;
};
fs::path SimulateCli::dir_;

TEST_F(SimulateCli, TorqueFreeNadirStartKeepsTheOrbitRateAndStaysOnLvlh) {
  const fs::path out = dir_ / "free.csv";
  const CliRun r = facetray::test::run_facetray(base() + "--orbit alt=500 --torques none --duration 2orbits --step 60s" +
                                                " --json --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv_rows(out);
  ASSERT_GT(rows.size(), 100u);
  const double a = kRe + 500e3, n = std::sqrt(kMu / (a * a * a));
  // LVLH turns about the orbit normal at n, and its y axis is the negative orbit normal: w = (0, -n, 0).
  for (const auto& row : rows) {
    const Eigen::Vector3d w = vec(row, "w_x_rad_s", "w_y_rad_s", "w_z_rad_s");
    EXPECT_LT((w - Eigen::Vector3d(0.0, -n, 0.0)).norm(), 1e-9 * n) << row.at("t_s");
    // y is a principal axis: the spin stays at n, so the body tracks LVLH on the circular orbit.
    EXPECT_LT(std::abs(row.at("pointing_error_deg")), 1e-5) << row.at("t_s");
  }
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(std::abs(j["energy_relative_change"].get<double>()), 1e-9);
  EXPECT_EQ(j["torques"], "none");
}

TEST_F(SimulateCli, InitialOffsetIsAThreeTwoOneTurnFromTheLaw) {
  const fs::path out = dir_ / "offset.csv";
  const CliRun r = facetray::test::run_facetray(base() + "--orbit alt=500,i=30 --duration 60s --step 10s " +
                                                "--initial-offset 3,-2,5 --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv_rows(out);
  EXPECT_NEAR(rows[0].at("roll_deg"), 3.0, 1e-9);
  EXPECT_NEAR(rows[0].at("pitch_deg"), -2.0, 1e-9);
  EXPECT_NEAR(rows[0].at("yaw_deg"), 5.0, 1e-9);
  // The rotation angle of R3(5) R2(-2) R1(3) (ZYX composition, written out here as rotation matrices).
  auto rx = [](double t) { Eigen::Matrix3d m; m << 1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t); return m; };
  auto ry = [](double t) { Eigen::Matrix3d m; m << std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t); return m; };
  auto rz = [](double t) { Eigen::Matrix3d m; m << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1; return m; };
  const Eigen::Matrix3d m = rz(5 * kDeg) * ry(-2 * kDeg) * rx(3 * kDeg);
  const double angle = std::acos((m.trace() - 1.0) / 2.0) / kDeg;
  EXPECT_NEAR(rows[0].at("pointing_error_deg"), angle, 1e-9);
}

TEST_F(SimulateCli, GravityGradientPitchPeriodMatchesLinearTheory) {
  const fs::path out = dir_ / "gg.csv";
  const CliRun r = facetray::test::run_facetray(base("boom.toml") + "--orbit alt=700 --torques gg --duration 2orbits" +
                                                " --step 5s --initial-offset 0,1,0 --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv_rows(out);
  std::vector<double> up;  // upward zero crossings of the pitch, interpolated
  for (size_t i = 1; i < rows.size(); ++i) {
    const double p0 = rows[i - 1].at("pitch_deg"), p1 = rows[i].at("pitch_deg");
    if (p0 < 0.0 && p1 >= 0.0)
      up.push_back(rows[i - 1].at("t_s") + (rows[i].at("t_s") - rows[i - 1].at("t_s")) * (-p0) / (p1 - p0));
  }
  ASSERT_GE(up.size(), 3u);
  const double measured = (up.back() - up.front()) / double(up.size() - 1);
  const double a = kRe + 700e3, n = std::sqrt(kMu / (a * a * a));
  // Linear theory: theta'' + 3 n^2 (I_x - I_z) / I_y theta = 0 (Hughes 1986, Sec. 9.2).
  const double expected = 2.0 * M_PI / (n * std::sqrt(3.0 * (120.0 - 20.0) / 100.0));
  EXPECT_NEAR(measured / expected, 1.0, 0.005) << measured << " s vs " << expected << " s";
}

TEST_F(SimulateCli, SrpTumbleBalancesMomentumAndEnergy) {
  const fs::path out = dir_ / "srp.csv";
  const CliRun r = facetray::test::run_facetray(base() + "--orbit alt=800 --torques srp --sun 1,0.3,0.2 --duration 1orbits" +
                                                " --step 2s --initial-attitude inertial:q=1,0,0,0 --initial-rate 0.002,-0.001,0.003" +
                                                " --json --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  Eigen::Vector3d h0, h1;
  for (int a = 0; a < 3; ++a) {
    h0[a] = j["momentum_initial_Nms"][a];
    h1[a] = j["momentum_final_Nms"][a];
  }
  // dH/dt = T in ECI: the integrated torque against the change of momentum (the 1e-6).
  EXPECT_LT(j["impulse_balance_error"].get<double>(), 1e-6);
  EXPECT_LT(std::abs(j["energy_balance_error"].get<double>()), 1e-6);
  // Independently of the integrator's impulse state: the trapezoid sum of the CSV's body torques turned to ECI.
  const auto rows = read_csv_rows(out);
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  auto eci_torque = [](const std::map<std::string, double>& row) {
    const Eigen::Quaterniond q(row.at("q_w"), row.at("q_x"), row.at("q_y"), row.at("q_z"));
    return Eigen::Vector3d(q.toRotationMatrix() * vec(row, "srp_tx_Nm", "srp_ty_Nm", "srp_tz_Nm"));
  };
  for (size_t i = 1; i < rows.size(); ++i)
    impulse += 0.5 * (rows[i].at("t_s") - rows[i - 1].at("t_s")) * (eci_torque(rows[i]) + eci_torque(rows[i - 1]));
  ASSERT_GT(impulse.norm(), 1e-3 * h0.norm());  // the torque matters
  EXPECT_LT(((h1 - h0) - impulse).norm(), 1e-3 * impulse.norm());
}

// Drag only, circular equatorial orbit (constant q, wind along LVLH x), 3 deg pitch release: the linear damped
// oscillator I theta'' + (q d / V) theta' + q k theta = 0 gives the frequency sqrt(q k / I) and the amplitude decay
// q d / (2 I V); without the damping term the amplitude stays.
TEST_F(SimulateCli, AnalyticDartOscillatesAndDampsAsTheLinearOscillator) {
  auto peaks = [](const std::vector<std::map<std::string, double>>& rows) {
    std::vector<std::pair<double, double>> p;  // (t, cone angle) at local maxima, parabola-refined
    for (size_t i = 1; i + 1 < rows.size(); ++i) {
      const double a = rows[i - 1].at("pointing_error_deg"), b = rows[i].at("pointing_error_deg"),
                   c = rows[i + 1].at("pointing_error_deg");
      if (!(b > a && b >= c)) continue;
      const double x = 0.5 * (a - c) / (a - 2.0 * b + c);
      p.push_back({rows[i].at("t_s") + x * (rows[i].at("t_s") - rows[i - 1].at("t_s")), b - 0.25 * (a - c) * x});
    }
    return p;
  };
  auto slope = [](const std::vector<std::pair<double, double>>& p) {
    double st = 0, sy = 0, stt = 0, sty = 0, n = double(p.size());
    for (const auto& [t, a] : p) st += t, sy += std::log(a), stt += t * t, sty += t * std::log(a);
    return (n * sty - st * sy) / (n * stt - st * st);
  };
  const std::string common = "simulate " + quoted(dir_ / "dart.exr") + " --model " + quoted(dir_ / "dart.toml") +
                             " --epoch 2026-03-20T00:00:00 --quiet --orbit alt=200,i=0 --torques drag" +
                             " --initial-attitude velocity:axis=+x --initial-offset 0,3,0 --pointing-axis +x" +
                             " --duration 3000s --step 0.5s --out ";
  ASSERT_EQ(facetray::test::run_facetray(common + quoted(dir_ / "dart_free.csv") + " --no-damping").status, 0);
  ASSERT_EQ(facetray::test::run_facetray(common + quoted(dir_ / "dart_damped.csv")).status, 0);
  const auto free = read_csv_rows(dir_ / "dart_free.csv"), damped = read_csv_rows(dir_ / "dart_damped.csv");
  const double a = kRe + 200e3, v_rel = std::sqrt(kMu / a) - 7.2921e-5 * a;
  const double q = 0.5 * free[0].at("density_kg_m3") * v_rel * v_rel;
  const auto pf = peaks(free), pd = peaks(damped);
  ASSERT_GE(pf.size(), 10u);
  // Two cone-angle maxima per period.
  const double w = 2.0 * M_PI * 0.5 * double(pf.size() - 1) / (pf.back().first - pf.front().first);
  EXPECT_NEAR(w / std::sqrt(q * kDartK / kDartIy), 1.0, 0.005);
  const double rate = q * kDartD / (2.0 * kDartIy * v_rel);
  ASSERT_GT(rate * 3000.0, 0.02) << "the test needs a visible decay";
  EXPECT_LT(std::abs(slope(pf)), 1e-3 * rate);
  EXPECT_NEAR(-slope(pd) / rate, 1.0, 0.02);
}

TEST_F(SimulateCli, BadInputExitsWithTheOptionNamed) {
  std::ofstream(dir_ / "bad_axis.toml") << "[rcd]\ntarget = \"sun\"\nkp = 1\nkd = 1\nupdate_interval = 10\n"
                                           "[[rcd.panels]]\nmaterial = \"skin\"\naxis = \"+w\"\n"
                                           "on = { specular = 0.5, diffuse = 0.1 }\noff = { specular = 0.0, diffuse = 0.3 }\n";
  std::ofstream(dir_ / "good.toml") << "[rcd]\ntarget = \"sun\"\nkp = 1\nkd = 1\nupdate_interval = 10\n"
                                       "[[rcd.panels]]\nmaterial = \"skin\"\naxis = \"+z\"\n"
                                       "on = { specular = 0.5, diffuse = 0.1 }\noff = { specular = 0.0, diffuse = 0.3 }\n";
  std::ofstream(dir_ / "tiny_interval.toml") << "[rcd]\ntarget = \"sun\"\nkp = 1\nkd = 1\nupdate_interval = 1e-300\n"
                                               "[[rcd.panels]]\nmaterial = \"skin\"\naxis = \"+z\"\n"
                                               "on = { specular = 0.5, diffuse = 0.1 }\noff = { specular = 0.0, diffuse = 0.3 }\n";
  fs::remove(dir_ / "p.csv");
  const std::string orbit = "--orbit alt=500 --duration 60s ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {base() + orbit + "--torques srp,wind", "--torques"},
      {base() + orbit + "--control pid", "--control"},
      {base() + orbit + "--control rcd:" + quoted(dir_ / "missing.toml"), "missing.toml"},
      {base() + orbit + "--control rcd:" + quoted(dir_ / "bad_axis.toml"), "bad_axis.toml:8"},
      {base() + orbit + "--control rcd:" + quoted(dir_ / "good.toml"), "--basis"},
      {base("massless.toml") + orbit, "[mass] inertia"},
      {base() + orbit + "--step 2min", "--step"},
      {base() + orbit + "--initial-rate 1,2", "--initial-rate"},
      {base() + orbit + "--pointing-axis +q", "--pointing-axis"},
      {base() + orbit + "--max-step 0", "--max-step"},
      {base() + orbit + "--max-step ten", "--max-step"},  // CLI11's conversion error, mapped to status 2
      {base() + orbit + "--max-step 1e-300", "--max-step"},  // t + dt == t would never end
      {base() + orbit + "--tolerance 1e-300", "--tolerance"},
      {base() + orbit + "--initial-rate 1e300,0,0", "--initial-rate"},
      {base() + orbit + "--control rcd:" + quoted(dir_ / "tiny_interval.toml"), "tiny_interval.toml:5"},
      {base() + orbit + "--out " + quoted(dir_ / "no_such_folder" / "o.csv"), "--out"},
      {base() + orbit + "--out " + quoted(dir_ / "p.csv") + " --plot " + quoted(dir_ / "no_such_folder" / "p.png"),
       "--plot"},
      {base() + orbit + "--initial-attitude spin", "--initial-attitude"},
  };
  for (const auto& [args, fragment] : cases) {
    const CliRun r = facetray::test::run_facetray(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "p.csv")) << "a refused plot must not leave the CSV behind";
}

// An attitude history file as the initial law: its rate comes from a one-sided difference at the file's start.
// The file turns about body z at w = 2e-3 rad/s (q = [cos(w t/2), 0, 0, sin(w t/2)], rows every 10 s; the slerp
// between rows is exact for a fixed axis), so the default initial rate is (0, 0, w). --torques all lists each source
// once, and drag_damping only when it is used.
TEST_F(SimulateCli, HistoryFileInitialAttitudeGivesItsOwnRate) {
  const double w = 2e-3;
  {
    std::ofstream f(dir_ / "turn.csv");
    f.precision(17);
    f << "time_s,q0,q1,q2,q3\n";
    for (int k = 0; k <= 60; ++k)
      f << 10.0 * k << "," << std::cos(0.5 * w * 10.0 * k) << ",0,0," << std::sin(0.5 * w * 10.0 * k) << "\n";
  }
  const fs::path out = dir_ / "turn_out.csv";
  const CliRun r = facetray::test::run_facetray(base() + "--orbit alt=500 --duration 60s --step 10s --torques all" +
                                                " --initial-attitude file:" + quoted(dir_ / "turn.csv") +
                                                " --json --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv_rows(out);
  EXPECT_LT((vec(rows[0], "w_x_rad_s", "w_y_rad_s", "w_z_rad_s") - Eigen::Vector3d(0, 0, w)).norm(), 1e-9 * w);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["torques"], "srp,albedo,ir,drag,gravity_gradient,magnetic");
  EXPECT_EQ(j["damping"], false);
}

}  // namespace
