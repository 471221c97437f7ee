// `facetray orbit`: the disturbance history of a cube in a circular equatorial orbit against the cube's closed-form
// flat-plate SRP and drag laws and the analytic geometry of a nadir-pointing orbit; bad inputs exit with status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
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

constexpr double kMu = 3.986004418e14, kRe = 6378137.0, kOmega = 7.2921e-5, kC = 299792458.0;
constexpr double kAU = 149597870700.0;

// The test cube: side 1 m, centred at kCentre in the body frame (torques about the origin, the centre of mass).
const Eigen::Vector3d kCentre(0.3, -0.2, 0.1);
constexpr double kSide = 1.0, kRhoS = 0.2, kRhoD = 0.3, kCd = 2.2;

struct Load {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  double lit_area = 0.0;
};

// Closed-form flat-plate laws summed over the six faces (a convex body: no face shadows another).
// SRP per unit P: F = -A c [(1 - rho_s) d + 2 (rho_s c + rho_d / 3) n] (Wertz 1978; Montenbruck & Gill 3.76).
// Drag per unit q: F = -C_D A c d (classic flat-plate drag). Both for c = n . d > 0; T = sum (centroid x F).
Load cube(const Eigen::Vector3d& d, bool drag) {
  Load out;
  const double area = kSide * kSide;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * Eigen::Vector3d::Unit(axis);
      const double c = n.dot(d);
      if (c <= 0.0) continue;
      const Eigen::Vector3d f =
          drag ? Eigen::Vector3d(-kCd * area * c * d)
               : Eigen::Vector3d(-area * c * ((1.0 - kRhoS) * d + 2.0 * (kRhoS * c + kRhoD / 3.0) * n));
      out.force += f;
      out.torque += (kCentre + 0.5 * kSide * n).cross(f);
      out.lit_area += area * c;
    }
  return out;
}

// The cube's attitude table on a 1 deg grid, built from the closed forms at every node.
facetray::TableData cube_table() {
  facetray::TableData t;
  t.grid.az_step_deg = 1.0;
  t.grid.el_step_deg = 1.0;
  for (const auto& names : {facetray::channel::srp_force, facetray::channel::srp_torque, facetray::channel::drag_force,
                            facetray::channel::drag_torque})
    for (const auto& n : names) t.add_channel(n);
  t.add_channel(facetray::channel::lit_area);
  t.metadata["model_name"] = "analytic cube";
  for (int j = 0; j < t.grid.n_el(); ++j)
    for (int i = 0; i < t.grid.n_az(); ++i) {
      const Eigen::Vector3d d = t.grid.direction(i, j);
      const Load s = cube(d, false), g = cube(d, true);
      const size_t k = t.grid.index(i, j);
      for (int a = 0; a < 3; ++a) {
        t.find(facetray::channel::srp_force[a])[k] = static_cast<float>(s.force[a]);
        t.find(facetray::channel::srp_torque[a])[k] = static_cast<float>(s.torque[a]);
        t.find(facetray::channel::drag_force[a])[k] = static_cast<float>(g.force[a]);
        t.find(facetray::channel::drag_torque[a])[k] = static_cast<float>(g.torque[a]);
      }
      t.find(facetray::channel::lit_area)[k] = static_cast<float>(s.lit_area);
    }
  return t;
}

using facetray::test::CliRun;

CliRun run(const std::string& args) { return facetray::test::run_facetray("orbit " + args); }

class OrbitCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / "facetray_orbit_test";
    fs::create_directories(dir_);
    facetray::write_exr(cube_table(), dir_ / "cube.exr");
    std::ofstream(dir_ / "cube.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";  // only needs to exist
    std::ofstream(dir_ / "cube.toml") << "name = \"cube\"\n"
                                         "[materials.skin]\nspecular = 0.2\ndiffuse = 0.3\ndrag_cd = 2.2\n"
                                         "[[components]]\nname = \"cube\"\nmesh = \"cube.obj\"\nmaterial = \"skin\"\n"
                                         "[mass]\nmass = 100.0\n"
                                         "inertia = [[100, 0, 10], [0, 120, 0], [10, 0, 80]]\n"
                                         "residual_dipole = [0.5, 0.0, 0.0]\n";
  }
  static std::string base() {
    return "'" + (dir_ / "cube.exr").string() + "' --model '" + (dir_ / "cube.toml").string() + "'";
  }
  static fs::path dir_;
};
fs::path OrbitCli::dir_;

using facetray::test::read_csv_rows;

