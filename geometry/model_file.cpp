// Reads the spacecraft model file (TOML, docs/model-format.md) into a validated ModelSpec in metres.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "geometry/cad_import.hpp"
#include "geometry/error.hpp"
#include "geometry/model.hpp"
#include "geometry/model_toml.hpp"

namespace facetray {

namespace fs = std::filesystem;
using detail::format_number;
using detail::TomlTable;

int ModelSpec::material_index(const std::string& wanted) const {
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == wanted) return static_cast<int>(i);
  return -1;
}

double unit_scale(const std::string& units, const std::string& where) {
  // Exact by definition: 1 in = 25.4 mm, 1 ft = 12 in = 0.3048 m (international yard and pound, 1959).
  static const std::vector<std::pair<std::string, double>> table = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"km", 1000.0}, {"in", 0.0254}, {"ft", 0.3048}};
  std::vector<std::string> names;
  for (const auto& [n, s] : table) {
    if (n == units) return s;
    names.push_back(n);
  }
  std::string msg = where + ": unknown units '" + units + "' (valid: m, cm, mm, km, in, ft)";
  const std::string near = closest_match(units, names);
  if (!near.empty() && near != units) msg += "; did you mean '" + near + "'?";
  throw InputError(msg);
}

namespace {

const std::vector<std::string> kTopKeys = {"name", "description", "units", "reference_point", "materials",
                                           "components", "drag", "rays", "mass"};
const std::vector<std::string> kMaterialKeys = {"specular", "diffuse", "drag_cd", "accommodation",
                                                "wall_temperature", "sigma_n", "sigma_t",
                                                "emissivity", "thermal"};
const std::vector<std::string> kComponentKeys = {"name", "mesh", "material", "back_material",
                                                 "materials", "translate", "rotate_deg", "tessellation"};
const std::vector<std::string> kTessellationKeys = {"linear", "angular"};
const std::vector<std::string> kDragKeys = {"model", "speed_ratio", "temperature", "velocity", "molar_mass"};
const std::vector<std::string> kDragModels = {"flat_plate", "newton", "sentman", "schaaf_chambre", "cook"};
const std::vector<std::string> kRayKeys = {"pixel", "tolerance", "max_depth", "method", "bounces",
                                          "diffuse_samples"};
const std::vector<std::string> kMassKeys = {"mass", "inertia", "residual_dipole", "wheel_momentum"};

// rho_s + rho_d may exceed 1 by rounding only (0.7 + 0.3 is 1 + 1 ulp in binary).
constexpr double kSumSlack = 1e-12;

Material read_material(const std::string& name, const TomlTable& t) {
  t.reject_unknown(kMaterialKeys);
  Material m;
  m.name = name;
  m.specular = t.number_in("specular", 0.0, 1.0).value_or(m.specular);
  m.diffuse = t.number_in("diffuse", 0.0, 1.0).value_or(m.diffuse);
  if (m.specular + m.diffuse > 1.0 + kSumSlack)
    t.fail(t.node("diffuse") ? "diffuse" : "specular",
           "specular + diffuse must be <= 1 (absorption = 1 - specular - diffuse), got " +
               format_number(m.specular) + " + " + format_number(m.diffuse) + " = " +
               format_number(m.specular + m.diffuse));
  if (auto cd = t.number("drag_cd")) {
    if (*cd < 0.0) t.fail("drag_cd", "must be >= 0, got " + format_number(*cd));
    m.drag_cd = *cd;
  }
  m.accommodation = t.number_in("accommodation", 0.0, 1.0).value_or(m.accommodation);
  m.wall_temperature = t.positive("wall_temperature").value_or(m.wall_temperature);
  m.sigma_n = t.number_in("sigma_n", 0.0, 2.0).value_or(m.sigma_n);
  m.sigma_t = t.number_in("sigma_t", 0.0, 1.0).value_or(m.sigma_t);
  m.emissivity = t.number_in("emissivity", 0.0, 1.0);
  if (auto thermal = t.string("thermal")) {
    if (*thermal == "equilibrium") m.thermal = Material::Thermal::equilibrium;
    else if (*thermal != "none") t.fail("thermal", "expected \"none\" or \"equilibrium\", got \"" + *thermal + "\"");
  }
  if (m.thermal == Material::Thermal::equilibrium && !m.emissivity)
    t.fail("thermal", "\"equilibrium\" re-emits the absorbed power in proportion to the emissivity: add emissivity");
  m.line = t.line();
  return m;
}

// [materials.<name>] tables, in file order (toml++ keeps keys sorted, so order by line) so ids follow the file.
std::vector<Material> read_materials(const TomlTable& top) {
  std::vector<Material> out;
  const toml::table* mats = top.table("materials");
  if (!mats) return out;
  TomlTable mt(*mats, top.file(), "[materials]");
  std::vector<std::pair<int, std::string>> order;
  for (auto&& [k, v] : *mats) order.emplace_back(static_cast<int>(k.source().begin.line), std::string(k.str()));
  std::stable_sort(order.begin(), order.end());
  for (const auto& [line, name] : order) {
    const toml::table* t = mt.table(name);  // each material must itself be a table
    if (name.empty()) mt.fail(name, "material names must not be empty");
    out.push_back(read_material(name, TomlTable(*t, top.file(), "[materials." + name + "]")));
  }
  return out;
}

std::vector<std::string> material_names(const ModelSpec& spec) {
  std::vector<std::string> names;
  for (const auto& m : spec.materials) names.push_back(m.name);
  return names;
}

// A material named by a component must be defined in [materials]; suggest the nearest defined name.
void check_material_ref(const ModelSpec& spec, const TomlTable& t, std::string_view key, int line,
                        const std::string& ref) {
  if (spec.material_index(ref) >= 0) return;
  std::string msg = "material '" + ref + "' is not defined in [materials]";
  const std::string near = closest_match(ref, material_names(spec));
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  else if (spec.materials.empty()) msg += " (the file defines no materials)";
  t.fail_at(line, key, msg);
}

fs::path resolve_mesh(const TomlTable& t, const fs::path& model_dir) {
  const std::string text = t.required_string("mesh");
  fs::path p(text);
  if (p.is_relative()) p = model_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) t.fail("mesh", "missing mesh file '" + p.string() + "'");
  return p;
}

