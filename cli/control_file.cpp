// The RCD control file reader (cli/control_file.hpp; docs/simulate.md, "RCD control file").
#include "cli/control_file.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "environment/attitude.hpp"
#include "geometry/model_toml.hpp"
#include "tables/input_error.hpp"

namespace facetray::cli {
namespace {

using detail::TomlTable;

constexpr double kMinUpdateInterval = 1e-3;  // s: a floor that keeps t + interval > t over any run

Eigen::Vector3d parse_axis(const TomlTable& t, const std::string& key) {
  const std::string s = t.required_string(key);
  try {
    return env::parse_body_axis(s, key);
  } catch (const InputError&) {
    t.fail(key, "expected one of +x, -x, +y, -y, +z, -z, got '" + s + "'");
  }
}

// { specular = S, diffuse = D }: both in [0, 1], S + D <= 1 (the rest is absorbed).
void parse_state(const TomlTable& panel, const std::string& key, double& specular, double& diffuse) {
  const toml::table* raw = panel.table(key);
  if (!raw) panel.fail(key, "missing required key (a table { specular = S, diffuse = D })");
  const TomlTable t(*raw, panel.file(), panel.where() + " " + key);
  t.reject_unknown({"specular", "diffuse"});
  const auto s = t.number_in("specular", 0.0, 1.0), d = t.number_in("diffuse", 0.0, 1.0);
  if (!s || !d) panel.fail(key, "needs both specular and diffuse");
  if (*s + *d > 1.0 + 1e-12) panel.fail(key, "specular + diffuse must not exceed 1");
  specular = *s;
  diffuse = *d;
}

}  // namespace

dyn::RcdSettings load_rcd_settings(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open the RCD control file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_rcd_settings(text.str(), file);
}

dyn::RcdSettings parse_rcd_settings(std::string_view text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(file + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  const TomlTable top(root, file, "");
  top.reject_unknown({"rcd"});
  const toml::table* rcd_raw = top.table("rcd");
  if (!rcd_raw) throw InputError(file + ": missing the [rcd] table");
  const TomlTable rcd(*rcd_raw, file, "[rcd]");
  rcd.reject_unknown({"target", "kp", "kd", "deadband", "update_interval", "panels"});
  dyn::RcdSettings s;
  s.source = file;
  s.target = rcd.required_string("target");
  const auto kp = rcd.number_in("kp", 0.0, 1e6), kd = rcd.number_in("kd", 0.0, 1e9);
  if (!kp) rcd.fail("kp", "missing required key (N m per rad, >= 0)");
  if (!kd) rcd.fail("kd", "missing required key (N m s per rad, >= 0)");
  s.kp = *kp;
  s.kd = *kd;
  s.deadband = rcd.number_in("deadband", 0.0, 1e6).value_or(0.0);
  const auto interval = rcd.number_in("update_interval", kMinUpdateInterval, 1e9);
  if (!interval) rcd.fail("update_interval", "missing required key (s between controller updates, >= 1e-3)");
  s.update_interval = *interval;
  const toml::array* panels = rcd.array("panels");
  if (!panels || panels->empty()) rcd.fail("panels", "needs at least one [[rcd.panels]] entry");
  if (panels->size() > static_cast<size_t>(dyn::kMaxRcdPanels))
    rcd.fail("panels", "at most " + std::to_string(dyn::kMaxRcdPanels) + " panels (one table per state: 2^N)");
  std::set<std::string> seen;
  int index = 0;
  for (const auto& node : *panels) {
    ++index;
    const toml::table* raw = node.as_table();
    if (!raw) rcd.fail("panels", "entry " + std::to_string(index) + " is not a table");
    const TomlTable t(*raw, file, "[[rcd.panels]] " + std::to_string(index));
    t.reject_unknown({"material", "axis", "on", "off"});
    dyn::RcdPanel p;
    p.material = t.required_string("material");
    if (!seen.insert(p.material).second) t.fail("material", "'" + p.material + "' is switched by two panels");
    p.axis = parse_axis(t, "axis");
    parse_state(t, "on", p.on_specular, p.on_diffuse);
    parse_state(t, "off", p.off_specular, p.off_diffuse);
    s.panels.push_back(p);
  }
  return s;
}

}  // namespace facetray::cli