Eigen::Vector3d vec(const std::map<std::string, double>& row, const std::string& prefix, const std::string& kind,
                    const std::string& unit) {
  return {row.at(prefix + "_" + kind + "x_" + unit), row.at(prefix + "_" + kind + "y_" + unit),
          row.at(prefix + "_" + kind + "z_" + unit)};
}

}  // namespace

TEST_F(OrbitCli, CubeHistoryMatchesClosedForms) {
  ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << "build the facetray target first: " << FACETRAY_EXE;
  const fs::path out = dir_ / "history.csv";
  fs::remove(out);
  const CliRun r = run(base() + " --orbit alt=420,e=0,i=0,raan=0,argp=0,nu=0 --epoch 2026-03-20T00:00:00" +
                       " --attitude nadir --sun 1,0,0 --shadow cylindrical --atmosphere exponential" +
                       " --duration 2orbits --step 20s --json --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv_rows(out);
  const double a = kRe + 420e3, n = std::sqrt(kMu / (a * a * a)), V = std::sqrt(kMu / a);
  const double period = 2.0 * M_PI / n;
  ASSERT_EQ(rows.size(), static_cast<size_t>(std::floor(2.0 * period / 20.0)) + 2);  // grid plus the end point

  // Closed forms of this geometry. Nadir LVLH on an equatorial circular orbit at argument of latitude u:
  // body x = v_hat = (-sin u, cos u, 0), y = -h_hat = (0, 0, -1), z = -r_hat = (-cos u, -sin u, 0).
  const double rho = 3.725e-12 * std::exp(-20.0 / 58.515);   // Vallado Table 7-4: 400 km band, h - h0 = 20 km
  const double q = 0.5 * rho * std::pow(V - kOmega * a, 2);  // v_rel = (V - omega a) along x_b
  const Load drag = cube(Eigen::Vector3d::UnitX(), true);
  const Load nadir = cube(Eigen::Vector3d::UnitZ(), false);
  const Eigen::Vector3d t_gg = 3.0 * kMu / (a * a * a) * Eigen::Vector3d(0.0, 10.0, 0.0);  // u_b = -z: (-I_yz, I_xz, 0)
  double peak_srp = 0.0;
  int dark = 0;
  for (const auto& row : rows) {
    const double t = row.at("t_s"), u = n * t;
    const Eigen::Vector3d r(a * std::cos(u), a * std::sin(u), 0.0);
    ASSERT_LT((Eigen::Vector3d(row.at("x_m"), row.at("y_m"), row.at("z_m")) - r).norm(), 1e-3) << t;
    const Eigen::Vector3d xb(-std::sin(u), std::cos(u), 0), yb(0, 0, -1), zb(-std::cos(u), -std::sin(u), 0);
    const Eigen::Vector3d s = Eigen::Vector3d(kAU, 0, 0) - r;
    const Eigen::Vector3d s_b = Eigen::Vector3d(s.dot(xb), s.dot(yb), s.dot(zb)).normalized();
    const double lit = (r.x() < 0.0 && std::abs(r.y()) < kRe) ? 0.0 : 1.0;  // cylindrical shadow, Sun along +X
    dark += lit == 0.0;
    const double P = 1361.0 / kC * std::pow(kAU / s.norm(), 2);
    const Load srp = cube(s_b, false);
    EXPECT_NEAR(row.at("lit"), lit, 1e-12) << t;
    EXPECT_NEAR(row.at("density_kg_m3"), rho, 1e-9 * rho);
    EXPECT_LT((Eigen::Vector3d(row.at("sun_x"), row.at("sun_y"), row.at("sun_z")) - s_b).norm(), 1e-9) << t;
    // SRP through bilinear interpolation of the 1 deg table: within 1e-3 of the largest value.
    const double srp_tol = 1e-3 * P * 2.0;
    EXPECT_LT((vec(row, "srp", "f", "N") - lit * P * srp.force).norm(), srp_tol) << t;
    EXPECT_LT((vec(row, "srp", "t", "Nm") - lit * P * srp.torque).norm(), srp_tol) << t;
    peak_srp = std::max(peak_srp, (lit * P * srp.torque).norm());
    // Albedo: the 500 km table value (held below 500 km) x max(0, cos u), from nadir (+z body, a grid node).
    const double albedo = 600.0 * std::max(0.0, std::cos(u)) / kC, ir = 150.0 / kC;
    EXPECT_LT((vec(row, "albedo", "t", "Nm") - albedo * nadir.torque).norm(), 1e-6 * 600.0 / kC) << t;
    EXPECT_LT((vec(row, "albedo", "f", "N") - albedo * nadir.force).norm(), 1e-6 * 600.0 / kC) << t;
    EXPECT_LT((vec(row, "ir", "f", "N") - ir * nadir.force).norm(), 1e-6 * 150.0 / kC) << t;
    EXPECT_LT((vec(row, "ir", "t", "Nm") - ir * nadir.torque).norm(), 1e-6 * 150.0 / kC) << t;
    // Drag along +x_b (a grid node) and the gravity gradient of the product of inertia I_xz.
    EXPECT_LT((vec(row, "drag", "f", "N") - q * drag.force).norm(), 1e-6 * q * kCd) << t;
    EXPECT_LT((vec(row, "drag", "t", "Nm") - q * drag.torque).norm(), 1e-6 * q * kCd) << t;
    EXPECT_LT((vec(row, "gravity_gradient", "t", "Nm") - t_gg).norm(), 1e-9 * t_gg.norm()) << t;
    // Magnetic: T = D x B is perpendicular to D = (0.5, 0, 0) and below the dipole's polar bound D 2 B0 (R_E/r)^3.
    const Eigen::Vector3d t_mag = vec(row, "magnetic", "t", "Nm");
    EXPECT_NEAR(t_mag.x(), 0.0, 1e-15);
    EXPECT_LE(t_mag.norm(), 0.5 * 2.0 * 3.12e-5 * std::pow(kRe / a, 3) * (1 + 1e-9));
    EXPECT_GT(t_mag.norm(), 0.0);
  }
  EXPECT_GT(dark, 0);
  EXPECT_GT(peak_srp, 0.0);

  // Summary: a constant torque accumulates T P per orbit with no cyclic part.
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["whole_orbits"].get<int>(), 2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["disturbances"]["drag"]["secular_per_orbit"][k].get<double>(), q * drag.torque[k] * period,
                1e-6 * q * kCd * period);
    EXPECT_NEAR(j["disturbances"]["gravity_gradient"]["secular_per_orbit"][k].get<double>(), t_gg[k] * period,
                1e-6 * t_gg.norm() * period);
    EXPECT_LT(j["disturbances"]["drag"]["cyclic_peak_to_peak"][k].get<double>(), 1e-9 * q * period);
  }
  EXPECT_NEAR(j["disturbances"]["drag"]["peak"].get<double>(), (q * drag.torque).norm(), 1e-6 * q);
  EXPECT_NEAR(j["disturbances"]["drag"]["rms"].get<double>(), (q * drag.torque).norm(), 1e-6 * q);
  // Classic gravity gradient: principal moments of [[100,0,10],[0,120,0],[10,0,80]] are 120 and 90 +- sqrt(200).
  EXPECT_NEAR(j["classic"]["gravity_gradient"]["estimate"].get<double>(),
              1.5 * kMu / (a * a * a) * (120.0 - (90.0 - std::sqrt(200.0))), 1e-9 * t_gg.norm());
  EXPECT_NEAR(j["classic"]["srp"]["inputs"]["q"].get<double>(), 0.5, 1e-12);                 // rho_s + rho_d
  EXPECT_NEAR(j["classic"]["srp"]["inputs"]["A_s_m2"].get<double>(), std::sqrt(3.0), 1e-3);  // cube along a diagonal
  // The dominant disturbance is the largest of the closed-form peaks.
  std::map<double, std::string> peaks = {
      {(q * drag.torque).norm(), "drag"}, {t_gg.norm(), "gravity_gradient"}, {peak_srp, "srp"}};
  EXPECT_EQ(j["dominant"].get<std::string>(), peaks.rbegin()->second);
}