// `tessellation = { linear, angular }`: STEP/IGES deflections, linear in model units (stored in metres).
void read_tessellation(const TomlTable& t, ComponentSpec& c, double unit_scale) {
  const toml::table* tt = t.table("tessellation");
  if (!tt) return;
  if (!is_cad_mesh(c.mesh))
    t.fail("tessellation", "applies to STEP and IGES meshes only (.step, .stp, .iges, .igs), not to '" +
                               c.mesh.filename().string() + "'");
  const TomlTable tess(*tt, t.file(), "the tessellation of " + t.where());
  tess.reject_unknown(kTessellationKeys);
  if (auto linear = tess.positive("linear")) c.tessellation_linear = *linear * unit_scale;
  if (auto angular = tess.number("angular")) {
    if (!(*angular > 0.0 && *angular < M_PI))
      tess.fail("angular", "is in radians and must be in (0, pi), got " + format_number(*angular));
    c.tessellation_angular = *angular;
  }
}

ComponentSpec read_component(const toml::table& raw, size_t index, ModelSpec& spec, const fs::path& model_dir,
                             const std::string& file) {
  // Name the component in messages as soon as its name is known to be a string; its number otherwise.
  const toml::node* name_node = raw.get("name");
  const bool named = name_node && name_node->is_string() && !name_node->as_string()->get().empty();
  const TomlTable first(raw, file,
                        named ? "[[components]] '" + name_node->as_string()->get() + "'"
                              : "[[components]] #" + std::to_string(index + 1));
  first.reject_unknown(kComponentKeys);
  ComponentSpec c;
  c.name = first.required_string("name");
  c.line = first.line();
  const TomlTable& t = first;
  c.mesh = resolve_mesh(t, model_dir);
  c.material = t.required_string("material");
  check_material_ref(spec, t, "material", t.key_line("material"), c.material);
  if (auto back = t.string("back_material")) {
    check_material_ref(spec, t, "back_material", t.key_line("back_material"), *back);
    c.back_material = *back;
  }
  if (const toml::table* map = t.table("materials")) {
    const TomlTable mt(*map, file, "the materials map of [[components]] '" + c.name + "'");
    std::vector<std::tuple<int, int, std::string>> order;  // toml++ sorts keys; globs go by file position
    for (auto&& [k, v] : *map) {
      const std::string mesh_name(k.str());
      const std::string target = *mt.string(mesh_name);  // value must be a string naming a model material
      check_material_ref(spec, mt, mesh_name, static_cast<int>(k.source().begin.line), target);
      c.material_map[mesh_name] = target;
      order.emplace_back(static_cast<int>(k.source().begin.line), static_cast<int>(k.source().begin.column),
                         mesh_name);
    }
    std::stable_sort(order.begin(), order.end());
    for (auto& [line, column, key] : order) c.material_keys.push_back(std::move(key));
  }
  read_tessellation(t, c, spec.unit_scale);
  c.translate = t.vec3("translate").value_or(Eigen::Vector3d::Zero()) * spec.unit_scale;
  c.rotate_deg = t.vec3("rotate_deg").value_or(Eigen::Vector3d::Zero());
  return c;
}

