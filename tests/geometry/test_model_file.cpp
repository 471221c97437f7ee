// Model-file reader: good files give the values written in them (lengths converted by the exact unit
// definitions), and every bad input throws InputError naming the file, the line and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <ostream>
#include <string>
#include <unistd.h>

#include "geometry/error.hpp"
#include "geometry/model.hpp"

namespace fs = std::filesystem;
using namespace facetray;

namespace {

const fs::path kModels = fs::path(FACETRAY_TEST_DATA) / "models";

// A fresh folder holding copies of the fixture meshes, so a test model can reference "bus.obj" relatively.
fs::path fresh_dir() {
  static std::atomic<int> counter{0};
  fs::path dir = fs::temp_directory_path() /
                 ("facetray-model-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kModels / "meshes" / "bus.obj", dir / "bus.obj");
  fs::copy_file(kModels / "meshes" / "bus.mtl", dir / "bus.mtl");
  fs::copy_file(kModels / "meshes" / "panel.obj", dir / "panel.obj");
  return dir;
}

fs::path write_model(const std::string& text, const std::string& name = "model.toml") {
  fs::path file = fresh_dir() / name;
  std::ofstream(file) << text;
  return file;
}

// 1-based line of the first occurrence of `needle` in `text` (0 when absent): the truth for line numbers.
int line_of(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the base model";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string error_of(const fs::path& file) {
  try {
    load_model_spec(file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << file;
  return "";
}

// Every line is distinct so a replacement's line number can be found in the text itself.
const std::string kBase = R"(name = "t"
units = "m"
reference_point = [0.0, 0.0, 0.0]

[materials.mli]
specular = 0.10
diffuse = 0.50
drag_cd = 2.2
accommodation = 1.0
wall_temperature = 300.0
sigma_n = 1.0
sigma_t = 1.0

[materials.kapton]
specular = 0.3
diffuse = 0.6

[[components]]
name = "bus"
mesh = "bus.obj"
material = "mli"
back_material = "kapton"
materials = { "shiny_panel" = "kapton", "foil_silver" = "mli" }
translate = [0.0, 0.0, 0.0]
rotate_deg = [0.0, 0.0, 0.0]

[[components]]  # wing
name = "wing"
mesh = "panel.obj"
material = "kapton"

[drag]
model = "flat_plate"
speed_ratio = 7.65
temperature = 1000.0

[rays]
pixel = 0.005
tolerance = 1e-4
max_depth = 2
method = "first-hit"

[mass]
mass = 500.0
inertia = [1, 0, 0, 0, 2, 0, 0, 0, 3]
residual_dipole = [0.0, 0.0, 0.1]
)";

struct BadCase {
  const char* label;
  const char* from;      // text in kBase to replace
  const char* to;        // replacement; the error is expected on the line where it starts ...
  const char* line_at;   // ... or on the line of this text, when given
  const char* key;       // the key the message must name, quoted
  const char* fragment;  // further text the message must contain
};

const BadCase kBadCases[] = {
    // unknown keys at every level, with the suggestion
    {"unknown_top", "units = \"m\"", "unitz = \"m\"", nullptr, "unitz", "did you mean 'units'?"},
    {"unknown_material", "specular = 0.10", "specularr = 0.10", nullptr, "specularr",
     "unknown key 'specularr' in [materials.mli]; did you mean 'specular'?"},
    {"unknown_component", "translate = [0.0", "translat = [0.0", nullptr, "translat", "did you mean 'translate'?"},
    {"unknown_drag", "speed_ratio = 7.65", "speedratio = 7.65", nullptr, "speedratio", "'speed_ratio'?"},
    {"unknown_rays", "max_depth = 2", "maxdepth = 2", nullptr, "maxdepth", "'max_depth'?"},
    {"unknown_mass", "mass = 500.0", "mas = 500.0", nullptr, "mas", "'mass'?"},
    {"unknown_far", "units = \"m\"", "colour = \"red\"", nullptr, "colour", "allowed:"},
    // wrong types
    {"type_name", "name = \"t\"", "name = 5", nullptr, "name", "expected a string, got an integer"},
    {"type_specular", "specular = 0.10", "specular = \"high\"", nullptr, "specular", "expected a number"},
    {"type_mesh", "mesh = \"bus.obj\"", "mesh = 3", nullptr, "mesh", "expected a string"},
    {"type_map_value", "\"foil_silver\" = \"mli\"", "\"foil_silver\" = 1", nullptr, "foil_silver",
     "expected a string"},
    {"type_map", "materials = { \"shiny_panel\" = \"kapton\", \"foil_silver\" = \"mli\" }", "materials = \"mli\"",
     nullptr, "materials", "expected a table"},
    {"type_material", "[materials.kapton]\nspecular = 0.3\ndiffuse = 0.6", "[materials]\nkapton = 0.3",
     "kapton = 0.3", "kapton", "expected a table"},
    {"type_depth_float", "max_depth = 2", "max_depth = 2.5", nullptr, "max_depth", "integer in [0, 8]"},
    {"type_bool", "drag_cd = 2.2", "drag_cd = true", nullptr, "drag_cd", "got a boolean"},
    // optical and drag coefficients
    {"specular_high", "specular = 0.10", "specular = 1.5", nullptr, "specular", "[0, 1]"},
    {"diffuse_negative", "diffuse = 0.50", "diffuse = -0.1", nullptr, "diffuse", "[0, 1]"},
    {"sum_above_one", "diffuse = 0.50", "diffuse = 0.95", nullptr, "diffuse", "specular + diffuse must be <= 1"},
    {"cd_negative", "drag_cd = 2.2", "drag_cd = -1.0", nullptr, "drag_cd", ">= 0"},
    {"accommodation", "accommodation = 1.0", "accommodation = 1.2", nullptr, "accommodation", "[0, 1]"},
    {"wall_zero", "wall_temperature = 300.0", "wall_temperature = 0.0", nullptr, "wall_temperature", "> 0"},
    {"wall_negative", "wall_temperature = 300.0", "wall_temperature = -5", nullptr, "wall_temperature", "> 0"},
    {"sigma_n", "sigma_n = 1.0", "sigma_n = 2.5", nullptr, "sigma_n", "[0, 2]"},
    {"sigma_t", "sigma_t = 1.0", "sigma_t = 1.1", nullptr, "sigma_t", "[0, 1]"},
    {"nan_number", "drag_cd = 2.2", "drag_cd = nan", nullptr, "drag_cd", "finite"},
    // units
    {"units", "units = \"m\"", "units = \"yd\"", nullptr, "units", "unknown units 'yd'"},
    {"units_case", "units = \"m\"", "units = \"MM\"", nullptr, "units", "did you mean 'mm'?"},
    // material references
    {"ref_material", "material = \"mli\"", "material = \"mlx\"", nullptr, "material",
     "material 'mlx' is not defined in [materials]; did you mean 'mli'?"},
    {"ref_back", "back_material = \"kapton\"", "back_material = \"kaptn\"", nullptr, "back_material",
     "'kaptn' is not defined"},
    {"ref_map", "\"shiny_panel\" = \"kapton\"", "\"shiny_panel\" = \"cells\"", nullptr, "shiny_panel",
     "'cells' is not defined"},
    // vectors
    {"ref_point_short", "reference_point = [0.0, 0.0, 0.0]", "reference_point = [0.0, 0.0]", nullptr,
     "reference_point", "3 numbers"},
    {"ref_point_inf", "reference_point = [0.0, 0.0, 0.0]", "reference_point = [0.0, inf, 0.0]", nullptr,
     "reference_point", "finite"},
    {"translate_nan", "translate = [0.0, 0.0, 0.0]", "translate = [0.0, 0.0, nan]", nullptr, "translate", "finite"},
    {"translate_scalar", "translate = [0.0, 0.0, 0.0]", "translate = 1.0", nullptr, "translate", "3 numbers"},
    {"rotate_string", "rotate_deg = [0.0, 0.0, 0.0]", "rotate_deg = [0.0, \"a\", 0.0]", nullptr, "rotate_deg",
     "expected a number, got a string"},
    // components
    {"duplicate", "name = \"wing\"", "name = \"bus\"  # again", "# again", "name",
     "duplicate component name 'bus'"},
    {"missing_material", "[[components]]  # wing\nname = \"wing\"\nmesh = \"panel.obj\"\nmaterial = \"kapton\"",
     "[[components]]  # wing\nname = \"wing\"\nmesh = \"panel.obj\"", nullptr, "material", "missing required key"},
    {"missing_name", "name = \"wing\"\n", "", "# wing", "name", "missing required key"},
    {"missing_mesh", "mesh = \"panel.obj\"", "mesh = \"meshes/nothing.obj\"", nullptr, "mesh", "missing mesh file"},
    // drag, rays, mass
    {"drag_model", "model = \"flat_plate\"", "model = \"sentmann\"", nullptr, "model",
     "flat_plate, newton, sentman, schaaf_chambre, cook"},
    {"drag_negative", "speed_ratio = 7.65", "speed_ratio = -7.65", nullptr, "speed_ratio", "> 0"},
    {"pixel_zero", "pixel = 0.005", "pixel = 0.0", nullptr, "pixel", "> 0"},
    {"tolerance_big", "tolerance = 1e-4", "tolerance = 2.0", nullptr, "tolerance", "< 1"},
    {"depth_high", "max_depth = 2", "max_depth = 9", nullptr, "max_depth", "[0, 8]"},
    {"depth_negative", "max_depth = 2", "max_depth = -1", nullptr, "max_depth", "[0, 8]"},
    {"method_unknown", "method = \"first-hit\"", "method = \"firsthit\"", nullptr, "method",
     "expected \"auto\", \"first-hit\" or \"exact-sum\""},
    {"method_type", "method = \"first-hit\"", "method = 1", nullptr, "method", "string"},
    // reflections and thermal re-emission (docs/model-format.md)
    {"emissivity_high", "sigma_t = 1.0", "sigma_t = 1.0\nemissivity = 1.5", "emissivity = 1.5", "emissivity", "[0, 1]"},
    {"thermal_unknown", "sigma_t = 1.0", "sigma_t = 1.0\nemissivity = 0.8\nthermal = \"radiative\"",
     "thermal = \"radiative\"", "thermal", "expected \"none\" or \"equilibrium\", got \"radiative\""},
    {"thermal_no_emissivity", "sigma_t = 1.0", "sigma_t = 1.0\nthermal = \"equilibrium\"",
     "thermal = \"equilibrium\"", "thermal", "add emissivity"},
    {"bounces_high", "max_depth = 2", "max_depth = 2\nbounces = 17", "bounces = 17", "bounces", "[0, 16]"},
    {"bounces_float", "max_depth = 2", "max_depth = 2\nbounces = 1.5", "bounces = 1.5", "bounces", "integer"},
    {"samples_negative", "max_depth = 2", "max_depth = 2\ndiffuse_samples = -4", "diffuse_samples = -4",
     "diffuse_samples", "[0, 1024]"},
    {"mass_negative", "mass = 500.0", "mass = -1.0", nullptr, "mass", "> 0"},
    {"inertia_shape", "inertia = [1, 0, 0, 0, 2, 0, 0, 0, 3]", "inertia = [1, 2, 3]", nullptr, "inertia",
     "9 numbers"},
    {"inertia_asym", "inertia = [1, 0, 0, 0, 2, 0, 0, 0, 3]", "inertia = [1, 0.5, 0, 0, 2, 0, 0, 0, 3]", nullptr,
     "inertia", "symmetric"},
    {"dipole_short", "residual_dipole = [0.0, 0.0, 0.1]", "residual_dipole = [0.1]", nullptr, "residual_dipole",
     "3 numbers"},
    {"wheel_short", "residual_dipole = [0.0, 0.0, 0.1]",
     "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [0.0, 15.0]", "wheel_momentum", "wheel_momentum",
     "expected 3 numbers [x, y, z], got 2"},
    {"wheel_long", "residual_dipole = [0.0, 0.0, 0.1]",
     "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [0.0, 0.0, 15.0, 1.0]", "wheel_momentum",
     "wheel_momentum", "got 4"},
    {"wheel_scalar", "residual_dipole = [0.0, 0.0, 0.1]", "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = 15.0",
     "wheel_momentum", "wheel_momentum", "expected an array of 3 numbers"},
    {"wheel_string", "residual_dipole = [0.0, 0.0, 0.1]",
     "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [0.0, \"0\", 15.0]", "wheel_momentum", "wheel_momentum",
     "expected a number, got a string"},
    {"wheel_inf", "residual_dipole = [0.0, 0.0, 0.1]", "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [0.0, 0.0, inf]",
     "wheel_momentum", "wheel_momentum", "expected a finite number"},
    {"wheel_nan", "residual_dipole = [0.0, 0.0, 0.1]", "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [nan, 0.0, 1.0]",
     "wheel_momentum", "wheel_momentum", "expected a finite number"},
    {"wheel_typo", "residual_dipole = [0.0, 0.0, 0.1]", "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentun = [0.0, 0.0, 1.0]",
     "wheel_momentun", "wheel_momentun", "did you mean 'wheel_momentum'"},
};

// Names a case by its label in gtest's failure output instead of a byte dump.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class BadModel : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadModel, ThrowsInputErrorNamingFileLineAndKey) {
  const BadCase& c = GetParam();
  const std::string text = replaced(kBase, c.from, c.to);
  const fs::path file = write_model(text);
  const std::string msg = error_of(file);
  const int line = line_of(text, c.line_at ? c.line_at : (std::string(c.to).empty() ? c.from : c.to));
  ASSERT_GT(line, 0);
  EXPECT_NE(msg.find(file.string() + ":" + std::to_string(line) + ":"), std::string::npos)
      << "expected line " << line << " in: " << msg;
  EXPECT_NE(msg.find("'" + std::string(c.key) + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadModel, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return std::string(info.param.label); });

TEST(ModelFile, ReflectionAndThermalKeysLoad) {
  std::string text = replaced(kBase, "max_depth = 2", "max_depth = 2\nbounces = 3\ndiffuse_samples = 16");
  text = replaced(text, "sigma_t = 1.0", "sigma_t = 1.0\nemissivity = 0.85\nthermal = \"equilibrium\"");
  const ModelSpec spec = load_model_spec(write_model(text));
  EXPECT_EQ(spec.rays.bounces, 3);
  EXPECT_EQ(spec.rays.diffuse_samples, 16);
  EXPECT_EQ(spec.materials[0].thermal, Material::Thermal::equilibrium);
  EXPECT_EQ(spec.materials[0].emissivity, 0.85);
  // Unset: the classic law, and no re-emission.
  EXPECT_EQ(spec.materials[1].thermal, Material::Thermal::none);
  EXPECT_FALSE(spec.materials[1].emissivity.has_value());
  const ModelSpec base = load_model_spec(write_model(kBase));
  EXPECT_FALSE(base.rays.bounces.has_value());
  EXPECT_FALSE(base.rays.diffuse_samples.has_value());
}

TEST(ModelFile, WheelMomentumLoadsAsABodyFrameVector) {
  // N m s, never scaled by units (docs/model-format.md, [mass]); absent when not written.
  std::string text = replaced(kBase, "residual_dipole = [0.0, 0.0, 0.1]",
                              "residual_dipole = [0.0, 0.0, 0.1]\nwheel_momentum = [0.5, -1, 15.0]");
  text = replaced(text, "units = \"m\"", "units = \"mm\"");
  const ModelSpec spec = load_model_spec(write_model(text));
  ASSERT_TRUE(spec.wheel_momentum.has_value());
  EXPECT_EQ(*spec.wheel_momentum, Eigen::Vector3d(0.5, -1.0, 15.0));
  EXPECT_FALSE(load_model_spec(write_model(kBase)).wheel_momentum.has_value());
}

TEST(ModelFile, BaseModelIsValid) {
  // Guards the table above: each bad case differs from a file that loads.
  ModelSpec spec = load_model_spec(write_model(kBase));
  EXPECT_EQ(spec.components.size(), 2u);
}

TEST(ModelFile, MissingMeshNamesTheResolvedPath) {
  const std::string text = replaced(kBase, "mesh = \"panel.obj\"", "mesh = \"sub/wing.stl\"");
  const fs::path file = write_model(text);
  const std::string msg = error_of(file);
  EXPECT_NE(msg.find((file.parent_path() / "sub" / "wing.stl").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find(":" + std::to_string(line_of(text, "sub/wing.stl")) + ":"), std::string::npos) << msg;
}

TEST(ModelFile, SyntaxErrorGivesLineAndColumn) {
  const std::string text = replaced(kBase, "diffuse = 0.50", "diffuse = 0.50,");
  const fs::path file = write_model(text);
  const std::string msg = error_of(file);
  const std::string where = file.string() + ":" + std::to_string(line_of(text, "diffuse = 0.50,")) + ":";
  ASSERT_EQ(msg.rfind(where, 0), 0u) << msg;
  // file:line:column: the column is a number followed by ':'
  const std::string rest = msg.substr(where.size());
  EXPECT_TRUE(!rest.empty() && std::isdigit(static_cast<unsigned char>(rest[0]))) << msg;
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

std::string without_components(const std::string& text) {
  const size_t a = text.find("[[components]]"), b = text.find("[drag]");
  return text.substr(0, a) + text.substr(b);
}

TEST(ModelFile, NoComponentsAtAll) {
  // There is no line to name when the key is absent altogether: the message names the file and the table.
  const fs::path file = write_model(without_components(kBase));
  const std::string msg = error_of(file);
  EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("no [[components]]"), std::string::npos) << msg;
}

TEST(ModelFile, EmptyComponentsArray) {
  const std::string text = "components = []\n" + without_components(kBase);
  const fs::path file = write_model(text);
  const std::string msg = error_of(file);
  EXPECT_NE(msg.find(file.string() + ":1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'components'"), std::string::npos) << msg;
}

TEST(ModelFile, ComponentsMustBeAnArrayOfTables) {
  std::string text = "components = [\"bus.obj\"]\n" + kBase.substr(0, kBase.find("[[components]]"));
  const fs::path file = write_model(text);
  const std::string msg = error_of(file);
  EXPECT_NE(msg.find(file.string() + ":1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'components'"), std::string::npos) << msg;
}

TEST(ModelFile, MissingModelFile) {
  const fs::path file = fresh_dir() / "absent.toml";
  const std::string msg = error_of(file);
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
}

TEST(ModelFile, ReadsEveryKeyOfTheExample) {
  const fs::path file = kModels / "demo-sat.toml";
  const ModelSpec s = load_model_spec(file);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s.name, "demo-sat");
  EXPECT_EQ(s.description, "cube bus with one thin solar wing");
  EXPECT_EQ(s.units, "m");
  EXPECT_EQ(s.unit_scale, 1.0);
  EXPECT_EQ(s.reference_point, Eigen::Vector3d(0.1, -0.2, 0.3));
  // Materials in file order: mli, cells, kapton.
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.material_index("mli"), 0);
  EXPECT_EQ(s.material_index("cells"), 1);
  EXPECT_EQ(s.material_index("kapton"), 2);
  EXPECT_EQ(s.material_index("gold"), -1);
  const Material& mli = s.materials[0];
  EXPECT_EQ(mli.specular, 0.10);
  EXPECT_EQ(mli.diffuse, 0.50);
  EXPECT_EQ(mli.drag_cd, 2.2);
  EXPECT_EQ(mli.accommodation, 0.9);
  EXPECT_EQ(mli.wall_temperature, 290.0);
  EXPECT_EQ(mli.sigma_n, 0.8);
  EXPECT_EQ(mli.sigma_t, 0.7);
  const Material& cells = s.materials[1];  // unset keys keep the documented defaults
  EXPECT_EQ(cells.drag_cd, 2.2);
  EXPECT_EQ(cells.accommodation, 1.0);
  EXPECT_EQ(cells.wall_temperature, 300.0);
  EXPECT_EQ(cells.sigma_n, 1.0);
  EXPECT_EQ(cells.sigma_t, 1.0);
  EXPECT_EQ(s.materials[2].drag_cd, 2.0);  // a TOML integer is accepted as a number

  ASSERT_EQ(s.components.size(), 2u);
  const ComponentSpec& bus = s.components[0];
  EXPECT_EQ(bus.name, "bus");
  EXPECT_TRUE(bus.mesh.is_absolute());
  EXPECT_TRUE(fs::equivalent(bus.mesh, kModels / "meshes" / "bus.obj"));
  EXPECT_EQ(bus.material, "mli");
  EXPECT_FALSE(bus.back_material.has_value());
  EXPECT_EQ(bus.material_map.size(), 2u);
  EXPECT_EQ(bus.material_map.at("shiny_panel"), "cells");
  EXPECT_EQ(bus.material_map.at("foil_silver"), "mli");
  EXPECT_EQ(bus.translate, Eigen::Vector3d::Zero());
  EXPECT_EQ(bus.line, line_of(text, "[[components]]\nname = \"bus\""));
  const ComponentSpec& wing = s.components[1];
  EXPECT_EQ(wing.back_material.value_or(""), "kapton");
  EXPECT_EQ(wing.translate, Eigen::Vector3d(0.0, 1.5, 0.0));
  EXPECT_EQ(wing.rotate_deg, Eigen::Vector3d(90.0, 0.0, 45.0));  // degrees, not scaled

  EXPECT_EQ(s.drag.model, "sentman");
  EXPECT_EQ(s.drag.speed_ratio.value_or(0), 7.65);
  EXPECT_EQ(s.drag.temperature.value_or(0), 1000.0);
  EXPECT_EQ(s.drag.velocity.value_or(0), 7800.0);
  EXPECT_EQ(s.drag.molar_mass.value_or(0), 16.0);
  EXPECT_EQ(s.drag.line, line_of(text, "[drag]"));
  EXPECT_EQ(s.rays.pixel.value_or(0), 0.005);
  EXPECT_EQ(s.rays.tolerance.value_or(0), 1e-4);
  EXPECT_EQ(s.rays.max_depth.value_or(-1), 2);
  EXPECT_EQ(s.rays.method.value_or(""), "auto");

  EXPECT_EQ(s.mass.value_or(0), 500.0);
  ASSERT_TRUE(s.inertia.has_value());
  Eigen::Matrix3d expected;
  expected << 100, 0, 0, 0, 120, 0, 0, 0, 80;
  EXPECT_EQ(*s.inertia, expected);
  EXPECT_EQ(s.residual_dipole.value_or(Eigen::Vector3d::Zero()), Eigen::Vector3d(0.1, 0.0, -0.2));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ModelFile, MillimetreLengthsAreStoredInMetres) {
  const ModelSpec s = load_model_spec(kModels / "demo-mm.toml");
  EXPECT_EQ(s.units, "mm");
  EXPECT_EQ(s.unit_scale, 0.001);
  EXPECT_DOUBLE_EQ(s.components[0].translate.x(), 1.0);  // 1000 mm
  EXPECT_EQ(s.components[0].translate.y(), 0.0);
  EXPECT_DOUBLE_EQ(s.reference_point.x(), 0.010);
  EXPECT_DOUBLE_EQ(s.reference_point.y(), 0.020);
  EXPECT_DOUBLE_EQ(s.reference_point.z(), 0.030);
  EXPECT_DOUBLE_EQ(s.rays.pixel.value_or(0), 0.005);  // 5 mm
  EXPECT_FALSE(s.rays.tolerance.has_value());
  EXPECT_EQ(s.drag.model, "flat_plate");  // default without [drag]
  EXPECT_FALSE(s.mass.has_value());
}

TEST(ModelFile, InchesAndFeetUseTheExactDefinitions) {
  // 1 in = 25.4 mm and 1 ft = 304.8 mm exactly (international yard and pound agreement, 1959).
  for (const auto& [units, metres] : {std::pair{"in", 0.0254}, std::pair{"ft", 0.3048}, std::pair{"km", 1000.0},
                                      std::pair{"cm", 0.01}}) {
    const std::string text = replaced(replaced(kBase, "units = \"m\"", std::string("units = \"") + units + "\""),
                                      "translate = [0.0, 0.0, 0.0]", "translate = [2.0, 0.0, -1.0]");
    const ModelSpec s = load_model_spec(write_model(text));
    EXPECT_DOUBLE_EQ(s.components[0].translate.x(), 2.0 * metres) << units;
    EXPECT_DOUBLE_EQ(s.components[0].translate.z(), -1.0 * metres) << units;
    EXPECT_DOUBLE_EQ(s.rays.pixel.value_or(0), 0.005 * metres) << units;
  }
}

TEST(ModelFile, NestedAndFlatInertiaAgree) {
  const std::string flat = replaced(kBase, "inertia = [1, 0, 0, 0, 2, 0, 0, 0, 3]",
                                    "inertia = [4, 0.5, 0, 0.5, 5, -1, 0, -1, 6]");
  const std::string nested = replaced(kBase, "inertia = [1, 0, 0, 0, 2, 0, 0, 0, 3]",
                                      "inertia = [[4, 0.5, 0], [0.5, 5, -1], [0, -1, 6]]");
  const ModelSpec a = load_model_spec(write_model(flat)), b = load_model_spec(write_model(nested));
  ASSERT_TRUE(a.inertia && b.inertia);
  EXPECT_EQ(*a.inertia, *b.inertia);
  EXPECT_EQ((*a.inertia)(1, 2), -1.0);  // row-major: the sixth number is I_yz
}

TEST(ModelFile, BoundaryValuesAreAccepted) {
  // The closed intervals of the contract: rho_s + rho_d = 1, sigma_n = 2, accommodation 0, C_D 0, depth 0 and 8.
  std::string text = replaced(kBase, "specular = 0.3\ndiffuse = 0.6", "specular = 0.3\ndiffuse = 0.7");
  text = replaced(text, "sigma_n = 1.0", "sigma_n = 2.0");
  text = replaced(text, "sigma_t = 1.0", "sigma_t = 0.0");
  text = replaced(text, "accommodation = 1.0", "accommodation = 0.0");
  text = replaced(text, "drag_cd = 2.2", "drag_cd = 0.0");
  for (const char* depth : {"max_depth = 0", "max_depth = 8"}) {
    const ModelSpec s = load_model_spec(write_model(replaced(text, "max_depth = 2", depth)));
    EXPECT_EQ(s.materials[1].diffuse, 0.7);
    EXPECT_EQ(s.materials[0].sigma_n, 2.0);
  }
}

TEST(ModelFile, OptionalKeysTakeDocumentedDefaults) {
  const std::string text = R"(
[materials.black]

[[components]]
name = "bus"
mesh = "bus.obj"
material = "black"
)";
  const fs::path file = write_model(text, "minimal.toml");
  const ModelSpec s = load_model_spec(file);
  EXPECT_EQ(s.name, "minimal");  // the file stem
  EXPECT_EQ(s.units, "m");
  EXPECT_EQ(s.reference_point, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.materials[0].specular, 0.0);
  EXPECT_EQ(s.materials[0].diffuse, 0.0);
  EXPECT_EQ(s.materials[0].drag_cd, 2.2);
  EXPECT_TRUE(s.components[0].material_map.empty());
  EXPECT_FALSE(s.rays.pixel || s.rays.tolerance || s.rays.max_depth);
  EXPECT_FALSE(s.drag.speed_ratio || s.drag.velocity || s.drag.temperature || s.drag.molar_mass);
  EXPECT_FALSE(s.inertia || s.residual_dipole || s.wheel_momentum);
}

TEST(ModelFile, UnusedMaterialIsAWarningNotAnError) {
  const std::string text = replaced(kBase, "[materials.kapton]", "[materials.gold]\ndiffuse = 0.2\n\n[materials.kapton]");
  const ModelSpec s = load_model_spec(write_model(text));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("'gold'"), std::string::npos);
}