TEST_F(OrbitCli, TextSummaryNamesTheDominantDisturbance) {
  ASSERT_TRUE(fs::exists(FACETRAY_EXE));
  const CliRun r = run(base() + " --orbit alt=400,i=51.6 --epoch 2026-03-20T00:00:00Z --duration 1.5orbits --step 60s");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("dominant disturbance: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gravity_gradient"), std::string::npos);
  EXPECT_NE(r.out.find("classic estimates"), std::string::npos);
}

TEST_F(OrbitCli, BadInputsExitWithStatus2) {
  ASSERT_TRUE(fs::exists(FACETRAY_EXE));
  const fs::path out = dir_ / "never.csv";
  const fs::path bad_att = dir_ / "bad_attitude.csv";
  std::ofstream(bad_att) << "time_s,q0,q1,q2,q3\n0,1,0,0,0\n60,1,0,zero,0\n";
  const fs::path short_att = dir_ / "short_attitude.csv";
  std::ofstream(short_att) << "0,1,0,0,0\n60,1,0,0,0\n";
  const std::string ok_orbit = " --orbit alt=400 --epoch 2026-03-20T00:00:00 --duration 1orbits --step 60s";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --orbit alt=400,e=1.2 --epoch 2026-03-20T00:00:00", "eccentricity"},
      {" --orbit alt=-100 --epoch 2026-03-20T00:00:00", "perigee"},
      {" --orbit a=7000,e=0.2 --epoch 2026-03-20T00:00:00", "below the Earth's surface"},
      {" --orbit alt=400,incl=51 --epoch 2026-03-20T00:00:00", "unknown key 'incl'"},
      {" --orbit alt=400 --epoch 2026-13-01T00:00:00", "--epoch"},
      {" --orbit alt=400 --epoch yesterday", "epoch 'yesterday'"},
      {ok_orbit + " --attitude 'file:" + bad_att.string() + "'", bad_att.string() + ":3"},
      {ok_orbit + " --attitude 'file:" + short_att.string() + "'", "outside the attitude history's range"},
      {ok_orbit + " --attitude spin", "unknown attitude 'spin'"},
      {" --orbit alt=400 --epoch 2026-03-20T00:00:00 --duration 3", "needs a number and a unit"},
      {" --orbit alt=1200 --epoch 2026-03-20T00:00:00 --atmosphere table", "--atmosphere"},
  };
  for (const auto& [args, fragment] : cases) {
    fs::remove(out);
    const CliRun r = run(base() + args + " --out '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;  // no partial output
  }
}

