// The shuttlecock sample in `facetray simulate`, drag torque only, in a circular equatorial orbit (constant q,
// the relative wind along LVLH x): released 2 deg off the flow in pitch, it oscillates at w = sqrt(q k / I_y)
// (issue 14's check, 2 %), with k = -d(T_y/q)/d(theta) read from the table at the trim point; the table's rate
// derivatives add an amplitude decay of q |D_yy| / (2 I_y V) (the linear damped oscillator), measured as the
// difference between runs with and without --no-damping. Without damping the amplitude still drifts a little:
// the ray noise of a 3e-3 table leaves cross-axis torques (T_z at a pure pitch) near 4e-4 of T_y, a circulatory
// coupling (docs/simulate.md, "Aerodynamic damping"); an analytic table shows no drift (test_simulate.cpp).
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tables/table.hpp"
#include "tests/csv_columns.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kMu = 3.986004418e14, kRe = 6378137.0, kOmegaEarth = 7.2921e-5, kDeg = M_PI / 180.0;
constexpr double kAlt = 200e3, kGridDeg = 10.0;

struct Series {
  std::vector<double> t, pitch, cone, density;  // cone: the angle between body +x and the wind
};

Series read_series(const fs::path& path) {
  Series s;
  for (const auto& row : facetray::test::read_csv_rows(path)) {
    s.t.push_back(row.at("t_s"));
    s.pitch.push_back(row.at("pitch_deg") * kDeg);
    s.cone.push_back(row.at("pointing_error_deg") * kDeg);
    s.density.push_back(row.at("density_kg_m3"));
  }
  return s;
}

// Local maxima of the cone angle (one per half period), refined by a parabola through the three samples around
// each: (time, value). The cone angle, unlike the pitch, does not depend on the roll the body drifts into (it has
// no roll stiffness, and the table's ray noise leaves |T_x| ~ 1e-5 |T_y|).
std::vector<std::pair<double, double>> peaks(const Series& s) {
  std::vector<std::pair<double, double>> out;
  for (size_t i = 1; i + 1 < s.t.size(); ++i) {
    const double a = s.cone[i - 1], b = s.cone[i], c = s.cone[i + 1];
    if (!(b > a && b >= c)) continue;
    const double h = s.t[i] - s.t[i - 1], den = a - 2.0 * b + c;
    const double x = 0.5 * (a - c) / den;  // offset of the vertex, in steps
    out.push_back({s.t[i] + x * h, b - 0.25 * (a - c) * x});
  }
  return out;
}

// Least-squares slope of ln(amplitude) against time.
double log_slope(const std::vector<std::pair<double, double>>& p) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = double(p.size());
  for (const auto& [t, a] : p) {
    const double y = std::log(a);
    st += t, sy += y, stt += t * t, sty += t * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

class ShuttlecockSimulate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("facetray_shuttlecock_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const auto w = facetray::test::run_facetray("sample shuttlecock --out " + facetray::test::quoted(dir_ / "s"));
    ASSERT_EQ(w.status, 0) << w.err;
    model_ = dir_ / "s" / "sample-shuttlecock.toml";
    const auto b = facetray::test::run_facetray("build " + facetray::test::quoted(model_) + " --step 10" +
                                                " --rate-derivatives --quiet --out " +
                                                facetray::test::quoted(dir_ / "s.exr"));
    ASSERT_EQ(b.status, 0) << b.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static Series simulate(const std::string& extra, const std::string& name) {
    const fs::path out = dir_ / (name + ".csv");
    const auto r = facetray::test::run_facetray(
        "simulate " + facetray::test::quoted(dir_ / "s.exr") + " --model " + facetray::test::quoted(model_) +
        " --orbit alt=200,i=0 --epoch 2026-03-20T00:00:00 --torques drag --initial-attitude velocity:axis=+x" +
        " --initial-offset 0,2,0 --pointing-axis +x --duration 3000s --step 0.5s --quiet --out " + facetray::test::quoted(out) + " " +
        extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return read_series(out);
  }
  static fs::path dir_, model_;
};
fs::path ShuttlecockSimulate::dir_, ShuttlecockSimulate::model_;

TEST_F(ShuttlecockSimulate, PitchFrequencyAndDampingFollowTheTable) {
  const toml::table model = toml::parse_file(model_.string());
  const double iy = model["mass"]["inertia"][1][1].value_or(0.0);
  ASSERT_GT(iy, 0.0);
  // The table is built about the model's reference point, the centre of mass: what simulate uses.
  const facetray::Table table = facetray::Table::load(dir_ / "s.exr");
  ASSERT_TRUE(table.has_channel("drag_rate.torque.y.y"));
  // Pitching the body by +theta about y turns the flow in the body to (cos theta, 0, sin theta): grid nodes at
  // el = +-10 deg, where the bilinear table is linear in theta between them.
  const double d = kGridDeg * kDeg;
  const double ty_up = table.drag(Eigen::Vector3d(std::cos(d), 0.0, std::sin(d))).torque.y();
  const double ty_down = table.drag(Eigen::Vector3d(std::cos(d), 0.0, -std::sin(d))).torque.y();
  const double k = -(ty_up - ty_down) / (2.0 * d);  // m^3/rad, > 0 when the torque restores
  ASSERT_GT(k, 0.0) << "the shuttlecock must be statically stable in pitch";
  const double d_yy = table.channel("drag_rate.torque.y.y", Eigen::Vector3d::UnitX());  // m^4
  ASSERT_LT(d_yy, 0.0) << "the feathers must damp pitch rates";

  const Series free = simulate("--no-damping", "free");
  const double a = kRe + kAlt, v_rel = std::sqrt(kMu / a) - kOmegaEarth * a;  // prograde equatorial
  const double q = 0.5 * free.density[0] * v_rel * v_rel;
  ASSERT_GT(q, 0.0);
  std::vector<double> up;  // upward zero crossings
  for (size_t i = 1; i < free.t.size(); ++i)
    if (free.pitch[i - 1] < 0.0 && free.pitch[i] >= 0.0)
      up.push_back(free.t[i - 1] + (free.t[i] - free.t[i - 1]) * (-free.pitch[i - 1]) /
                                       (free.pitch[i] - free.pitch[i - 1]));
  ASSERT_GE(up.size(), 5u);
  const double measured = 2.0 * M_PI * double(up.size() - 1) / (up.back() - up.front());
  const double expected = std::sqrt(q * k / iy);
  EXPECT_NEAR(measured / expected, 1.0, 0.02) << measured << " vs " << expected << " rad/s";

  // Amplitude decay added by the damping term: q |D_yy| / (2 I_y V).
  const double rate = q * -d_yy / (2.0 * iy * v_rel);
  const auto free_peaks = peaks(free);
  const auto damped_peaks = peaks(simulate("", "damped"));
  ASSERT_GE(free_peaks.size(), 10u);
  ASSERT_EQ(damped_peaks.size(), free_peaks.size());
  const double added = log_slope(free_peaks) - log_slope(damped_peaks);
  EXPECT_NEAR(added / rate, 1.0, 0.1) << "added decay " << added << " /s, expected " << rate;
}

}  // namespace
