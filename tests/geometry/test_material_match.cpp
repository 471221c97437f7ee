// The `materials` map's matching rules (docs/step-iges.md, "Material matching"): globs, colour keys, precedence,
// file order, and that exact names on OBJ meshes bind as before.
#include <gtest/gtest.h>

#include "geometry/geometry.hpp"
#include "geometry/material_match.hpp"
#include "tests/geometry/mesh_test_util.hpp"

namespace facetray {
namespace {

using facetray::test::ScratchDir;

TEST(MaterialMatch, GlobStarAndQuestionMark) {
  EXPECT_TRUE(glob_match("MLI*", "MLI"));
  EXPECT_TRUE(glob_match("MLI*", "MLI-top"));
  EXPECT_FALSE(glob_match("MLI*", "mli-top"));  // case-sensitive
  EXPECT_TRUE(glob_match("*panel*", "solar_panel_2"));
  EXPECT_TRUE(glob_match("W?ng", "Wing"));
  EXPECT_FALSE(glob_match("W?ng", "Wng"));
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_FALSE(glob_match("?", ""));
  EXPECT_TRUE(glob_match("a*b*c", "a-xx-b-yy-c"));
  EXPECT_FALSE(glob_match("a*b*c", "a-xx-b-yy-d"));
  EXPECT_TRUE(glob_match("#FF????", "#FF8000"));
  // Many stars on a long miss stay fast (no exponential backtracking).
  EXPECT_FALSE(glob_match("*a*a*a*a*a*a*a*a*b", std::string(2000, 'a')));
}

TEST(MaterialMatch, ExactThenColourThenFirstGlobInOrder) {
  const std::vector<std::string> keys = {"Sol*", "Solar*", "#00FF00", "#FF*", "SolarPanel"};
  EXPECT_EQ(*match_material_key(keys, "SolarPanel", "#00FF00"), "SolarPanel");  // exact name first
  EXPECT_EQ(*match_material_key(keys, "SolarWing", "#00FF00"), "#00FF00");     // exact colour before globs
  EXPECT_EQ(*match_material_key(keys, "SolarWing", "#123456"), "Sol*");        // first glob in order
  EXPECT_EQ(*match_material_key(keys, "Bus", "#FFAA00"), "#FF*");              // colour glob on the colour
  EXPECT_EQ(match_material_key(keys, "Bus", ""), nullptr);
  // Colour keys never match names, and lower-case hex digits in a key match.
  EXPECT_EQ(match_material_key({"#FF*"}, "#FFxx", ""), nullptr);
  EXPECT_EQ(*match_material_key({"#ff00aa"}, "p", "#FF00AA"), "#ff00aa");
  EXPECT_EQ(*match_material_key({"#ff*"}, "p", "#FF00AA"), "#ff*");
  // An exact key that looks like a colour or a glob still matches a mesh material of that very name.
  EXPECT_EQ(*match_material_key({"#1"}, "#1", ""), "#1");
  EXPECT_EQ(*match_material_key({"a*"}, "a*", ""), "a*");
}

TEST(MaterialMatch, ModelFileKeepsTheKeysInFileOrder) {
  ScratchDir dir;
  dir.write("cube.obj", test::cube_obj(1.0));
  const std::string head = "[materials.a]\n[materials.b]\n[[components]]\nname = \"c\"\nmesh = \"cube.obj\"\n"
                           "material = \"a\"\n";
  const ModelSpec s1 =
      parse_model_text(head + "materials = { \"zz*\" = \"a\", \"aa*\" = \"b\" }\n", dir.path() / "m.toml");
  EXPECT_EQ(s1.components[0].material_keys, (std::vector<std::string>{"zz*", "aa*"}));
  const ModelSpec s2 = parse_model_text(head + "[components.materials]\n\"x?\" = \"b\"\n\"x*\" = \"a\"\n",
                                        dir.path() / "m.toml");
  EXPECT_EQ(s2.components[0].material_keys, (std::vector<std::string>{"x?", "x*"}));
  EXPECT_EQ(ordered_material_keys(s2.components[0]), (std::vector<std::string>{"x?", "x*"}));
}

TEST(MaterialMatch, ObjNamesBindExactlyAndByGlob) {
  ScratchDir dir;
  // Two triangles with usemtl names; an exact key and a glob.
  dir.write("two.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\n"
            "usemtl panel_1\nf 1 2 3\nusemtl foil\nf 4 5 6\n");
  const auto model = dir.write("m.toml", "[materials.a]\n[materials.b]\n[materials.c]\n[[components]]\n"
                                         "name = \"c\"\nmesh = \"two.obj\"\nmaterial = \"a\"\n"
                                         "materials = { \"panel_*\" = \"b\", \"foil\" = \"c\" }\n");
  const Geometry g = load_geometry(model);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.spec.materials[g.front_material[0]].name, "b");
  EXPECT_EQ(g.spec.materials[g.front_material[1]].name, "c");
  for (const auto& w : g.warnings) EXPECT_EQ(w.find("matches no material"), std::string::npos) << w;
  EXPECT_FALSE(g.components[0].cad.has_value());
  EXPECT_EQ(g.tessellation_area, 0.0);
}

}  // namespace
}  // namespace facetray