TEST_F(OrbitCli, HarrisPriesterDensityFollowsTheBulge) {
  // Equatorial circular orbit at 420 km, a tabulated Harris-Priester height, with the Sun fixed on ECI +X: the
  // bulge apex lies at right ascension 30 deg, so rho = rho_min + (rho_max - rho_min) ((1 + cos(u - 30))/2)^(n/2)
  // with Montenbruck & Gill's 420 km row, 1.558e-12 and 5.684e-12 kg/m^3 (typed from the book).
  const fs::path out = dir_ / "hp.csv";
  const CliRun r = run(base() + " --orbit alt=420,e=0,i=0,raan=0,argp=0,nu=0 --epoch 2026-03-20T00:00:00" +
                       " --attitude nadir --sun 1,0,0 --atmosphere harris-priester:n=2 --duration 1orbits" +
                       " --step 60s --json --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("harris-priester"), std::string::npos);
  const auto rows = read_csv_rows(out);
  ASSERT_GT(rows.size(), 80u);
  for (const auto& row : rows) {
    const double u = std::atan2(row.at("y_m"), row.at("x_m"));
    const double rho = 1.558e-12 + (5.684e-12 - 1.558e-12) * (1 + std::cos(u - 30.0 * M_PI / 180.0)) / 2;
    EXPECT_NEAR(row.at("density_kg_m3"), rho, 1e-6 * rho) << row.at("t_s");
  }
}

TEST_F(OrbitCli, NrlmsiseRunsAndSpaceWeatherGapsAreNamed) {
  const fs::path out = dir_ / "msis.csv";
  const std::string orbit = " --orbit alt=400,i=51.6 --epoch 2026-06-21T00:00:00 --duration 1orbits --step 60s";
  CliRun r = run(base() + orbit + " --atmosphere nrlmsise00:f107=150,f107a=150,ap=4 --json --out '" +
                 out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("nrlmsise00 (F10.7 = 150"), std::string::npos);
  // At 400 km and moderate activity NRLMSISE-00 gives a few 1e-12 kg/m^3 (its check case 1 at 400 km is 4.07e-12
  // kg/m^3 by day): every sample lies within a factor of ten of that, and day and night differ.
  double lo = 1.0, hi = 0.0;
  for (const auto& row : read_csv_rows(out)) {
    lo = std::min(lo, row.at("density_kg_m3"));
    hi = std::max(hi, row.at("density_kg_m3"));
  }
  EXPECT_GT(lo, 4.07e-13);
  EXPECT_LT(hi, 4.07e-11);
  EXPECT_GT(hi / lo, 1.5);
  // A space-weather file that lacks the run's days: exit 2, the file and the missing date named, no history.
  const fs::path sw = dir_ / "sw.csv";
  std::ofstream(sw) << "DATE,AP1,AP2,AP3,AP4,AP5,AP6,AP7,AP8,AP_AVG,F10.7_OBS,F10.7_OBS_CENTER81\n"
                       "2026-01-01,3,3,3,3,3,3,3,3,3,140,145\n";
  fs::remove(out);
  r = run(base() + orbit + " --atmosphere 'nrlmsise00:space_weather=" + sw.string() + "' --out '" + out.string() +
          "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(sw.string() + ": no space weather for 2026-06-2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
