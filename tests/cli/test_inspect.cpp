// `facetray inspect`: exit status and message for a missing mesh; JSON and text for good ones, checked against
// known geometry (a 1 m cube written in mm: 12 triangles, 6 m^2) and the LRO bus reference count.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/scratch_dir.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

using Output = facetray::test::CliRun;

// bbox [[min], [max]] equals the expected corners to round-off.
void expect_bbox(const nlohmann::json& bbox, const std::array<double, 6>& expected) {
  ASSERT_EQ(bbox.size(), 2u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(bbox[k / 3][k % 3].get<double>(), expected[k], 1e-12) << bbox.dump();
}

class InspectCli : public facetray::test::ScratchDirTest {
 protected:
  InspectCli() : ScratchDirTest("inspect") {}
  // Cube [0, e]^3 of six outward-wound quads.
  fs::path cube(const std::string& name, double e) {
    std::string s;
    for (int i = 0; i < 8; ++i)
      s += "v " + std::to_string(i & 1 ? e : 0.0) + " " + std::to_string(i & 2 ? e : 0.0) + " " +
           std::to_string(i & 4 ? e : 0.0) + "\n";
    s += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    return write(name, s);
  }
};

TEST_F(InspectCli, MissingMeshExitsWithStatus2AndNamesTheFile) {
  const Output r = facetray::test::run_facetray("inspect '" + (dir_ / "nowhere.obj").string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("nowhere.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(InspectCli, MissingMeshInsideAModelExitsWithStatus2) {
  const auto model = write("m.toml",
                           "name = \"x\"\n[materials.m]\ndiffuse = 0.5\n"
                           "[[components]]\nname = \"bus\"\nmesh = \"gone.obj\"\nmaterial = \"m\"\n");
  const Output r = facetray::test::run_facetray("inspect '" + model.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("gone.obj"), std::string::npos) << r.err;
}

TEST_F(InspectCli, GarbageMeshExitsWithStatus2) {
  const auto junk = write("junk.obj", "this is not a mesh\n");
  const Output r = facetray::test::run_facetray("inspect '" + junk.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("junk.obj"), std::string::npos) << r.err;
}

TEST_F(InspectCli, JsonForABareMesh) {
  const Output r = facetray::test::run_facetray("inspect --json '" + cube("cube.obj", 1.0).string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("triangles").get<int>(), 12);
  EXPECT_NEAR(j.at("area").get<double>(), 6.0, 1e-12);
  EXPECT_EQ(j.at("orientation"), "outward");
  EXPECT_EQ(j.at("open_edges").get<int>(), 0);
  EXPECT_EQ(j.at("nonmanifold_edges").get<int>(), 0);
  EXPECT_EQ(j.at("degenerate_dropped").get<int>(), 0);
  EXPECT_TRUE(j.at("units_warning").is_null());
  EXPECT_TRUE(j.at("warnings").is_array());
  expect_bbox(j.at("bbox"), {0, 0, 0, 1, 1, 1});
  ASSERT_EQ(j.at("components").size(), 1u);
  EXPECT_EQ(j.at("components")[0].at("triangles").get<int>(), 12);
  EXPECT_EQ(j.at("components")[0].at("orientation"), "outward");
  EXPECT_EQ(j.at("reference_point"), nlohmann::json::parse("[0, 0, 0]"));
  // Every triangle carries some material.
  int total = 0;
  for (const auto& [name, n] : j.at("materials").items()) total += n.get<int>();
  EXPECT_EQ(total, 12);
}

TEST_F(InspectCli, JsonForAMillimetreModel) {
  cube("cube_mm.obj", 1000.0);
  const auto model = write("mm.toml",
                           "name = \"mm\"\nunits = \"mm\"\nreference_point = [500.0, 0.0, 0.0]\n"
                           "[materials.paint]\ndiffuse = 0.5\n"
                           "[[components]]\nname = \"box\"\nmesh = \"cube_mm.obj\"\nmaterial = \"paint\"\n"
                           "translate = [0.0, 0.0, 2000.0]\n");
  const Output r = facetray::test::run_facetray("inspect --json '" + model.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("name"), "mm");
  EXPECT_EQ(j.at("units"), "mm");
  EXPECT_NEAR(j.at("area").get<double>(), 6.0, 1e-12);  // (1000 mm)^2 * 6 faces
  expect_bbox(j.at("bbox"), {0, 0, 2, 1, 1, 3});
  EXPECT_NEAR(j.at("reference_point")[0].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(j.at("materials").at("paint").get<int>(), 12);
  EXPECT_TRUE(j.at("units_warning").is_null());
}

TEST_F(InspectCli, LroBusJsonCountsAndWarnsAboutTheMissingMtl) {
  const fs::path bus = fs::path(FACETRAY_TEST_DATA) / "lro" / "bus.obj";
  const Output r = facetray::test::run_facetray("inspect --json '" + bus.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // 5,362 triangles after fan triangulation (tests/data/README.md); dropped ones are accounted for.
  EXPECT_EQ(j.at("triangles").get<int>() + j.at("degenerate_dropped").get<int>(), 5362);
  EXPECT_NEAR(j.at("area").get<double>(), 41.2305, 1e-4 * 41.2305);
  bool mtl = false;
  for (const auto& w : j.at("warnings")) mtl = mtl || w.get<std::string>().find("bus.mtl") != std::string::npos;
  EXPECT_TRUE(mtl) << j.at("warnings").dump();
}

TEST_F(InspectCli, TextOutput) {
  const Output r = facetray::test::run_facetray("inspect '" + cube("cube.obj", 1.0).string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("triangles   12 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("orientation outward"), std::string::npos) << r.out;
}

}  // namespace

// Two coincident copies of a unit cube as two components: 12 overlapping triangle pairs (same split), each
// cube one duplicated shell; a ray along +x crosses 2 faces of each copy, so every stack holds at least 4.
TEST_F(InspectCli, ReportsCoincidentFacesDuplicatedShellsAndStackDepth) {
  cube("a.obj", 1.0);
  cube("b.obj", 1.0);
  const fs::path model = write("twin.toml",
                               "name = \"twin\"\nunits = \"m\"\n[materials.m]\nspecular = 0\ndiffuse = 0\n"
                               "[[components]]\nname = \"a\"\nmesh = \"a.obj\"\nmaterial = \"m\"\n"
                               "[[components]]\nname = \"b\"\nmesh = \"b.obj\"\nmaterial = \"m\"\n");
  const Output r = facetray::test::run_facetray("inspect --json '" + model.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["coincident_pairs"].get<int>(), 12);
  EXPECT_GE(j["stack_survey"]["deepest_stack"].get<int>(), 4);
  for (const auto& c : j["components"]) {
    EXPECT_EQ(c["shells"].get<int>(), 1);
    EXPECT_EQ(c["duplicated_shells"].get<int>(), 1);
    EXPECT_EQ(c["coincident_pairs_with_other_components"].get<int>(), 12);
    EXPECT_NEAR(c["coincident_area"].get<double>(), 6.0, 1e-9);
    EXPECT_GE(c["deepest_stack"].get<int>(), 2);
  }
}

// The real meshes: Aquarius's stacks are deep (the 16-hit cap this report was made to find), and LRO's three
// parts each get their survey. Lower bounds only: no third party counted these.
TEST_F(InspectCli, RealMeshesReportTheirStacks) {
  const Output a = facetray::test::run_facetray("inspect --json '" + std::string(FACETRAY_TEST_DATA) +
                                                "/aquarius/Aquarius_A.glb'");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_GT(ja["stack_survey"]["deepest_stack"].get<int>(), 16);
  EXPECT_GT(ja["coincident_pairs"].get<int>(), 0);
  EXPECT_GT(ja["components"][0]["duplicated_shells"].get<int>(), 0);
  // LRO as its three parts: each part's survey and checks, the model's the maximum and the sums of its parts.
  std::string toml = "name = \"lro\"\nunits = \"m\"\n[materials.m]\nspecular = 0.1\ndiffuse = 0.5\n";
  for (const char* part : {"bus", "SA", "HGA"})
    toml += std::string("[[components]]\nname = \"") + part + "\"\nmesh = \"" + FACETRAY_TEST_DATA + "/lro/" + part +
            ".obj\"\nmaterial = \"m\"\n";
  const Output l = facetray::test::run_facetray("inspect --json '" + write("lro.toml", toml).string() + "'");
  ASSERT_EQ(l.status, 0) << l.err;
  const auto jl = nlohmann::json::parse(l.out);
  ASSERT_EQ(jl["components"].size(), 3u);
  int deepest = 0, open_edges = 0, pairs = 0;
  for (const auto& c : jl["components"]) {
    EXPECT_GE(c["deepest_stack"].get<int>(), 2) << c["name"];  // open parts: a ray meets both faces of a panel
    deepest = std::max(deepest, c["deepest_stack"].get<int>());
    open_edges += c["open_edges"].get<int>();
    pairs += c["coincident_pairs"].get<int>();
  }
  EXPECT_GE(jl["stack_survey"]["deepest_stack"].get<int>(), deepest);
  EXPECT_EQ(open_edges, jl["open_edges"].get<int>());
  EXPECT_GE(pairs, jl["coincident_pairs"].get<int>());  // a pair across two parts is counted in both
}
