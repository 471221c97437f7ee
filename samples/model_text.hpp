#pragma once
// The pieces of TOML text every sample's model file is written from (samples/sample.cpp for the sat,
// samples/attitude_write.cpp for the attitude samples): deterministic numbers, material and component blocks.
#include <Eigen/Core>
#include <map>
#include <string>

namespace facetray::sample_text {

// Fixed-decimal text without trailing zeros ("0.85", "2.0"), and never "-0.0": the files must be deterministic.
std::string num(double v, int decimals);
// "[x, y, z]" of num().
std::string vec(const Eigen::Vector3d& v, int decimals);

struct MaterialText {
  std::string name, comment;
  double specular, diffuse, drag_cd, accommodation, wall_temperature;
};
// "[materials.NAME]   # COMMENT" and its five coefficients, then a blank line.
std::string material_block(const MaterialText& m);

struct ComponentText {
  std::string name, triangles;  // triangles: the count as the header comment shows it
  std::string material, back_material;
  std::map<std::string, std::string> material_map;
  std::string translate;        // "[x, y, z]"
};
// "[[components]]   # N triangles", name, mesh = "NAME.obj", material, back_material and materials when set,
// translate, then a blank line.
std::string component_block(const ComponentText& c);

}  // namespace facetray::sample_text