TEST(ModelFile, BareMeshBecomesADefaultModel) {
  const fs::path mesh = kModels / "meshes" / "panel.obj";
  const ModelSpec s = load_model_spec(mesh);
  EXPECT_EQ(s.file, mesh);
  EXPECT_EQ(s.name, "panel");
  EXPECT_EQ(s.units, "m");
  EXPECT_EQ(s.unit_scale, 1.0);
  EXPECT_EQ(s.reference_point, Eigen::Vector3d::Zero());
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[0].specular, 0.0);
  EXPECT_EQ(s.materials[0].diffuse, 0.0);
  EXPECT_EQ(s.materials[0].drag_cd, 2.2);
  ASSERT_EQ(s.components.size(), 1u);
  EXPECT_EQ(s.components[0].name, "panel");
  EXPECT_EQ(s.components[0].material, "default");
  EXPECT_TRUE(s.components[0].mesh.is_absolute());
  EXPECT_TRUE(fs::equivalent(s.components[0].mesh, mesh));
}

TEST(ModelFile, BareMeshMustExist) {
  const fs::path mesh = fresh_dir() / "ghost.stl";
  EXPECT_THROW(load_model_spec(mesh), InputError);
  EXPECT_NE(error_of(mesh).find(mesh.string()), std::string::npos);
}

