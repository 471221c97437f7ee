// The C API (driven from C in test_c_api.c) gives the same numbers as the C++ Table, and reports errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "tables/analytic_tables.hpp"
#include "tables/exr_io.hpp"
#include "tables/facetray_c.h"
#include "tables/table.hpp"

extern "C" {
int facetray_test_c_query(const char* path, const double* com, int bicubic, const double* dirs, size_t n,
                          double* out, char* err, size_t err_len);
int facetray_test_c_errors(const char* good_path, const char* bad_path);
}

using namespace facetray;

namespace {

std::filesystem::path cube_file() {
  const auto p = std::filesystem::temp_directory_path() / ("facetray_c_api_" + std::to_string(::getpid()) + ".exr");
  write_exr(test::cube_table(test::Cube{}, 10.0, {0.1, 0.2, 0.3}, false), p);
  return p;
}

}  // namespace

TEST(CApi, SameNumbersAsCppForAllModes) {
  const auto path = cube_file();
  std::mt19937 rng(17);
  std::normal_distribution<double> g;
  std::vector<double> dirs;
  for (int k = 0; k < 100; ++k) dirs.insert(dirs.end(), {g(rng), g(rng), g(rng)});
  const size_t n = dirs.size() / 3;
  const double com[3] = {-0.5, 0.25, 1.0};
  for (int bicubic : {0, 1})
    for (const double* c : {static_cast<const double*>(nullptr), com}) {
      std::vector<double> out(13 * n);
      char err[512] = "";
      ASSERT_EQ(facetray_test_c_query(path.c_str(), c, bicubic, dirs.data(), n, out.data(), err, sizeof err), 0)
          << err;
      Table t = Table::load(path);
      if (c) t = t.about({c[0], c[1], c[2]});
      t.set_interpolation(bicubic ? Interpolation::bicubic : Interpolation::bilinear);
      for (size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d d(dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2]);
        const Wrench s = t.srp(d), w = t.drag(d);
        const double* o = out.data() + 13 * k;
        for (int a = 0; a < 3; ++a) {
          EXPECT_EQ(o[a], s.force[a]);
          EXPECT_EQ(o[3 + a], s.torque[a]);
          EXPECT_EQ(o[6 + a], w.force[a]);
          EXPECT_EQ(o[9 + a], w.torque[a]);
        }
        EXPECT_EQ(o[12], t.lit_area(d));
      }
    }
  std::filesystem::remove(path);
}

// Setting a centre of mass moves the file's table, not the last moved one: going to a point and back to the
// reference point gives the file's torques exactly (a moved table is re-rounded to float each time).
TEST(CApi, CentreOfMassMovesDoNotCompound) {
  const auto path = cube_file();
  facetray_table* fresh = facetray_open(path.c_str());
  facetray_table* moved = facetray_open(path.c_str());
  ASSERT_TRUE(fresh && moved);
  double ref[3];
  ASSERT_EQ(facetray_reference_point(fresh, ref), 0);
  const double far[3] = {3.7, -2.9, 11.3};
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(facetray_set_center_of_mass(moved, far), 0);
    ASSERT_EQ(facetray_set_center_of_mass(moved, ref), 0);
  }
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int k = 0; k < 50; ++k) {
    const double d[3] = {g(rng), g(rng), g(rng)};
    double f0[3], t0[3], f1[3], t1[3];
    ASSERT_EQ(facetray_srp(fresh, d, f0, t0), 0);
    ASSERT_EQ(facetray_srp(moved, d, f1, t1), 0);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(f1[a], f0[a]);
      EXPECT_EQ(t1[a], t0[a]);
    }
  }
  facetray_close(fresh);
  facetray_close(moved);
  std::filesystem::remove(path);
}

TEST(CApi, ErrorsAreReportedNotThrown) {
  const auto path = cube_file();
  const std::string bad = (std::filesystem::temp_directory_path() / "facetray_c_api_absent.exr").string();
  EXPECT_EQ(facetray_test_c_errors(path.c_str(), bad.c_str()), 0);
  std::filesystem::remove(path);
}
