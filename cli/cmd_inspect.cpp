// `facetray inspect MODEL [--json]`: the assembled geometry and its mesh checks (docs/geometry.md).
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/command.hpp"
#include "cli/json_out.hpp"
#include "geometry/coincident_faces.hpp"
#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/stack_survey.hpp"

namespace facetray::cli {
namespace {

// Triangles per material name, every defined material listed (0 when unused).
std::map<std::string, uint64_t> count_materials(const Geometry& g, bool back) {
  std::map<std::string, uint64_t> counts;
  for (const auto& m : g.spec.materials) counts[m.name] = 0;
  for (size_t t = 0; t < g.size(); ++t)
    ++counts[g.spec.materials[back ? g.back_material(t) : g.front_material[t]].name];
  return counts;
}

uint64_t two_sided_count(const Geometry& g, uint32_t first, uint32_t count) {
  uint64_t n = 0;
  for (uint32_t t = first; t < first + count; ++t) n += g.two_sided[t];
  return n;
}

// What the mesh checks cannot see from the winding alone: coincident faces and how deep the surface stacks are.
struct Survey {
  CoincidenceReport coincident;
  StackSurvey stacks;
};

Survey survey(const Geometry& g, bool rays) {
  Survey s;
  s.coincident = find_coincident_faces(g);
  s.stacks.component_deepest.assign(g.components.size(), 0);
  if (rays) {
    const Scene scene(g);
    s.stacks = survey_stacks(scene, cube_directions(), scene.radius() / 256.0);
  }
  return s;
}

// STEP/IGES components: the file's unit, the tessellation and each part's triangles and material.
nlohmann::json cad_json(const CadReport& cad, double unit_scale) {
  nlohmann::json parts = nlohmann::json::array();
  for (const CadPart& p : cad.parts)
    parts.push_back({{"name", p.name},
                     {"colour", p.colour.empty() ? nlohmann::json() : nlohmann::json(p.colour)},
                     {"triangles", p.kept_triangles},
                     {"material", p.material},
                     {"brep_area", p.brep_area},
                     {"mesh_area", p.mesh_area}});
  return {{"format", cad.format},
          {"file_unit", cad.file_unit.empty() ? nlohmann::json() : nlohmann::json(cad.file_unit)},
          {"file_unit_scale", cad.file_unit_scale > 0.0 ? nlohmann::json(cad.file_unit_scale) : nlohmann::json()},
          {"model_units", cad.model_units},
          {"tessellation", {{"linear", cad.linear / unit_scale}, {"angular", cad.angular}}},
          {"tessellation_area", cad.tessellation_area},
          {"parts", parts}};
}

bool has_cad(const Geometry& g) {
  for (const auto& c : g.components)
    if (c.cad) return true;
  return false;
}

nlohmann::json inspect_json(const Geometry& g, const Survey& sv) {
  const Eigen::AlignedBox3d box = g.bbox();
  nlohmann::json components = nlohmann::json::array();
  for (size_t i = 0; i < g.components.size(); ++i) {
    const ComponentInfo& c = g.components[i];
    components.push_back({{"name", c.name},
                          {"mesh", g.spec.components[i].mesh.string()},
                          {"triangles", c.triangle_count},
                          {"area", c.area},
                          {"orientation", c.orientation},
                          {"open_edges", c.open_edges},
                          {"nonmanifold_edges", c.nonmanifold_edges},
                          {"degenerate_dropped", c.degenerate_dropped},
                          {"two_sided_triangles", two_sided_count(g, c.first_triangle, c.triangle_count)},
                          {"shells", sv.coincident.components[i].shells},
                          {"duplicated_shells", sv.coincident.components[i].duplicated_shells},
                          {"coincident_pairs", sv.coincident.components[i].coincident_pairs},
                          {"coincident_pairs_with_other_components", sv.coincident.components[i].cross_component_pairs},
                          {"coincident_pairs_back_to_back", sv.coincident.components[i].opposed_pairs},
                          {"coincident_area", sv.coincident.components[i].coincident_area},
                          {"deepest_stack", sv.stacks.component_deepest[i]}});
    if (c.cad) components.back()["cad"] = cad_json(*c.cad, g.spec.unit_scale);
  }
  nlohmann::json out = {
      {"name", g.spec.name},
      {"file", g.spec.file.string()},
      {"units", g.spec.units},
      {"unit_scale", g.spec.unit_scale},
      {"triangles", g.size()},
      {"vertices", g.vertices.size()},
      {"area", g.total_area()},
      {"bbox", nlohmann::json::array({vec_json(box.min()), vec_json(box.max())})},
      {"bbox_diagonal", box.diagonal().norm()},
      {"reference_point", vec_json(g.spec.reference_point)},
      {"components", components},
      {"materials", count_materials(g, false)},
      {"back_materials", count_materials(g, true)},
      {"degenerate_dropped", g.degenerate_dropped},
      {"open_edges", g.open_edges},
      {"nonmanifold_edges", g.nonmanifold_edges},
      {"orientation", g.orientation},
      {"two_sided_triangles", two_sided_count(g, 0, static_cast<uint32_t>(g.size()))},
      {"coincident_pairs", sv.coincident.pairs},
      {"stack_survey",
       {{"directions", 26}, {"pixel", sv.stacks.pixel}, {"rays", sv.stacks.rays},
        {"deepest_stack", sv.stacks.deepest}, {"deepest_dir", vec_json(sv.stacks.deepest_dir)}}},
      {"units_warning", g.units_warning.empty() ? nlohmann::json() : nlohmann::json(g.units_warning)},
      {"warnings", g.warnings}};
  if (has_cad(g)) out["tessellation_area"] = g.tessellation_area;  // only with STEP/IGES components
  return out;
}

std::string vec_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(6) << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// "STEP length unit: mm, converted to the model's m", the deflections, then one line per part.
void print_cad(const Geometry& g) {
  std::cout << "\n";
  for (const ComponentInfo& c : g.components) {
    if (!c.cad) continue;
    const CadReport& k = *c.cad;
    std::cout << "cad         " << c.name << ": " << k.format << " length unit: "
              << (k.file_unit.empty() ? "unknown" : k.file_unit) << ", converted to the model's " << k.model_units
              << "; tessellation linear " << k.linear / g.spec.unit_scale << " " << g.spec.units << ", angular "
              << k.angular << " rad; area change " << k.tessellation_area << " m^2\n";
  }
  std::cout << "cad parts   " << std::left << std::setw(20) << "component" << std::setw(24) << "part"
            << std::setw(9) << "colour" << std::right << std::setw(10) << "triangles" << "  material\n";
  for (const ComponentInfo& c : g.components) {
    if (!c.cad) continue;
    for (const CadPart& p : c.cad->parts)
      std::cout << "            " << std::left << std::setw(20) << c.name << std::setw(24) << p.name << std::setw(9)
                << (p.colour.empty() ? "-" : p.colour) << std::right << std::setw(10) << p.kept_triangles << "  "
                << p.material << "\n";
  }
}

void print_text(const Geometry& g, const Survey& sv) {
  const Eigen::AlignedBox3d box = g.bbox();
  std::cout << std::setprecision(6);
  std::cout << "model       " << g.spec.name << " (" << g.spec.file.string() << ")\n"
            << "units       " << g.spec.units << " (" << g.spec.unit_scale << " m per unit)\n"
            << "triangles   " << g.size() << " (" << g.degenerate_dropped << " degenerate dropped), "
            << two_sided_count(g, 0, static_cast<uint32_t>(g.size())) << " two-sided\n"
            << "area        " << g.total_area() << " m^2\n"
            << "bbox        " << vec_text(box.min()) << " .. " << vec_text(box.max()) << " m, diagonal "
            << box.diagonal().norm() << " m\n"
            << "reference   " << vec_text(g.spec.reference_point) << " m\n"
            << "checks      " << g.open_edges << " open edges, " << g.nonmanifold_edges
            << " non-manifold edges, orientation " << g.orientation << "\n"
            << "coincident  " << sv.coincident.pairs << " overlapping coplanar face pairs\n"
            << "stacks      up to " << sv.stacks.deepest << " hits along one ray (26 directions, pixel "
            << sv.stacks.pixel << " m), first seen along " << vec_text(sv.stacks.deepest_dir) << "\n";
  if (!g.units_warning.empty()) std::cout << "units check " << g.units_warning << "\n";
  std::cout << "\ncomponents  " << std::left << std::setw(20) << "name" << std::right << std::setw(10)
            << "triangles" << std::setw(14) << "area m^2" << std::setw(8) << "shells" << std::setw(12)
            << "duplicated" << std::setw(12) << "coincident" << std::setw(8) << "stack"
            << "  orientation (open / non-manifold edges)\n";
  for (size_t i = 0; i < g.components.size(); ++i) {
    const ComponentInfo& c = g.components[i];
    const ComponentCoincidence& k = sv.coincident.components[i];
    std::cout << "            " << std::left << std::setw(20) << c.name << std::right << std::setw(10)
              << c.triangle_count << std::setw(14) << c.area << std::setw(8) << k.shells << std::setw(12)
              << k.duplicated_shells << std::setw(12) << k.coincident_pairs << std::setw(8)
              << sv.stacks.component_deepest[i] << "  " << c.orientation << " (" << c.open_edges << " / "
              << c.nonmanifold_edges << ")\n";
  }
  if (has_cad(g)) print_cad(g);
  std::cout << "\nmaterials   " << std::left << std::setw(20) << "name" << std::right << std::setw(10)
            << "triangles" << "\n";
  for (const auto& [name, n] : count_materials(g, false))
    std::cout << "            " << std::left << std::setw(20) << name << std::right << std::setw(10) << n << "\n";
  if (!g.warnings.empty()) {
    std::cout << "\nwarnings\n";
    for (const auto& w : g.warnings) std::cout << "  " << w << "\n";
  }
}

void run_inspect(const std::string& path, bool json, bool rays) {
  const Geometry g = load_geometry(path);  // InputError propagates: main() prints it and exits 2
  const Survey sv = survey(g, rays);
  if (json) std::cout << inspect_json(g, sv).dump(2) << "\n";
  else print_text(g, sv);
}

const Command kInspect("inspect", "Describe a model or mesh: triangles, area, bbox, materials and mesh checks",
                       [](CLI::App& sub) {
                         auto path = std::make_shared<std::string>();
                         auto json = std::make_shared<bool>(false);
                         auto no_rays = std::make_shared<bool>(false);
                         sub.add_option("model", *path, "Model file (.toml) or a bare mesh file")->required();
                         sub.add_flag("--json", *json, "Print JSON");
                         sub.add_flag("--no-rays", *no_rays,
                                      "Skip the surface-stack ray survey (no BVH is built; stack depths read 0)");
                         sub.callback([path, json, no_rays] { run_inspect(*path, *json, !*no_rays); });
                       });

}  // namespace
}  // namespace facetray::cli