TEST(ModelFile, UnitScaleTable) {
  EXPECT_EQ(unit_scale("m", "x"), 1.0);
  EXPECT_EQ(unit_scale("cm", "x"), 0.01);
  EXPECT_EQ(unit_scale("mm", "x"), 0.001);
  EXPECT_EQ(unit_scale("km", "x"), 1000.0);
  EXPECT_EQ(unit_scale("in", "x"), 0.0254);
  EXPECT_EQ(unit_scale("ft", "x"), 0.3048);
  try {
    unit_scale("furlong", "where.toml:7");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("where.toml:7", 0), 0u) << e.what();
  }
}

TEST(Errors, LocatedFormat) {
  EXPECT_EQ(located("a.toml", 3, "key 'x': bad"), "a.toml:3: key 'x': bad");
  EXPECT_EQ(located("a.toml", 0, "bad"), "a.toml: bad");
}

TEST(Errors, ClosestMatchUsesEditDistance) {
  const std::vector<std::string> keys = {"specular", "diffuse", "drag_cd"};
  EXPECT_EQ(closest_match("specularr", keys), "specular");  // one insertion
  EXPECT_EQ(closest_match("difuse", keys), "diffuse");      // one deletion
  EXPECT_EQ(closest_match("drag_ce", keys), "drag_cd");     // one substitution
  EXPECT_EQ(closest_match("colour", keys), "");
  // kitten -> sitting is the textbook distance 3 (Levenshtein 1966): above max(2, 6/3) = 2 ...
  EXPECT_EQ(closest_match("kitten", {"sitting"}), "");
  // ... and within max(2, 12/3) = 4 for a long word with the same three edits.
  EXPECT_EQ(closest_match("kittenkitten", {"kittensitting"}), "kittensitting");
  EXPECT_EQ(closest_match("abc", {}), "");
}

}  // namespace
