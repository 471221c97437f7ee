// Table::drag_rate: the 18 drag_rate.* channels read back as the two 3x3 matrices in the right places,
// interpolated like the other channels (closed-form fields, bilinear and bicubic), and dropped by about() for any
// point but the reference point (docs/runtime.md, "Aerodynamic rate derivatives").
#include <gtest/gtest.h>

#include <cmath>

#include "tables/input_error.hpp"
#include "tables/table.hpp"
#include "tests/tables/analytic_tables.hpp"

using namespace facetray;
using Eigen::Vector3d;

namespace {

// Channel (q, i, k), q = 0 force, 1 torque: a linear field whose coefficients tell the entries apart.
Vector3d coefficients(int q, int i, int k) { return Vector3d(1.0 + q, 0.1 * (3 * i + k), -0.05 * (k + 1)); }

Table rate_table(double step) {
  TableData t = test::smooth_table(step, step);
  t.reference_point = Vector3d(0.2, -0.1, 0.4);
  const char* const axes[] = {"x", "y", "z"};
  for (int q = 0; q < 2; ++q)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        float* p = t.add_channel(std::string("drag_rate.") + (q ? "torque." : "force.") + axes[i] + "." + axes[k]);
        for (int j = 0; j < t.grid.n_el(); ++j)
          for (int a = 0; a < t.grid.n_az(); ++a)
            p[t.grid.index(a, j)] = static_cast<float>(coefficients(q, i, k).dot(t.grid.direction(a, j)));
      }
  return Table(std::move(t));
}

}  // namespace

TEST(DragRateRuntime, InterpolatesEachEntryOfBothMatrices) {
  const double step = 2.0;
  Table t = rate_table(step);
  ASSERT_TRUE(t.has_drag_rate());
  const double h = step * M_PI / 180.0;
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    t.set_interpolation(mode);
    for (const Vector3d d : {Vector3d(0.3, -0.5, 0.81), Vector3d(-0.7, 0.1, -0.2), Vector3d(0.01, 0.9, 0.4)}) {
      const Vector3d u = d.normalized();
      const DragRate r = t.drag_rate(d);
      for (int q = 0; q < 2; ++q)
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) {
            const double want = coefficients(q, i, k).dot(u);
            // Linear in d: second derivatives in az / el are at most |c| (analytic_tables.hpp); h^2/8 for
            // bilinear per direction, twice that for both, plus float storage.
            const double tol = 0.25 * h * h * coefficients(q, i, k).norm() + 1e-6;
            EXPECT_NEAR((q ? r.torque : r.force)(i, k), want, tol) << q << i << k;
          }
    }
  }
}

TEST(DragRateRuntime, AboutKeepsThemOnlyAtTheReferencePoint) {
  const Table t = rate_table(10.0);
  const Table same = t.about(t.reference_point());
  ASSERT_TRUE(same.has_drag_rate());
  EXPECT_EQ(same.drag_rate(Vector3d(1, 2, 3)).torque, t.drag_rate(Vector3d(1, 2, 3)).torque);
  const Table moved = t.about(t.reference_point() + Vector3d(0, 0, 1e-3));
  EXPECT_FALSE(moved.has_drag_rate());
  for (const auto& name : channel::drag_rate()) EXPECT_FALSE(moved.has_channel(name)) << name;
  EXPECT_EQ(moved.channels().size() + 18, t.channels().size());
  EXPECT_THROW(moved.drag_rate(Vector3d(1, 0, 0)), InputError);
  // The other channels are moved as before: a required one is still there.
  EXPECT_TRUE(moved.has_channel("drag.torque.x"));
}

TEST(DragRateRuntime, PartialSetIsNotADragRateTable) {
  TableData d = test::smooth_table(10.0, 10.0);
  d.add_channel("drag_rate.force.x.x");
  const Table t(std::move(d));
  EXPECT_FALSE(t.has_drag_rate());
  EXPECT_THROW(t.drag_rate(Vector3d(1, 0, 0)), InputError);
}
