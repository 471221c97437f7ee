// TOML text pieces of the samples' model files (samples/model_text.hpp).
#include "samples/model_text.hpp"

#include <cstdio>

namespace facetray::sample_text {

std::string num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.push_back('0');
  }
  if (s == "-0.0") s = "0.0";
  return s;
}

std::string vec(const Eigen::Vector3d& v, int decimals) {
  return "[" + num(v.x(), decimals) + ", " + num(v.y(), decimals) + ", " + num(v.z(), decimals) + "]";
}

std::string material_block(const MaterialText& m) {
  std::string t = "[materials." + m.name + "]   # " + m.comment + "\n";
  t += "specular = " + num(m.specular, 2) + "\n";
  t += "diffuse = " + num(m.diffuse, 2) + "\n";
  t += "drag_cd = " + num(m.drag_cd, 2) + "\n";
  t += "accommodation = " + num(m.accommodation, 2) + "\n";
  t += "wall_temperature = " + num(m.wall_temperature, 1) + "\n\n";
  return t;
}

std::string component_block(const ComponentText& c) {
  std::string t = "[[components]]   # " + c.triangles + " triangles\n";
  t += "name = \"" + c.name + "\"\n";
  t += "mesh = \"" + c.name + ".obj\"\n";
  t += "material = \"" + c.material + "\"\n";
  if (!c.back_material.empty()) t += "back_material = \"" + c.back_material + "\"\n";
  if (!c.material_map.empty()) {
    t += "materials = {";
    bool first = true;
    for (const auto& [k, v] : c.material_map) {
      t += std::string(first ? " " : ", ") + "\"" + k + "\" = \"" + v + "\"";
      first = false;
    }
    t += " }\n";
  }
  t += "translate = " + c.translate + "\n\n";
  return t;
}

}  // namespace facetray::sample_text
