// facetray_srp_drag and facetray_srp_drag_batch give exactly the numbers of facetray_srp + facetray_drag, and
// report degenerate directions and null arguments like them. (tables/facetray_c.h itself is compiled as C99 by
// test_c_api.c.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "tables/analytic_tables.hpp"
#include "tables/exr_io.hpp"
#include "tables/facetray_c.h"

using namespace facetray;

TEST(CApi, SrpDragEqualsSrpPlusDrag) {
  const auto path =
      std::filesystem::temp_directory_path() / ("facetray_c_srp_drag_" + std::to_string(::getpid()) + ".exr");
  write_exr(test::cube_table(test::Cube{}, 10.0, {0.1, 0.2, 0.3}, false), path);
  facetray_table* t = facetray_open(path.c_str());
  ASSERT_NE(t, nullptr) << facetray_last_error();
  std::mt19937 rng(23);
  std::normal_distribution<double> g;
  std::vector<double> dirs;
  for (int k = 0; k < 200; ++k) dirs.insert(dirs.end(), {g(rng), g(rng), g(rng)});
  const size_t n = dirs.size() / 3;
  for (int mode : {0, 1}) {
    ASSERT_EQ(facetray_set_interpolation(t, mode), 0);
    std::vector<double> sf(3 * n), st(3 * n), df(3 * n), dt(3 * n);
    ASSERT_EQ(facetray_srp_drag_batch(t, dirs.data(), n, sf.data(), st.data(), df.data(), dt.data()), 0);
    for (size_t k = 0; k < n; ++k) {
      const double* d = dirs.data() + 3 * k;
      double f[3], q[3], u[3], v[3], a[3], b[3], c[3], e[3];
      ASSERT_EQ(facetray_srp(t, d, f, q), 0);
      ASSERT_EQ(facetray_drag(t, d, u, v), 0);
      ASSERT_EQ(facetray_srp_drag(t, d, a, b, c, e), 0);
      for (int x = 0; x < 3; ++x) {
        ASSERT_EQ(a[x], f[x]);
        ASSERT_EQ(b[x], q[x]);
        ASSERT_EQ(c[x], u[x]);
        ASSERT_EQ(e[x], v[x]);
        ASSERT_EQ(sf[3 * k + x], f[x]);
        ASSERT_EQ(st[3 * k + x], q[x]);
        ASSERT_EQ(df[3 * k + x], u[x]);
        ASSERT_EQ(dt[3 * k + x], v[x]);
      }
    }
  }
  // A zero direction: nonzero, a message, NaN outputs; in a batch the other rows are still filled.
  const double zero[3] = {0, 0, 0};
  double a[3], b[3], c[3], e[3];
  EXPECT_NE(facetray_srp_drag(t, zero, a, b, c, e), 0);
  EXPECT_NE(std::string(facetray_last_error()), "");
  EXPECT_TRUE(std::isnan(a[0]) && std::isnan(b[1]) && std::isnan(c[2]) && std::isnan(e[0]));
  const double two[6] = {0, 0, 0, 0.1, 0.9, -0.2};
  double sf[6], st[6], df[6], dt[6];
  EXPECT_NE(facetray_srp_drag_batch(t, two, 2, sf, st, df, dt), 0);
  EXPECT_TRUE(std::isnan(sf[0]));
  EXPECT_TRUE(std::isfinite(dt[5]));
  EXPECT_NE(facetray_srp_drag(t, zero, nullptr, b, c, e), 0);
  EXPECT_NE(facetray_srp_drag(nullptr, two + 3, a, b, c, e), 0);
  EXPECT_NE(facetray_srp_drag_batch(t, two, 2, sf, st, nullptr, dt), 0);
  EXPECT_EQ(facetray_srp_drag_batch(t, nullptr, 0, nullptr, nullptr, nullptr, nullptr), 0);
  facetray_close(t);
  std::filesystem::remove(path);
}
