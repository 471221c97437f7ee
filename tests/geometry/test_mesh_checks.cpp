// build_geometry and the mesh checks on meshes whose answers are known by construction (cubes, panels, a
// bowtie), on the rotation convention (right-handed rotations about the axes), and on the reference meshes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "geometry/error.hpp"
#include "geometry/geometry.hpp"
#include "geometry/mesh_checks.hpp"
#include "tests/geometry/mesh_test_util.hpp"

namespace facetray {
namespace {

using facetray::test::cube_obj;
using facetray::test::one_part_model;
using facetray::test::ScratchDir;

const std::filesystem::path kData = FACETRAY_TEST_DATA;

// Every triangle's normal (from its stored winding) points away from `centre`.
void expect_outward_and_consistent(const Geometry& g, const Eigen::Vector3d& centre) {
  for (size_t t = 0; t < g.size(); ++t) {
    const auto& tri = g.triangles[t];
    const Eigen::Vector3d c = (g.vertices[tri[0]] + g.vertices[tri[1]] + g.vertices[tri[2]]) / 3.0;
    EXPECT_GT(g.normal(t).dot(c - centre), 0.0) << "triangle " << t;
  }
}

TEST(BuildGeometry, MillimetreCubeHasSixSquareMetres) {
  ScratchDir dir;
  const Geometry g = build_geometry(one_part_model(dir.write("cube.obj", cube_obj(1000.0)), 0.001));
  EXPECT_EQ(g.size(), 12u);
  EXPECT_NEAR(g.total_area(), 6.0, 1e-12);
  EXPECT_NEAR((g.bbox().max() - Eigen::Vector3d(1, 1, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.bbox().min().norm(), 0.0, 1e-12);
  EXPECT_EQ(g.open_edges, 0u);
  EXPECT_EQ(g.nonmanifold_edges, 0u);
  EXPECT_EQ(g.orientation, "outward");
  ASSERT_EQ(g.components.size(), 1u);
  EXPECT_EQ(g.components[0].orientation, "outward");
  EXPECT_EQ(g.components[0].triangle_count, 12u);
  EXPECT_NEAR(g.components[0].area, 6.0, 1e-12);
  EXPECT_EQ(g.units_warning, "");
  for (uint8_t s : g.two_sided) EXPECT_EQ(s, 0);
  expect_outward_and_consistent(g, Eigen::Vector3d(0.5, 0.5, 0.5));
}

TEST(BuildGeometry, MillimetresReadAsMetresWarn) {
  ScratchDir dir;
  const Geometry g = build_geometry(one_part_model(dir.write("cube.obj", cube_obj(1000.0)), 1.0));
  EXPECT_NE(g.units_warning.find("millimetres"), std::string::npos) << g.units_warning;
  const Geometry tiny = build_geometry(one_part_model(dir.write("small.obj", cube_obj(1.0)), 0.001));
  EXPECT_NE(tiny.units_warning.find("units"), std::string::npos) << tiny.units_warning;
}

TEST(BuildGeometry, InwardCubeIsReportedAndStoredOutward) {
  ScratchDir dir;
  const Geometry g = build_geometry(one_part_model(dir.write("cube.obj", cube_obj(1.0, /*reversed=*/true))));
  EXPECT_EQ(g.open_edges, 0u);
  EXPECT_EQ(g.orientation, "inward");
  EXPECT_EQ(g.components[0].orientation, "inward");
  for (uint8_t s : g.two_sided) EXPECT_EQ(s, 0);
  expect_outward_and_consistent(g, Eigen::Vector3d(0.5, 0.5, 0.5));
}

TEST(BuildGeometry, OneReversedFaceIsMixedAndRepaired) {
  ScratchDir dir;
  std::string obj = cube_obj(1.0);
  const std::string top = "f 5 6 8 7\n";
  obj.replace(obj.find(top), top.size(), "f 7 8 6 5\n");
  const Geometry g = build_geometry(one_part_model(dir.write("cube.obj", obj)));
  EXPECT_EQ(g.open_edges, 0u);
  EXPECT_EQ(g.orientation, "mixed");
  for (uint8_t s : g.two_sided) EXPECT_EQ(s, 0);
  expect_outward_and_consistent(g, Eigen::Vector3d(0.5, 0.5, 0.5));
}

TEST(BuildGeometry, SquarePanelHasFourOpenEdges) {
  ScratchDir dir;
  const Geometry g = build_geometry(
      one_part_model(dir.write("panel.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")));
  EXPECT_EQ(g.size(), 2u);
  EXPECT_EQ(g.open_edges, 4u);
  EXPECT_EQ(g.nonmanifold_edges, 0u);
  EXPECT_EQ(g.orientation, "open");
  for (uint8_t s : g.two_sided) EXPECT_EQ(s, 1);
  // An open panel keeps the file's winding: counter-clockwise seen from +z.
  for (size_t t = 0; t < g.size(); ++t) EXPECT_NEAR(g.normal(t).z(), 1.0, 1e-15);
}

TEST(BuildGeometry, BowtieHasANonManifoldEdge) {
  // Three triangles share the edge (0,0,0)-(1,0,0); each has two more edges of its own.
  ScratchDir dir;
  const Geometry g = build_geometry(one_part_model(dir.write(
      "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")));
  EXPECT_EQ(g.size(), 3u);
  EXPECT_EQ(g.nonmanifold_edges, 1u);
  EXPECT_EQ(g.open_edges, 6u);
  EXPECT_EQ(g.orientation, "open");
}

TEST(BuildGeometry, DegenerateTrianglesAreDroppedAndCounted) {
  // A repeated index and a zero-area sliver on the cube's bottom edge (vertex 9 is the midpoint of 1-2).
  ScratchDir dir;
  const std::string obj = cube_obj(1.0) + "v 0.5 0 0\nf 1 1 2\nf 1 9 2\n";
  const Geometry g = build_geometry(one_part_model(dir.write("cube.obj", obj)));
  EXPECT_EQ(g.degenerate_dropped, 2u);
  EXPECT_EQ(g.components[0].degenerate_dropped, 2u);
  EXPECT_EQ(g.size(), 12u);
  EXPECT_EQ(g.open_edges, 0u);
  EXPECT_EQ(g.orientation, "outward");
}

TEST(BuildGeometry, AllDegenerateComponentIsAnError) {
  ScratchDir dir;
  const auto mesh = dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_THROW(build_geometry(one_part_model(mesh)), InputError);
}

// Where vertices (1,0,0) and (0,1,0) of one triangle end up after rotate_deg, translate and unit scale.
struct Placed {
  Eigen::Vector3d x, y;
};
Placed place(const ScratchDir& dir, const Eigen::Vector3d& deg,
             const Eigen::Vector3d& translate = Eigen::Vector3d::Zero(), double scale = 1.0) {
  const std::string e = std::to_string(1.0 / scale);
  const auto mesh = dir.write("tri.obj", "v 0 0 0\nv " + e + " 0 0\nv 0 " + e + " 0\nf 1 2 3\n");
  ModelSpec spec = one_part_model(mesh, scale);
  spec.components[0].rotate_deg = deg;
  spec.components[0].translate = translate;
  const Geometry g = build_geometry(spec);
  const auto& t = g.triangles[0];  // an open triangle keeps the file's winding (1, 2, 3)
  return {g.vertices[t[1]], g.vertices[t[2]]};
}

TEST(BuildGeometry, EulerAnglesRotateAboutXThenYThenZ) {
  ScratchDir dir;
  // Right-handed quarter turns: Rx(90) takes +y to +z; Ry(90) takes +z to +x and +x to -z; Rz(90) takes +x to +y.
  EXPECT_NEAR((place(dir, {90, 0, 0}).y - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  // X first: +y -> (Rx) +z -> (Ry) +x. Rotating about Y first would leave +y -> +z.
  EXPECT_NEAR((place(dir, {90, 90, 0}).y - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  // Y before Z: +x -> (Ry) -z -> (Rz) -z. Z first would give +x -> +y -> +y.
  EXPECT_NEAR((place(dir, {0, 90, 90}).x - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  // A non-quarter angle: Rz(30) takes +x to (cos 30, sin 30, 0).
  EXPECT_NEAR((place(dir, {0, 0, 30}).x - Eigen::Vector3d(std::sqrt(3.0) / 2, 0.5, 0)).norm(), 0.0, 1e-15);
}

TEST(BuildGeometry, ScaleThenRotateThenTranslateInMetres) {
  ScratchDir dir;
  // (1000 mm, 0, 0) -> 1 m -> Rz(90) -> (0, 1, 0) -> + (5, 0, 0) m; the translation is not scaled.
  EXPECT_NEAR((place(dir, {0, 0, 90}, {5, 0, 0}, 0.001).x - Eigen::Vector3d(5, 1, 0)).norm(), 0.0, 1e-12);
}

TEST(BuildGeometry, MaterialsBindByMeshMaterialName) {
  ScratchDir dir;
  const auto mesh = dir.write("two.obj",
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
  ModelSpec spec = one_part_model(mesh);
  for (const char* name : {"gold", "silver"}) {
    Material m;
    m.name = name;
    spec.materials.push_back(m);
  }
  spec.components[0].material_map = {{"a", "gold"}, {"zzz", "gold"}};
  spec.components[0].back_material = "silver";
  const Geometry g = build_geometry(spec);
  ASSERT_EQ(g.size(), 2u);
  // Triangle order within a component follows the mesh; find each by its material.
  int gold = -1, fallback = -1;
  for (int t = 0; t < 2; ++t) (g.front_material[t] == 1 ? gold : fallback) = t;
  ASSERT_GE(gold, 0);
  ASSERT_GE(fallback, 0);
  EXPECT_EQ(g.front_material[fallback], 0);  // "b" is not in the map: the default "m"
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(g.back_material(t), 2);  // silver
    EXPECT_EQ(g.two_sided[t], 1);
  }
  bool lists_b = false, lists_zzz = false;
  for (const auto& w : g.warnings) {
    lists_b = lists_b || w.find("'b'") != std::string::npos;
    lists_zzz = lists_zzz || w.find("'zzz'") != std::string::npos;
  }
  EXPECT_TRUE(lists_b);
  EXPECT_TRUE(lists_zzz);
}

TEST(BuildGeometry, UnknownMaterialIsAnInputError) {
  ScratchDir dir;
  ModelSpec spec = one_part_model(dir.write("cube.obj", cube_obj(1.0)));
  spec.components[0].material_map = {{"", "gold"}};
  EXPECT_THROW(build_geometry(spec), InputError);
  spec.components[0].material_map.clear();
  spec.components[0].back_material = "nope";
  EXPECT_THROW(build_geometry(spec), InputError);
}

TEST(BuildGeometry, ComponentsAreContiguous) {
  ScratchDir dir;
  ModelSpec spec = one_part_model(dir.write("cube.obj", cube_obj(1.0)));
  ComponentSpec panel = spec.components[0];
  panel.name = "panel";
  panel.mesh = dir.write("panel.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  panel.translate = {0, 0, 3};
  spec.components.push_back(panel);
  const Geometry g = build_geometry(spec);
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_EQ(g.components[0].first_triangle, 0u);
  EXPECT_EQ(g.components[0].triangle_count, 12u);
  EXPECT_EQ(g.components[1].first_triangle, 12u);
  EXPECT_EQ(g.components[1].triangle_count, 2u);
  EXPECT_NEAR(g.components[1].area, 1.0, 1e-12);
  for (size_t t = 0; t < g.size(); ++t) EXPECT_EQ(g.component(t), t < 12 ? 0u : 1u);
  EXPECT_EQ(g.components[1].orientation, "open");
  EXPECT_EQ(g.orientation, "open");
  EXPECT_EQ(g.open_edges, 4u);
}

TEST(BuildGeometry, LroBusKeepsItsAreaAndTriangleCount) {
  // Reference count and area (tests/data/README.md); only (near-)zero-area triangles may be dropped.
  const Geometry g = build_geometry(one_part_model(kData / "lro" / "bus.obj"));
  EXPECT_EQ(g.size() + g.degenerate_dropped, 5362u);
  EXPECT_NEAR(g.total_area(), 41.2305, 1e-4 * 41.2305);
  EXPECT_EQ(g.units_warning, "");
}

TEST(BuildGeometry, AquariusTrianglesAreAllAccountedFor) {
  const Geometry g = build_geometry(one_part_model(kData / "aquarius" / "Aquarius_A.glb"));
  EXPECT_EQ(g.size() + g.degenerate_dropped, 121163u);
}

TEST(WeldVertices, NeighbouringCellsAreSearched) {
  const double tol = 1e-6;
  // Vertices 1 and 2 are 2e-10 apart but in different grid cells (x / tol = 1.9999 and 2.0001).
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1.9999e-6, 0, 0}, {2.0001e-6, 0, 0}, {5e-6, 0, 0}};
  const auto w = checks::weld_vertices(v, tol);
  EXPECT_EQ(w, (std::vector<uint32_t>{0, 1, 1, 3}));
  EXPECT_EQ(checks::weld_vertices(v, 0.0), (std::vector<uint32_t>{0, 1, 2, 3}));
  const std::vector<Eigen::Vector3d> same = {{1, 2, 3}, {1, 2, 3}};
  EXPECT_EQ(checks::weld_vertices(same, 0.0), (std::vector<uint32_t>{0, 0}));
}

TEST(UnitsWarning, Thresholds) {
  EXPECT_EQ(checks::units_warning(1.0), "");
  EXPECT_EQ(checks::units_warning(199.0), "");
  EXPECT_NE(checks::units_warning(201.0), "");
  EXPECT_NE(checks::units_warning(0.009), "");
}

}  // namespace
}  // namespace facetray