void read_components(const TomlTable& top, ModelSpec& spec, const fs::path& model_dir) {
  const toml::node* n = top.node("components");
  if (!n)
    throw InputError(located(top.file(), 0,
                             "no [[components]]: the model needs at least one component with a mesh"));
  if (n->is_array() && n->as_array()->empty())
    top.fail("components", "no components: the model needs at least one component with a mesh");
  if (!n->is_array_of_tables())
    top.fail("components", "expected an array of tables written [[components]], got " +
                               detail::toml_type_name(*n));
  const toml::array& arr = *n->as_array();
  std::set<std::string> seen_names;
  for (size_t i = 0; i < arr.size(); ++i) {
    ComponentSpec c = read_component(*arr.get(i)->as_table(), i, spec, model_dir, top.file());
    if (!seen_names.insert(c.name).second) {
      const TomlTable t(*arr.get(i)->as_table(), top.file(), "[[components]] #" + std::to_string(i + 1));
      t.fail("name", "duplicate component name '" + c.name + "'");
    }
    spec.components.push_back(std::move(c));
  }
}

void read_drag(const TomlTable& top, ModelSpec& spec) {
  const toml::table* d = top.table("drag");
  if (!d) return;
  const TomlTable t(*d, top.file(), "[drag]");
  t.reject_unknown(kDragKeys);
  spec.drag.line = t.line();
  if (auto model = t.string("model")) {
    if (std::find(kDragModels.begin(), kDragModels.end(), *model) == kDragModels.end()) {
      std::string msg = "unknown drag model '" + *model + "' (valid: flat_plate, newton, sentman, "
                        "schaaf_chambre, cook)";
      const std::string near = closest_match(*model, kDragModels);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      t.fail("model", msg);
    }
    spec.drag.model = *model;
  }
  spec.drag.speed_ratio = t.positive("speed_ratio");
  spec.drag.temperature = t.positive("temperature");
  spec.drag.velocity = t.positive("velocity");
  spec.drag.molar_mass = t.positive("molar_mass");
}

void read_rays(const TomlTable& top, ModelSpec& spec) {
  const toml::table* r = top.table("rays");
  if (!r) return;
  const TomlTable t(*r, top.file(), "[rays]");
  t.reject_unknown(kRayKeys);
  if (auto px = t.positive("pixel")) spec.rays.pixel = *px * spec.unit_scale;
  if (auto tol = t.positive("tolerance")) {
    if (*tol >= 1.0) t.fail("tolerance", "is relative to |F| and must be < 1, got " + format_number(*tol));
    spec.rays.tolerance = *tol;
  }
  if (auto depth = t.integer_in("max_depth", 0, 8)) spec.rays.max_depth = static_cast<int>(*depth);
  if (auto method = t.string("method")) {
    if (*method != "auto" && *method != "first-hit" && *method != "exact-sum")
      t.fail("method", "expected \"auto\", \"first-hit\" or \"exact-sum\", got \"" + *method + "\"");
    spec.rays.method = *method;
  }
  if (auto b = t.integer_in("bounces", 0, 16)) spec.rays.bounces = static_cast<int>(*b);
  if (auto m = t.integer_in("diffuse_samples", 0, 1024)) spec.rays.diffuse_samples = static_cast<int>(*m);
}

