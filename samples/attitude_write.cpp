// The attitude samples' model files, the CubeSail's controller file, and `facetray sample NAME`'s writer.
#include <cstdio>

#include "geometry/error.hpp"
#include "samples/attitude_samples.hpp"
#include "samples/model_text.hpp"

namespace facetray {

namespace fs = std::filesystem;

namespace {

using sample_text::num;
using sample_text::vec;

// Three significant digits in exponent form ("1.28e-04"), as TOML 1.0 reads it.
std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

// "key = value" padded so that the comments line up, as in docs/simulate.md's example.
std::string keyed(const std::string& key_value, const std::string& comment) {
  std::string s = key_value;
  if (s.size() < 26) s.append(26 - s.size(), ' ');
  return s + "# " + comment + "\n";
}

// Sentman free-molecular flow at about 400 km, moderate solar activity: V = 7.67 km/s, exospheric temperature
// 1000 K, atomic oxygen dominant (mean molar mass 16 g/mol; NRLMSISE-00 gives 15-17 there). s = 7.5.
const char* kDrag =
    "[drag]   # free-molecular flow at about 400 km (docs/sample-spacecraft.md)\n"
    "model = \"sentman\"\n"
    "velocity = 7670.0      # m/s, circular orbit at 400 km\n"
    "temperature = 1000.0   # K, exospheric, moderate solar activity\n"
    "molar_mass = 16.0      # g/mol, atomic oxygen dominates at 400 km\n\n";

}  // namespace

std::string attitude_model_toml(const AttitudeSample& s) {
  size_t triangles = 0;
  for (const SamplePart& p : s.parts) triangles += p.mesh.size();
  std::string t;
  t += "# facetray attitude sample '" + s.name + "' (docs/sample-spacecraft.md), written by `facetray sample " +
       s.name + "`.\n";
  t += "# " + std::to_string(triangles) + " triangles, metres; each mesh is in body coordinates or placed by "
       "`translate` (no rotation).\n";
  for (const std::string& line : s.frame_comment) t += "# " + line + "\n";
  t += "name = \"" + sample_stem(s.name) + "\"\n";
  t += "description = \"" + s.description + "\"\n";
  t += "units = \"m\"\n";
  t += "reference_point = " + vec(s.mass.centre_of_mass, 6) + "   # the centre of mass of the mass budget\n\n";
  for (const SampleMaterial& m : s.materials)
    t += sample_text::material_block(
        {m.name, m.what, m.specular, m.diffuse, m.drag_cd, m.accommodation, m.wall_temperature});
  for (const SamplePart& p : s.parts)
    t += sample_text::component_block({p.name, std::to_string(p.mesh.size()), p.material, p.back_material,
                                       p.material_map, vec(p.translate, 6)});
  t += kDrag;
  t += "[rays]\ntolerance = 3e-3   # relative force error: the solver picks the pixel (docs/solver.md)\n";
  t += "pixel = " + num(s.pixel, 4) + "   # metres: where that search starts, sized for the smallest part\n\n";
  t += "[mass]   # the mass budget in docs/sample-spacecraft.md\n";
  t += "mass = " + num(s.mass.mass, 6) + "   # kg\n";
  t += "inertia = [";
  for (int i = 0; i < 3; ++i) {
    t += std::string(i ? ", " : "") + "[";
    for (int j = 0; j < 3; ++j) t += std::string(j ? ", " : "") + num(s.mass.inertia(i, j), 6);
    t += "]";
  }
  t += "]   # kg m^2 about the reference point, body axes\n";
  if (s.wheel_momentum)
    t += "wheel_momentum = " + vec(*s.wheel_momentum, 3) + "   # N m s, the rotor's momentum relative to the body\n";
  return t;
}

std::string cubesail_control_toml(const RcdDesign& d) {
  auto state = [](double sp, double di) { return "{ specular = " + num(sp, 2) + ", diffuse = " + num(di, 2) + " }"; };
  std::string t;
  t += "# Reflectivity-control law for the CubeSail (docs/simulate.md, \"RCD control\")\n";
  t += "# Written by `facetray sample cubesail`; the gains are sized in docs/sample-spacecraft.md (\"cubesail\").\n";
  t += "[rcd]\n";
  t += keyed("target = \"sun:axis=+x\"", "the attitude the law points at, `orbit --attitude` syntax");
  t += keyed("kp = " + sci(d.kp), "N m per rad of attitude error");
  t += keyed("kd = " + sci(d.kd), "N m per rad/s of rate error");
  t += keyed("deadband = " + sci(d.deadband), "N m: |u_a| below it leaves the panels of axis a off");
  t += keyed("update_interval = " + num(d.update_interval, 1),
             "s between controller updates; the panel states hold in between");
  // r x F with F along -X (Sun at +X): a brighter strip at +y turns about +z, at +z about -y (docs).
  const std::pair<const char*, const char*> panels[] = {
      {"rcd_py", "+z"}, {"rcd_my", "-z"}, {"rcd_pz", "-y"}, {"rcd_mz", "+y"}};
  for (const auto& [material, axis] : panels) {
    t += "\n[[rcd.panels]]\n";
    t += "material = \"" + std::string(material) + "\"\n";
    t += keyed("axis = \"" + std::string(axis) + "\"",
               "the body torque axis this panel adds to when switched on (specular)");
    t += "on = " + state(d.on_specular, d.on_diffuse) + "\n";
    t += "off = " + state(d.off_specular, d.off_diffuse) + "\n";
  }
  return t;
}

std::vector<std::string> attitude_sample_files(const AttitudeSample& s) {
  std::vector<std::string> files = {sample_stem(s.name) + ".toml"};
  for (const SamplePart& p : s.parts) files.push_back(p.name + ".obj");
  for (const auto& f : s.extra_files) files.push_back(f.first);
  return files;
}

fs::path write_named_sample(const std::string& name, const fs::path& dir, const SampleOptions& options, bool force) {
  check_sample_name(name);
  if (name == "sat") return write_sample(dir, options, force);
  const AttitudeSample s = build_attitude_sample(name);
  return write_sample_files(dir, sample_stem(name) + ".toml", attitude_model_toml(s), s.parts, s.extra_files, force);
}

}  // namespace facetray
