// Coincident-face detection (geometry/coincident_faces.hpp): the counts are geometry, worked out by hand from
// how each test mesh is triangulated.
#include <gtest/gtest.h>

#include "geometry/coincident_faces.hpp"
#include "geometry/geometry.hpp"
#include "mesh_test_util.hpp"

using namespace facetray;
using facetray::test::cube_obj;
using facetray::test::one_part_model;
using facetray::test::ScratchDir;

namespace {

// Unit square z = z0, split along (0,0)-(1,1) or, with `other`, along (1,0)-(0,1).
std::string square(double z0, bool other = false, int base = 0) {
  const std::string z = std::to_string(z0);
  std::string s = "v 0 0 " + z + "\nv 1 0 " + z + "\nv 1 1 " + z + "\nv 0 1 " + z + "\n";
  auto f = [&](int a, int b, int c) {
    return "f " + std::to_string(base + a) + " " + std::to_string(base + b) + " " + std::to_string(base + c) + "\n";
  };
  return s + (other ? f(1, 2, 4) + f(2, 3, 4) : f(1, 2, 3) + f(1, 3, 4));
}

ModelSpec two_parts(const ScratchDir& dir, const std::string& a, const std::string& b) {
  ModelSpec spec = one_part_model(dir.write("a.obj", a));
  ComponentSpec c = spec.components[0];
  c.name = "second";
  c.mesh = dir.write("b.obj", b);
  spec.components.push_back(c);
  return spec;
}

}  // namespace

TEST(CoincidentFaces, AdjacentTrianglesAndSeparatePlanesAreNotCoincident) {
  ScratchDir dir;
  const Geometry g = build_geometry(one_part_model(dir.write("p.obj", square(0) + square(0.001, false, 4))));
  const CoincidenceReport r = find_coincident_faces(g);
  EXPECT_EQ(r.pairs, 0u);  // the diagonal is shared, not overlapped; 1 mm apart is another plane
  EXPECT_EQ(r.components[0].shells, 2u);
  EXPECT_EQ(r.components[0].duplicated_shells, 0u);
}

TEST(CoincidentFaces, CopiesInOneComponent) {
  ScratchDir dir;
  // Same split: each triangle overlaps its copy only (2 pairs). Other split: each overlaps both (4 pairs).
  const Geometry same = build_geometry(one_part_model(dir.write("s.obj", square(0) + square(0, false, 4))));
  const CoincidenceReport rs = find_coincident_faces(same);
  EXPECT_EQ(rs.pairs, 2u);
  EXPECT_EQ(rs.components[0].coincident_pairs, 2u);
  EXPECT_EQ(rs.components[0].cross_component_pairs, 0u);
  EXPECT_NEAR(rs.components[0].coincident_area, 2.0, 1e-12);  // both copies wholly covered
  const Geometry other = build_geometry(one_part_model(dir.write("o.obj", square(0) + square(0, true, 4))));
  EXPECT_EQ(find_coincident_faces(other).pairs, 4u);
}

TEST(CoincidentFaces, DuplicatedShellsAcrossComponentsAndBackToBack) {
  ScratchDir dir;
  const Geometry g = build_geometry(two_parts(dir, cube_obj(1.0), cube_obj(1.0)));
  const CoincidenceReport r = find_coincident_faces(g);
  EXPECT_EQ(r.pairs, 12u);  // 6 quads x 2 triangles, the same split in both
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(r.components[c].coincident_pairs, 12u);
    EXPECT_EQ(r.components[c].cross_component_pairs, 12u);
    EXPECT_EQ(r.components[c].opposed_pairs, 0u);
    EXPECT_EQ(r.components[c].duplicated_shells, 1u);
    EXPECT_NEAR(r.components[c].coincident_area, 6.0, 1e-12);
  }
  // A cube and the cube's wall z = 0 as a separate panel facing +z: back to back with the cube's -z face.
  const Geometry w = build_geometry(two_parts(dir, cube_obj(1.0), square(0)));
  const CoincidenceReport rw = find_coincident_faces(w);
  EXPECT_EQ(rw.components[1].coincident_pairs, rw.components[1].opposed_pairs);
  EXPECT_GE(rw.components[1].coincident_pairs, 2u);
  EXPECT_EQ(rw.components[1].duplicated_shells, 1u);
  EXPECT_EQ(rw.components[0].duplicated_shells, 0u);  // one face of six is covered, not the shell
}

TEST(CoincidentFaces, PartialOverlapCountsItsArea) {
  ScratchDir dir;
  // A 1 x 1 square and a copy moved by 0.5 in x: each triangle pair overlap adds up to 0.5 m^2 per square.
  std::string moved = "v 0.5 0 0\nv 1.5 0 0\nv 1.5 1 0\nv 0.5 1 0\nf 5 6 7\nf 5 7 8\n";
  const Geometry g = build_geometry(one_part_model(dir.write("m.obj", square(0) + moved)));
  const CoincidenceReport r = find_coincident_faces(g);
  EXPECT_NEAR(r.components[0].coincident_area, 1.0, 1e-9);  // 0.5 of each square covered
  EXPECT_EQ(r.components[0].duplicated_shells, 0u);
}
