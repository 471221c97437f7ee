// `facetray inspect` and `solve` on a STEP model (docs/step-iges.md): the unit-conversion line, the parts with
// their triangles and materials, the JSON keys, and the tessellation term of the solve's error block. Without
// OpenCASCADE: the refusal, exit status 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/scratch_dir.hpp"
#include "tests/run_cli.hpp"

#ifdef FACETRAY_TEST_OCCT
#include "tests/cad_test_files.hpp"
#endif

namespace fs = std::filesystem;
using facetray::test::quoted;
using facetray::test::run_facetray;

namespace {

class InspectCad : public facetray::test::ScratchDirTest {
 protected:
  InspectCad() : ScratchDirTest("inspect-cad") {}
  // A model in metres around sat.step (millimetres): exact name, glob and colour keys.
  fs::path model() {
    return write("sat.toml",
                 "name = \"cad\"\nunits = \"m\"\n[materials.mli]\ndiffuse = 0.5\n[materials.cells]\nspecular = 0.1\n"
                 "[materials.tank]\ndiffuse = 0.2\n[materials.other]\n[[components]]\nname = \"sat\"\n"
                 "mesh = \"sat.step\"\nmaterial = \"other\"\ntessellation = { linear = 0.001, angular = 0.3 }\n"
                 "materials = { \"Bus\" = \"mli\", \"W*\" = \"cells\", \"#0000FF\" = \"tank\" }\n");
  }
};

#ifndef FACETRAY_TEST_OCCT

TEST_F(InspectCad, WithoutOpenCascadeStepIsRefused) {
  write("sat.step", "ISO-10303-21;\n");
  const auto r = run_facetray("inspect " + quoted(model()));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("sat.step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("built without OpenCASCADE"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

#else

namespace cad = facetray::test::cad;
constexpr double kPi = 3.14159265358979323846;

TEST_F(InspectCad, ListsPartsUnitsAndMaterials) {
  cad::write(dir_ / "sat.step",
             {{"Bus", cad::box(1000, 1000, 1000), cad::Rgb{1, 0, 0}, cad::translation(0, 0, 0), std::nullopt},
              {"Wing", cad::box(2000, 10, 1000), std::nullopt, cad::translation(0, 2000, 0), std::nullopt},
              {"Tank", cad::sphere(200), cad::Rgb{0, 0, 1}, cad::translation(0, -1000, 0), std::nullopt}},
             "MM");
  const auto text = run_facetray("inspect --no-rays " + quoted(model()));
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("STEP length unit: mm, converted to the model's m"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("tessellation linear 0.001 m, angular 0.3 rad"), std::string::npos) << text.out;
  for (const char* line : {"Bus", "Wing", "Tank", "#FF0000", "#0000FF"})
    EXPECT_NE(text.out.find(line), std::string::npos) << line << "\n" << text.out;

  const auto js = run_facetray("inspect --no-rays --json " + quoted(model()));
  ASSERT_EQ(js.status, 0) << js.err;
  const auto j = nlohmann::json::parse(js.out);
  const auto& c = j["components"][0]["cad"];
  EXPECT_EQ(c["format"], "STEP");
  EXPECT_EQ(c["file_unit"], "mm");
  EXPECT_DOUBLE_EQ(c["file_unit_scale"].get<double>(), 1e-3);
  EXPECT_EQ(c["model_units"], "m");
  EXPECT_DOUBLE_EQ(c["tessellation"]["linear"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(c["tessellation"]["angular"].get<double>(), 0.3);
  ASSERT_EQ(c["parts"].size(), 3u);
  // Boxes are two triangles per face; the sphere's B-rep area is 4 pi R^2 and its triangles lose a little of it.
  EXPECT_EQ(c["parts"][0]["name"], "Bus");
  EXPECT_EQ(c["parts"][0]["colour"], "#FF0000");
  EXPECT_EQ(c["parts"][0]["triangles"].get<int>(), 12);
  EXPECT_EQ(c["parts"][0]["material"], "mli");
  EXPECT_EQ(c["parts"][1]["name"], "Wing");
  EXPECT_TRUE(c["parts"][1]["colour"].is_null());
  EXPECT_EQ(c["parts"][1]["triangles"].get<int>(), 12);
  EXPECT_EQ(c["parts"][1]["material"], "cells");
  EXPECT_EQ(c["parts"][2]["name"], "Tank");
  EXPECT_EQ(c["parts"][2]["material"], "tank");
  const double tank = 4 * kPi * 0.2 * 0.2;
  EXPECT_NEAR(c["parts"][2]["brep_area"].get<double>(), tank, 1e-7 * tank);
  const double tank_mesh = c["parts"][2]["mesh_area"].get<double>();
  EXPECT_LT(tank_mesh, tank);
  EXPECT_GT(tank_mesh, tank * (1 - 2 * 0.001 / 0.2));
  EXPECT_NEAR(j["area"].get<double>(), 6.0 + 2 * (2 * 0.01 + 0.01 * 1 + 1 * 2) + tank_mesh, 1e-9);
  EXPECT_NEAR(j["tessellation_area"].get<double>(), tank - tank_mesh, 1e-9);
  EXPECT_EQ(j["materials"]["mli"].get<int>(), 12);
  EXPECT_EQ(j["materials"]["cells"].get<int>(), 12);
  EXPECT_EQ(j["materials"]["other"].get<int>(), 0);

  // The solve's error block carries the same area change.
  const auto s = run_facetray("solve --json --dir 1,0,0 " + quoted(model()));
  ASSERT_EQ(s.status, 0) << s.err;
  const auto e = nlohmann::json::parse(s.out)["results"][0]["error"];
  EXPECT_NEAR(e["tessellation_area"].get<double>(), tank - tank_mesh, 1e-9);
  EXPECT_GE(e["srp_force"].get<double>(), e["tessellation_area"].get<double>());
}

TEST_F(InspectCad, OtherMeshesKeepTheirOutput) {
  write("cube.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const auto js = run_facetray("inspect --no-rays --json " + quoted(dir_ / "cube.obj"));
  ASSERT_EQ(js.status, 0) << js.err;
  const auto j = nlohmann::json::parse(js.out);
  EXPECT_FALSE(j.contains("tessellation_area"));
  EXPECT_FALSE(j["components"][0].contains("cad"));
  const auto text = run_facetray("inspect --no-rays " + quoted(dir_ / "cube.obj"));
  EXPECT_EQ(text.out.find("cad "), std::string::npos) << text.out;
  const auto s = run_facetray("solve --json --dir 1,0,0 " + quoted(dir_ / "cube.obj"));
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["results"][0]["error"]["tessellation_area"].get<double>(), 0.0);
}

TEST_F(InspectCad, CorruptStepExitsWithStatus2) {
  write("sat.step", "definitely not ISO 10303-21\n");
  const auto r = run_facetray("inspect " + quoted(model()));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("sat.step"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");  // OpenCASCADE's own messages stay off stdout
}

#endif  // FACETRAY_TEST_OCCT

}  // namespace