void read_mass(const TomlTable& top, ModelSpec& spec) {
  const toml::table* m = top.table("mass");
  if (!m) return;
  const TomlTable t(*m, top.file(), "[mass]");
  t.reject_unknown(kMassKeys);
  spec.mass = t.positive("mass");
  spec.inertia = t.mat3("inertia");
  if (spec.inertia) {
    // An inertia tensor is symmetric by definition; an asymmetric one is a typing error.
    const double tol = 1e-9 * std::max(1.0, spec.inertia->cwiseAbs().maxCoeff());
    if ((*spec.inertia - spec.inertia->transpose()).cwiseAbs().maxCoeff() > tol)
      t.fail("inertia", "the inertia tensor must be symmetric (I_ij = I_ji)");
  }
  spec.residual_dipole = t.vec3("residual_dipole");
  spec.wheel_momentum = t.vec3("wheel_momentum");
}

std::string read_model_text(const fs::path& path, const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(located(file, 0, "model file not found"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located(file, 0, "cannot open model file"));
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

toml::table parse_toml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(std::string_view(text), std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(file + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace

ModelSpec parse_model_text(std::string_view text, const fs::path& path) {
  ModelSpec spec;
  spec.file = path;
  const std::string file = path.string();
  const toml::table root = parse_toml(text, file);
  const TomlTable top(root, file, "");
  top.reject_unknown(kTopKeys);

  spec.name = top.string("name").value_or(path.stem().string());
  spec.description = top.string("description").value_or("");
  spec.units = top.string("units").value_or("m");
  spec.unit_scale = unit_scale(spec.units, located(file, top.key_line("units"), "key 'units'"));
  spec.reference_point = top.vec3("reference_point").value_or(Eigen::Vector3d::Zero()) * spec.unit_scale;

  spec.materials = read_materials(top);
  const fs::path model_dir = fs::absolute(path).parent_path();
  read_components(top, spec, model_dir);
  read_drag(top, spec);
  read_rays(top, spec);
  read_mass(top, spec);

  // A defined but unused material is harmless but usually a misspelt reference elsewhere.
  std::set<std::string> used;
  for (const auto& c : spec.components) {
    used.insert(c.material);
    if (c.back_material) used.insert(*c.back_material);
    for (const auto& [k, v] : c.material_map) used.insert(v);
  }
  for (const auto& m : spec.materials)
    if (!used.count(m.name))
      spec.warnings.push_back(file + ": material '" + m.name + "' is defined but no component uses it");
  return spec;
}

namespace {

ModelSpec load_toml_model(const fs::path& path) { return parse_model_text(read_model_text(path, path.string()), path); }

// Any path not ending in .toml is a mesh: one black absorber material, one component, metres, origin.
ModelSpec bare_mesh_model(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(located(path.string(), 0, "mesh file not found"));
  ModelSpec spec;
  spec.file = path;
  spec.name = path.stem().string();
  Material m;
  m.name = "default";
  m.specular = 0.0;
  m.diffuse = 0.0;
  m.drag_cd = 2.2;
  spec.materials.push_back(m);
  ComponentSpec c;
  c.name = spec.name;
  c.mesh = fs::absolute(path).lexically_normal();
  c.material = "default";
  spec.components.push_back(c);
  return spec;
}

}  // namespace

ModelSpec load_model_spec(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext == ".toml" ? load_toml_model(path) : bare_mesh_model(path);
}

}  // namespace facetray
