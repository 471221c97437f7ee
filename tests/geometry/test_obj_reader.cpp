// facetray's own OBJ reader (geometry/obj_reader.cpp) through read_mesh: polygon splitting checked against
// shoelace areas, index rules of the OBJ specification (negative = relative, forward references), ignored lines.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "geometry/error.hpp"
#include "geometry/mesh.hpp"
#include "tests/geometry/mesh_test_util.hpp"

namespace facetray {
namespace {

using facetray::test::ScratchDir;

// Sum of triangle areas, and whether every triangle faces +z (the winding of a counter-clockwise polygon in z=0).
struct Area {
  double total = 0.0;
  bool all_up = true;
};
Area area_up(const RawMesh& m) {
  Area a;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    a.total += 0.5 * n.norm();
    a.all_up = a.all_up && n.z() > 0.0;
  }
  return a;
}

TEST(ObjReader, ConcaveQuadIsSplitAtItsConcaveCorner) {
  // Dart (4,0) (1,1) (0,4) (0,0), counter-clockwise, concave at (1,1): shoelace area 4. A fan from the first
  // corner would give areas 4 + 8 with one triangle facing -z.
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("dart.obj", "v 4 0 0\nv 1 1 0\nv 0 4 0\nv 0 0 0\nf 1 2 3 4\n"));
  ASSERT_EQ(m.triangles.size(), 2u);
  const Area a = area_up(m);
  EXPECT_NEAR(a.total, 4.0, 1e-12);
  EXPECT_TRUE(a.all_up);
}

TEST(ObjReader, ConcaveHexagonIsEarClipped) {
  // L shape (2,1) (1,1) (1,2) (0,2) (0,0) (2,0), counter-clockwise: shoelace area 3, n - 2 = 4 triangles.
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write(
      "ell.obj", "v 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nf 1 2 3 4 5 6\n"));
  ASSERT_EQ(m.triangles.size(), 4u);
  const Area a = area_up(m);
  EXPECT_NEAR(a.total, 3.0, 1e-12);
  EXPECT_TRUE(a.all_up);
}

TEST(ObjReader, NegativeIndicesAndForwardReferences) {
  // OBJ specification: -1 is the last vertex read so far; a positive index may name a vertex defined later.
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("idx.obj",
                                        "f 1 2 3\n"
                                        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                        "f -3 -2 -1\n"));
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.triangles[0], m.triangles[1]);
  EXPECT_NEAR(area_up(m).total, 1.0, 1e-12);
}

TEST(ObjReader, ContinuationCommentsAndCornersWithTextureAndNormal) {
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("cont.obj",
                                        "# a comment\nv 0 0 0\nv 1 0 0 # trailing comment\nv 0 1 0\n"
                                        "vt 0 0\nvn 0 0 1\ng panel\ns off\n"
                                        "f 1/1/1 2//1 \\\n 3/1\n"));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_NEAR(area_up(m).total, 0.5, 1e-12);
}

TEST(ObjReader, PointsAndLinesAreCountedInOneWarning) {
  // `l 1 2 3` is two segments, `p 1 2` two points, `f 1 2` one line: 5 primitives.
  ScratchDir dir;
  const RawMesh m =
      read_mesh(dir.write("pl.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2 3\np 1 2\nf 1 2\n"));
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("5 point/line primitive(s) ignored"), std::string::npos) << m.warnings[0];
}

TEST(ObjReader, UsemtlNamesTheFollowingFaces) {
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("mtl.obj",
                                        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                        "f 1 2 3\nusemtl gold foil\nf 1 2 3\nusemtl DefaultMaterial\nf 1 2 3\n"));
  ASSERT_EQ(m.triangles.size(), 3u);
  auto name = [&](size_t t) { return m.material_names[static_cast<size_t>(m.triangle_material[t])]; };
  EXPECT_EQ(name(0), "");
  EXPECT_EQ(name(1), "gold foil");  // the rest of the line, as assimp reads it
  EXPECT_EQ(name(2), "");
}

TEST(ObjReader, UnusedVerticesAreDroppedEvenIfNotFinite) {
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("unused.obj", "v nan 0 0\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 2 3 4\n"));
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_NEAR(area_up(m).total, 0.5, 1e-12);
}

TEST(ObjReader, HomogeneousCoordinateIsDividedOut) {
  ScratchDir dir;
  const RawMesh m = read_mesh(dir.write("w.obj", "v 0 0 0 2\nv 2 0 0 2\nv 0 2 0 2\nf 1 2 3\n"));
  EXPECT_NEAR(area_up(m).total, 0.5, 1e-12);  // (0,0,0) (1,0,0) (0,1,0)
}

void expect_error(const std::filesystem::path& path, const std::string& fragment) {
  try {
    read_mesh(path);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ObjReaderErrors, IndexZeroNamesItsLine) {
  ScratchDir dir;
  expect_error(dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
               "zero.obj:4: triangle 0: vertex index 0 out of range (the file has 3 vertices)");
}

TEST(ObjReaderErrors, NegativeIndexBeforeTheFirstVertex) {
  ScratchDir dir;
  expect_error(dir.write("neg.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"),
               "neg.obj:3: triangle 0: vertex index -3 out of range");
}

TEST(ObjReaderErrors, BadNumbersNameTheirLine) {
  ScratchDir dir;
  expect_error(dir.write("x.obj", "v 0 0 0\nv 1 zero 0\n"), "x.obj:2: cannot read vertex coordinate 'zero'");
  expect_error(dir.write("two.obj", "v 0 0\n"), "two.obj:1: vertex: expected x y z");
  expect_error(dir.write("face.obj", "v 0 0 0\nf 1 a 1\n"), "face.obj:2: face: cannot read vertex index 'a'");
  expect_error(dir.write("w0.obj", "v 1 1 1 0\n"), "w0.obj:1: vertex: homogeneous coordinate w is 0");
}

}  // namespace
}  // namespace facetray
