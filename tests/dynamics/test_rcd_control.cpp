// The RCD sign logic on the CubeSail sample (issue 14): for each of the seed's 8 cases, the non-zero sign
// combinations of the wanted torque (u_y, u_z), the panels the law switches on give, through tables recombined from
// a ray-traced basis table, a torque whose y and z components have the wanted signs, and a zero wanted component
// gets at most 10 % of the other. The sail faces the Sun (dir = +x, normal incidence): with every panel off the
// sail is symmetric and the torque vanishes, so each sign comes from the switched panels alone.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "dynamics/rcd_control.hpp"
#include "tables/input_error.hpp"
#include "tests/csv_columns.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;
using namespace facetray;

namespace {

Eigen::Vector3d axis_of(const std::string& s) {
  const double sign = s[0] == '-' ? -1.0 : 1.0;
  return sign * Eigen::Vector3d::Unit(s[1] - 'x');
}

class CubeSailRcd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("facetray_rcd_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const auto w = test::run_facetray("sample cubesail --out " + test::quoted(dir_ / "cs"));
    ASSERT_EQ(w.status, 0) << w.err;
    // 30 deg grid: dir = +x (az 0, el 0) is a node, so the lookup is the ray-traced value itself.
    const auto b = test::run_facetray("build " + test::quoted(dir_ / "cs" / "sample-cubesail.toml") +
                                      " --step 30 --basis --quiet --out " + test::quoted(dir_ / "cs.exr"));
    ASSERT_EQ(b.status, 0) << b.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path CubeSailRcd::dir_;

// The controller file and the model's materials, read with toml++ directly (not facetray's readers).
dyn::RcdSettings read_settings(const fs::path& file) {
  const toml::table t = toml::parse_file(file.string());
  dyn::RcdSettings s;
  s.deadband = t["rcd"]["deadband"].value_or(0.0);
  for (const auto& node : *t["rcd"]["panels"].as_array()) {
    const toml::table& p = *node.as_table();
    dyn::RcdPanel panel;
    panel.material = p["material"].value_or(std::string());
    panel.axis = axis_of(p["axis"].value_or(std::string("+x")));
    panel.on_specular = p["on"]["specular"].value_or(-1.0);
    panel.on_diffuse = p["on"]["diffuse"].value_or(-1.0);
    panel.off_specular = p["off"]["specular"].value_or(-1.0);
    panel.off_diffuse = p["off"]["diffuse"].value_or(-1.0);
    s.panels.push_back(panel);
  }
  return s;
}

std::map<std::string, MaterialCoefficients> read_materials(const fs::path& model) {
  const toml::table t = toml::parse_file(model.string());
  std::map<std::string, MaterialCoefficients> m;
  for (const auto& [name, node] : *t["materials"].as_table()) {
    const toml::table& mt = *node.as_table();
    m[std::string(name.str())] = {mt["specular"].value_or(0.0), mt["diffuse"].value_or(0.0),
                                  mt["drag_cd"].value_or(2.2)};
  }
  return m;
}

TEST_F(CubeSailRcd, EightSignCasesGiveTheWantedTorqueSigns) {
  const dyn::RcdSettings s = read_settings(dir_ / "cs" / "cubesail-rcd.toml");
  ASSERT_EQ(s.panels.size(), 4u);
  const Table table = Table::load(dir_ / "cs.exr");
  const dyn::RcdTables tables(table, s, read_materials(dir_ / "cs" / "sample-cubesail.toml"));
  ASSERT_EQ(tables.states(), 16u);
  const Eigen::Vector3d sun = Eigen::Vector3d::UnitX();
  // All panels off: the symmetric sail has no torque about y or z (relative to one panel's effect).
  const Eigen::Vector3d off = tables.table(0).srp(sun).torque;
  const double level = 1e3 * std::max(s.deadband, 1e-9);  // N m, far outside the deadband
  int cases = 0;
  for (int sy = -1; sy <= 1; ++sy)
    for (int sz = -1; sz <= 1; ++sz) {
      if (sy == 0 && sz == 0) continue;
      ++cases;
      const Eigen::Vector3d u(0.0, sy * level, sz * level);
      const unsigned state = dyn::rcd_switch(s, u);
      const Eigen::Vector3d t = tables.table(state).srp(sun).torque;
      const double big = std::max(std::abs(t.y()), std::abs(t.z()));
      ASSERT_GT(big, 0.0) << sy << "," << sz;
      EXPECT_LT(std::abs(off.y()) + std::abs(off.z()), 1e-3 * big);
      for (int a : {1, 2}) {
        const int want = a == 1 ? sy : sz;
        if (want != 0)
          EXPECT_EQ(t[a] > 0.0 ? 1 : -1, want) << "case (" << sy << ", " << sz << "), axis " << a << ": " << t.transpose();
        else
          EXPECT_LE(std::abs(t[a]), 0.1 * std::abs(t[a == 1 ? 2 : 1])) << "case (" << sy << ", " << sz << ")";
      }
    }
  EXPECT_EQ(cases, 8);
}

// The SRP-only sail with fixed reflectivities (every strip in its model state, no control), tumbling off
// the Sun through a GEO day: the torque integrated over time equals the change of angular momentum (dH/dt = T in
// ECI) to 1e-6, by the run's own impulse integral and, to 1e-3, by a trapezoid sum of the CSV's torques.
TEST_F(CubeSailRcd, SrpOnlySailTorqueImpulseEqualsTheMomentumChange) {
  const fs::path csv = dir_ / "srp.csv";
  const auto r = test::run_facetray(
      "simulate " + test::quoted(dir_ / "cs.exr") + " --model " + test::quoted(dir_ / "cs" / "sample-cubesail.toml") +
      " --orbit alt=35786 --epoch 2026-03-20T00:00:00 --duration 1d --step 10s --torques srp" +
      " --initial-attitude sun:axis=+x --initial-offset 5,20,10 --initial-rate 1e-4,-2e-4,3e-4 --quiet --json" +
      " --out " + test::quoted(csv));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  Eigen::Vector3d h0, h1, impulse;
  for (int a = 0; a < 3; ++a) {
    h0[a] = j["momentum_initial_Nms"][a];
    h1[a] = j["momentum_final_Nms"][a];
    impulse[a] = j["torque_impulse_Nms"][a];
  }
  ASSERT_GT(impulse.norm(), 0.1 * h0.norm()) << "SRP must change the momentum measurably";
  EXPECT_LT(((h1 - h0) - impulse).norm(), 1e-6 * (h1 - h0).norm());
  const auto rows = test::read_csv_rows(csv);
  auto eci = [](const std::map<std::string, double>& row) {
    const Eigen::Quaterniond q(row.at("q_w"), row.at("q_x"), row.at("q_y"), row.at("q_z"));
    return Eigen::Vector3d(q.toRotationMatrix() * Eigen::Vector3d(row.at("srp_tx_Nm"), row.at("srp_ty_Nm"),
                                                                 row.at("srp_tz_Nm")));
  };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 1; i < rows.size(); ++i)
    sum += 0.5 * (rows[i].at("t_s") - rows[i - 1].at("t_s")) * (eci(rows[i]) + eci(rows[i - 1]));
  EXPECT_LT(((h1 - h0) - sum).norm(), 1e-3 * (h1 - h0).norm());
}

TEST(RcdSwitch, DeadbandLeavesPanelsOffAndSignsPickThem) {
  dyn::RcdSettings s;
  s.deadband = 1e-6;
  s.panels = {{"a", Eigen::Vector3d::UnitZ()}, {"b", -Eigen::Vector3d::UnitZ()}, {"c", Eigen::Vector3d::UnitY()}};
  EXPECT_EQ(dyn::rcd_switch(s, Eigen::Vector3d(0.0, 5e-7, -9e-7)), 0u);  // inside the band
  EXPECT_EQ(dyn::rcd_switch(s, Eigen::Vector3d(0.0, 2e-6, 2e-6)), 0b101u);
  EXPECT_EQ(dyn::rcd_switch(s, Eigen::Vector3d(0.0, -2e-6, -2e-6)), 0b010u);
  EXPECT_EQ(dyn::rcd_command(s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero());
}

TEST(RcdTables, RefusesATableWithoutBasis) {
  TableData d;
  d.grid = Grid{30.0, 30.0};
  for (const std::string& c : channel::required()) d.add_channel(c);
  dyn::RcdSettings s;
  s.panels = {{"skin", Eigen::Vector3d::UnitZ()}};
  EXPECT_THROW(dyn::RcdTables(Table(d), s, {}), InputError);
}

}  // namespace
