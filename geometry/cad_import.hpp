#pragma once
// STEP and IGES import through OpenCASCADE (docs/step-iges.md): parts, placements and colours from the XCAF
// document, tessellated with BRepMesh. Without OpenCASCADE (FACETRAY_WITH_OCCT off) every read is refused clearly.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh.hpp"

namespace facetray {

// .step, .stp, .iges, .igs in any case: the meshes read through OpenCASCADE.
inline bool is_cad_mesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs";
}

// False when this facetray was built without OpenCASCADE (read_cad then always throws).
bool cad_import_available();

// Defaults when a component sets no `tessellation` (docs/step-iges.md says why): keep the area change of a
// surface near 1e-3 of its area, below the solver's default tolerance (3e-3).
inline constexpr double kCadDefaultLinearRelative = 1e-3;  // of the file's bounding-box diagonal
inline constexpr double kCadDefaultAngular = 0.1;         // radians

struct CadTessellation {
  double linear = 0.0;   // chord deflection, metres; 0 = kCadDefaultLinearRelative x bbox diagonal
  double angular = 0.0;  // radians, in (0, pi); 0 = kCadDefaultAngular
};

// One material slot of the RawMesh: one placed instance of a part, one colour (faces may carry their own).
struct CadPart {
  std::string name;          // the part's (product's) name, else its instance's, else "part N"
  std::string colour;        // "#RRGGBB" (upper-case hex), "" when the file gives none
  uint64_t triangles = 0;    // as tessellated
  double brep_area = 0.0;    // m^2, exact B-rep area of its faces (BRepGProp)
  double mesh_area = 0.0;    // m^2, area of its triangles
  // Filled by build_geometry:
  uint64_t kept_triangles = 0;  // after degenerate triangles are dropped
  std::string material;         // the model material its triangles got
};

// What the import did, for `facetray inspect` and the solver's error estimate.
struct CadReport {
  std::string format;            // "STEP" | "IGES"
  std::string file_unit;         // the file's declared length unit: "mm", "m", "in", ...; "" when unknown
  double file_unit_scale = 0.0;  // metres per file unit; 0 when unknown
  std::string model_units;       // the model's units the geometry was converted to
  double linear = 0.0;           // chord deflection used, metres
  double angular = 0.0;          // angular deflection used, radians
  double tessellation_area = 0.0;  // m^2: sum over faces of |B-rep area - triangulated area|
  std::vector<CadPart> parts;    // one per RawMesh material slot, same order
};

// Reads a STEP or IGES file, tessellates it and returns its triangles in the model's units (metres /
// model_unit_scale), wound outward on closed solids. Material slot i is report->parts[i]; its material name is
// the part name and RawMesh::material_colours[i] its colour. Throws InputError naming the file.
RawMesh read_cad(const std::filesystem::path& path, const CadTessellation& tessellation, double model_unit_scale,
                 const std::string& model_units, CadReport* report);

}  // namespace facetray
