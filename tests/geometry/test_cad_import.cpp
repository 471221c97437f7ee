// STEP and IGES import (docs/step-iges.md) on files OpenCASCADE writes here: names, analytic areas (box, cylinder,
// sphere), materials by exact name, glob and colour, assembly placements, unit conversion, and the errors.
// Without OpenCASCADE only the refusal is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "geometry/cad_import.hpp"
#include "geometry/geometry.hpp"
#include "geometry/mesh.hpp"
#include "tables/input_error.hpp"
#include "tests/geometry/mesh_test_util.hpp"

#ifdef FACETRAY_TEST_OCCT
#include <BRepBuilderAPI_MakeVertex.hxx>

#include "tests/cad_test_files.hpp"
#endif

namespace facetray {
namespace {

using facetray::test::ScratchDir;

// Expects `f` to throw InputError whose message contains every fragment.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

#ifndef FACETRAY_TEST_OCCT

TEST(CadImport, WithoutOpenCascadeStepIsRefusedClearly) {
  ScratchDir dir;
  const auto step = dir.write("sat.step", "ISO-10303-21;\n");
  EXPECT_FALSE(cad_import_available());
  expect_input_error([&] { read_mesh(step); }, {"sat.step", "built without OpenCASCADE", "libocct-data-exchange-dev"});
}

#else

namespace cad = facetray::test::cad;
constexpr double kPi = 3.14159265358979323846;

// Triangle area per model material name, from the traced geometry (each part below gets its own material).
std::map<std::string, double> area_by_material(const Geometry& g) {
  std::map<std::string, double> out;
  for (size_t t = 0; t < g.size(); ++t) out[g.spec.materials[g.front_material[t]].name] += g.area(t);
  return out;
}

const CadPart* find_part(const CadReport& r, const std::string& name) {
  for (const auto& p : r.parts)
    if (p.name == name) return &p;
  return nullptr;
}

// Inscribed tessellations lose area: for a chord deflection d on radius r, under d / (3 r) of a cylinder's side,
// 4 d / (3 r) of a flat disc, about d / r of a sphere. Twice the worst of these bounds every curved part below.
double curved_bound(double deflection, double radius) { return 2.0 * 4.0 / 3.0 * deflection / radius; }

const char* kMaterials =
    "[materials.mli]\ndiffuse = 0.5\n[materials.cells]\nspecular = 0.1\n[materials.tank]\ndiffuse = 0.2\n"
    "[materials.boom]\n[materials.other]\n";

// A bus (box), a boom (cylinder), a tank (sphere) and a solar panel (box) in millimetres, placed apart.
std::vector<cad::Part> sample_parts() {
  return {{"Bus", cad::box(400, 500, 600), cad::Rgb{1, 0, 0}, cad::translation(0, 0, 0), std::nullopt},
          {"Boom", cad::cylinder(50, 800), cad::Rgb{0.5, 0.5, 0.5}, cad::translation(1000, 0, 0), std::nullopt},
          {"Tank", cad::sphere(200), cad::Rgb{0, 0, 1}, cad::translation(0, 2000, 0), std::nullopt},
          {"SolarPanel", cad::box(1000, 10, 500), std::nullopt, cad::translation(0, -2000, 0), std::nullopt}};
}

TEST(CadImport, StepPartsKeepNamesAnalyticAreasAndMaterials) {
  ScratchDir dir;
  cad::write(dir.path() / "sat.step", sample_parts(), "MM");
  const double linear = 0.5;  // mm, the model's units
  const auto model = dir.write(
      "sat.toml", std::string("units = \"mm\"\n") + kMaterials +
                      "[[components]]\nname = \"sat\"\nmesh = \"sat.step\"\nmaterial = \"other\"\n"
                      "tessellation = { linear = 0.5, angular = 0.5 }\n"
                      "materials = { \"Bus\" = \"mli\", \"Sol*\" = \"cells\", \"#0000FF\" = \"tank\", "
                      "\"B??m\" = \"boom\" }\n");
  const Geometry g = load_geometry(model);
  ASSERT_EQ(g.components.size(), 1u);
  ASSERT_TRUE(g.components[0].cad.has_value());
  const CadReport& r = *g.components[0].cad;
  EXPECT_EQ(r.format, "STEP");
  EXPECT_EQ(r.file_unit, "mm");
  EXPECT_DOUBLE_EQ(r.file_unit_scale, 1e-3);
  EXPECT_EQ(r.model_units, "mm");
  EXPECT_NEAR(r.linear, linear * 1e-3, 1e-15);  // stored in metres
  EXPECT_DOUBLE_EQ(r.angular, 0.5);

  // Names and materials: exact name, glob, colour, a glob with '?'.
  ASSERT_EQ(r.parts.size(), 4u);
  const std::map<std::string, std::pair<std::string, std::string>> expected = {
      {"Bus", {"#FF0000", "mli"}}, {"Boom", {"#808080", "boom"}}, {"Tank", {"#0000FF", "tank"}},
      {"SolarPanel", {"", "cells"}}};
  for (const auto& [name, cm] : expected) {
    const CadPart* p = find_part(r, name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->colour, cm.first) << name;
    EXPECT_EQ(p->material, cm.second) << name;
    EXPECT_GT(p->kept_triangles, 0u) << name;
  }

  // Areas in m^2 against the closed forms: planar boxes exactly, curved parts within the deflection bound.
  const double bus = 2 * (0.4 * 0.5 + 0.5 * 0.6 + 0.6 * 0.4), panel = 2 * (1.0 * 0.01 + 0.01 * 0.5 + 0.5 * 1.0);
  const double boom = 2 * kPi * 0.05 * 0.8 + 2 * kPi * 0.05 * 0.05, tank = 4 * kPi * 0.2 * 0.2;
  const auto areas = area_by_material(g);
  EXPECT_NEAR(areas.at("mli"), bus, 1e-9 * bus);
  EXPECT_NEAR(areas.at("cells"), panel, 1e-9 * panel);
  EXPECT_LT(areas.at("boom"), boom);  // inscribed
  EXPECT_NEAR(areas.at("boom"), boom, curved_bound(0.5e-3, 0.05) * boom);
  EXPECT_LT(areas.at("tank"), tank);
  EXPECT_NEAR(areas.at("tank"), tank, curved_bound(0.5e-3, 0.2) * tank);
  EXPECT_EQ(areas.count("other"), 0u);
  // The B-rep areas are the closed forms; the reported area change is what the triangles lost.
  EXPECT_NEAR(find_part(r, "Boom")->brep_area, boom, 1e-7 * boom);
  EXPECT_NEAR(find_part(r, "Tank")->brep_area, tank, 1e-7 * tank);
  const double lost = (boom - areas.at("boom")) + (tank - areas.at("tank"));
  EXPECT_NEAR(g.tessellation_area, lost, 1e-6 * lost + 1e-12);
  EXPECT_GT(g.tessellation_area, 0.0);
  // Closed solids come out closed and wound outward.
  EXPECT_EQ(g.open_edges, 0u);
  EXPECT_EQ(g.orientation, "outward");
}

TEST(CadImport, FaceColourAndPrecedenceRules) {
  ScratchDir dir;
  // A box whose first face has a colour of its own: that face is its own slot, matched by colour.
  cad::write(dir.path() / "p.stp",
             {{"MLI-blanket", cad::box(1000, 1000, 1000), cad::Rgb{1, 1, 1}, cad::translation(0, 0, 0),
               cad::Rgb{0, 1, 0}}},
             "MM");
  auto load = [&](const std::string& map) {
    return load_geometry(dir.write("p.toml", std::string("units = \"m\"\n") + kMaterials +
                                                 "[[components]]\nname = \"p\"\nmesh = \"p.stp\"\n"
                                                 "material = \"other\"\nmaterials = " + map + "\n"));
  };
  {
    // An exact name beats colours and globs: every face takes it, the green one too.
    const Geometry g = load("{ \"MLI*\" = \"cells\", \"#00ff00\" = \"tank\", \"MLI-blanket\" = \"mli\" }");
    const auto areas = area_by_material(g);
    EXPECT_NEAR(areas.at("mli"), 6.0, 1e-9);
    EXPECT_EQ(areas.count("tank"), 0u);
  }
  {
    // No exact name: the exact colour key (hex digits in any case) takes the green face, a glob the rest.
    const Geometry g = load("{ \"MLI*\" = \"cells\", \"#00ff00\" = \"tank\" }");
    const auto areas = area_by_material(g);
    EXPECT_NEAR(areas.at("tank"), 1.0, 1e-9);
    EXPECT_NEAR(areas.at("cells"), 5.0, 1e-9);
  }
  {
    // Among globs the first in file order wins, whatever toml++'s key order; a colour glob counts as a glob.
    const Geometry a = load("{ \"#FF*\" = \"boom\", \"M*\" = \"cells\" }");
    EXPECT_NEAR(area_by_material(a).at("boom"), 5.0, 1e-9);  // the white faces; the green one is #00FF00
    EXPECT_NEAR(area_by_material(a).at("cells"), 1.0, 1e-9);
    const Geometry b = load("{ \"M*\" = \"cells\", \"#FF*\" = \"boom\" }");
    EXPECT_NEAR(area_by_material(b).at("cells"), 6.0, 1e-9);
  }
}

TEST(CadImport, AssemblyPlacementIsApplied) {
  ScratchDir dir;
  // Box 100 x 200 x 300 mm turned 90 degrees about +z, then moved to (1000, 500, 0) mm.
  gp_Trsf turn;
  turn.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), kPi / 2);
  const gp_Trsf placement = cad::translation(1000, 500, 0) * turn;
  cad::write(dir.path() / "a.step", {{"Box", cad::box(100, 200, 300), std::nullopt, placement, std::nullopt}}, "MM");
  const Geometry g = load_geometry(dir.write(
      "a.toml", std::string("units = \"m\"\n") + kMaterials +
                    "[[components]]\nname = \"a\"\nmesh = \"a.step\"\nmaterial = \"other\"\ntranslate = [0, 0, 1]\n"));
  // The centre (50, 100, 150) mm turns to (-100, 50, 150), moves to (900, 550, 150) mm; translate adds 1 m in z.
  const Eigen::AlignedBox3d box = g.bbox();
  EXPECT_NEAR((box.center() - Eigen::Vector3d(0.9, 0.55, 1.15)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((box.sizes() - Eigen::Vector3d(0.2, 0.1, 0.3)).norm(), 0.0, 1e-9);
  EXPECT_EQ(g.orientation, "outward");
}

TEST(CadImport, FileUnitIsConvertedToTheModelUnits) {
  ScratchDir dir;
  // Written in millimetres, read into a model in metres.
  cad::write(dir.path() / "mm.step", {{"Box", cad::box(1000, 2000, 3000), std::nullopt, {}, std::nullopt}}, "MM");
  const std::string comp = "[[components]]\nname = \"c\"\nmaterial = \"other\"\n";
  const Geometry a = load_geometry(
      dir.write("a.toml", std::string("units = \"m\"\n") + kMaterials + comp + "mesh = \"mm.step\"\n"));
  EXPECT_NEAR((a.bbox().sizes() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(a.total_area(), 2 * (2 + 6 + 3), 1e-9);
  EXPECT_EQ(a.components[0].cad->file_unit, "mm");
  EXPECT_EQ(a.components[0].cad->model_units, "m");

  // Written in metres, read into a model in millimetres: the same body, and `linear` is in millimetres.
  cad::write(dir.path() / "m.step", {{"Box", cad::box(1, 2, 3), std::nullopt, {}, std::nullopt}}, "M");
  const Geometry b = load_geometry(dir.write("b.toml", std::string("units = \"mm\"\n") + kMaterials + comp +
                                                           "mesh = \"m.step\"\ntessellation = { linear = 2 }\n"));
  EXPECT_NEAR((b.bbox().sizes() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-9);
  EXPECT_EQ(b.components[0].cad->file_unit, "m");
  EXPECT_DOUBLE_EQ(b.components[0].cad->file_unit_scale, 1.0);
  EXPECT_NEAR(b.components[0].cad->linear, 2e-3, 1e-15);
  EXPECT_DOUBLE_EQ(b.components[0].cad->angular, kCadDefaultAngular);

  // A bare STEP path is a model in metres with the default deflections (1e-3 of the bbox diagonal).
  const Geometry c = load_geometry(dir.path() / "mm.step");
  EXPECT_NEAR((c.bbox().sizes() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c.components[0].cad->linear, kCadDefaultLinearRelative * std::sqrt(14.0), 1e-5);
}

TEST(CadImport, IgesKeepsColoursUnitsAndAreas) {
  ScratchDir dir;
  // The cylinder stays at the origin: OCCT 7.6's IGES round trip drops the colour of a translated cylinder's side
  // face (docs/step-iges.md, "Limitations").
  cad::write(dir.path() / "sat.igs",
             {{"Bus", cad::box(400, 500, 600), cad::Rgb{1, 0, 0}, cad::translation(0, -1000, 0), std::nullopt},
              {"Boom", cad::cylinder(50, 800), cad::Rgb{0, 0, 1}, cad::translation(0, 0, 0), std::nullopt}},
             "MM");
  const Geometry g = load_geometry(dir.write(
      "i.toml", std::string("units = \"m\"\n") + kMaterials +
                    "[[components]]\nname = \"i\"\nmesh = \"sat.igs\"\nmaterial = \"other\"\n"
                    "tessellation = { linear = 0.0002 }\n"
                    "materials = { \"#ff0000\" = \"mli\", \"#0000FF\" = \"boom\" }\n"));
  const CadReport& r = *g.components[0].cad;
  EXPECT_EQ(r.format, "IGES");
  EXPECT_EQ(r.file_unit, "mm");
  const double bus = 2 * (0.4 * 0.5 + 0.5 * 0.6 + 0.6 * 0.4), boom = 2 * kPi * 0.05 * 0.85;
  const auto areas = area_by_material(g);
  EXPECT_NEAR(areas.at("mli"), bus, 1e-9 * bus);
  EXPECT_NEAR(areas.at("boom"), boom, curved_bound(0.2e-3, 0.05) * boom);
  EXPECT_EQ(areas.count("other"), 0u);
}

TEST(CadImport, ErrorsNameTheFileAndKey) {
  ScratchDir dir;
  const std::string head = std::string("units = \"m\"\n") + kMaterials;
  // Missing STEP file: at the model's `mesh` key, and as a bare path.
  const auto gone =
      dir.write("m.toml", head + "[[components]]\nname = \"c\"\nmesh = \"gone.step\"\nmaterial = \"other\"\n");
  expect_input_error([&] { load_model_spec(gone); }, {"m.toml:", "key 'mesh'", "gone.step"});
  expect_input_error([&] { read_mesh(dir.path() / "gone.step"); }, {"gone.step", "not found"});
  // Bytes that are not STEP, and a valid STEP file with no shapes.
  const auto junk = dir.write("junk.step", std::string("\x01\x02 not a STEP file at all\n\xff", 27));
  expect_input_error([&] { read_mesh(junk); }, {"junk.step", "cannot read STEP file"});
  const auto empty = dir.write(
      "empty.step",
      "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('empty'),'2;1');\n"
      "FILE_NAME('empty.step','2024-01-01T00:00:00',(''),(''),'','','');\n"
      "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n");
  expect_input_error([&] { read_mesh(empty); }, {"empty.step", "no shapes"});
  // A STEP whose only part is a point: shapes, but no surface.
  cad::write(dir.path() / "point.step",
             {{"Point", BRepBuilderAPI_MakeVertex(gp_Pnt(1, 2, 3)).Shape(), std::nullopt, {}, std::nullopt}}, "MM");
  expect_input_error([&] { read_mesh(dir.path() / "point.step"); }, {"point.step", "no shapes"});
  const auto junk_iges = dir.write("junk.igs", "not an IGES file\n");
  expect_input_error([&] { read_mesh(junk_iges); }, {"junk.igs", "IGES"});
  // STEP and IGES are read from files only.
  expect_input_error([&] { read_mesh_bytes("ISO-10303-21;", "x.step"); }, {"x.step", "file path only"});

  // `tessellation` on an OBJ, and bad values on a STEP: file, line and key.
  dir.write("cube.obj", test::cube_obj(1.0));
  cad::write(dir.path() / "ok.step", {{"Box", cad::box(1, 1, 1), std::nullopt, {}, std::nullopt}}, "MM");
  auto model_with = [&](const std::string& mesh, const std::string& tess) {
    return dir.write("t.toml", head + "[[components]]\nname = \"c\"\nmesh = \"" + mesh +
                                   "\"\nmaterial = \"other\"\ntessellation = " + tess + "\n");
  };
  const int line = 14;  // the `tessellation` line of model_with's file
  expect_input_error([&] { load_model_spec(model_with("cube.obj", "{ linear = 0.1 }")); },
                     {"t.toml:" + std::to_string(line), "key 'tessellation'", "STEP and IGES", "cube.obj"});
  for (const auto& [tess, what] : std::vector<std::pair<std::string, std::string>>{
           {"{ linear = 0 }", "key 'linear'"},
           {"{ linear = -1e-3 }", "must be > 0"},
           {"{ linear = nan }", "finite"},
           {"{ linear = inf }", "finite"},
           {"{ angular = 0 }", "(0, pi)"},
           {"{ angular = 3.2 }", "(0, pi)"},
           {"{ angular = -0.1 }", "key 'angular'"},
           {"{ linar = 0.1 }", "did you mean 'linear'"},
           {"{ linear = \"fine\" }", "expected a number"},
           {"0.5", "expected a table"}})
    expect_input_error([&] { load_model_spec(model_with("ok.step", tess)); },
                       {"t.toml:" + std::to_string(line), what});
}

#endif  // FACETRAY_TEST_OCCT

}  // namespace
}  // namespace facetray
