// What a table holds per grid node: unique directions, channels, values, model hash and metadata.
#include "solver/table_builder.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "solver/facet_laws.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------- grid nodes

GridNodes::GridNodes(const Grid& grid) : grid_(grid), n_az_(grid.n_az()), n_el_(grid.n_el()) {
  unique_ = static_cast<size_t>(n_el_ - 2) * static_cast<size_t>(n_az_ - 1) + 2;
}

size_t GridNodes::unique_of(int i, int j) const {
  if (j == 0) return 0;
  if (j == n_el_ - 1) return 1;
  return 2 + static_cast<size_t>(j - 1) * static_cast<size_t>(n_az_ - 1) + static_cast<size_t>(i == n_az_ - 1 ? 0 : i);
}

void GridNodes::node_of(size_t u, int& i, int& j) const {
  if (u < 2) {
    i = 0;
    j = u == 0 ? 0 : n_el_ - 1;
    return;
  }
  j = 1 + static_cast<int>((u - 2) / static_cast<size_t>(n_az_ - 1));
  i = static_cast<int>((u - 2) % static_cast<size_t>(n_az_ - 1));
}

size_t GridNodes::multiplicity(size_t u) const {
  if (u < 2) return static_cast<size_t>(n_az_);  // a whole pole row
  int i, j;
  node_of(u, i, j);
  return i == 0 ? 2 : 1;  // -180 and +180
}

Eigen::Vector3d GridNodes::direction(size_t u) const {
  int i, j;
  node_of(u, i, j);
  return grid_.direction(i, j);
}

// ------------------------------------------------------------------------------------ channels and values

std::vector<std::string> table_channels(const ModelSpec& spec, bool basis, bool rate_derivatives) {
  std::vector<std::string> out = channel::required();
  out.insert(out.end(), channel::error.begin(), channel::error.end());
  if (basis)
    for (const auto& m : spec.materials)
      for (const auto& term : channel::basis_terms)
        for (const char* q : {"force", "torque"})
          for (int a = 0; a < 3; ++a) out.push_back(channel::basis_channel(m.name, term, q, a));
  if (rate_derivatives) {
    const std::vector<std::string> rate = channel::drag_rate();
    out.insert(out.end(), rate.begin(), rate.end());
  }
  return out;
}

void direction_values(const DirectionResult& r, bool basis, float* out, bool rate_derivatives) {
  auto put = [&out](const Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) *out++ = static_cast<float>(v[a]);
  };
  // Order of channel::required(), then channel::error.
  put(r.srp.force);
  put(r.srp.torque);
  put(r.drag.force);
  put(r.drag.torque);
  *out++ = static_cast<float>(r.lit_area);
  for (double e : {r.err_srp_force, r.err_srp_torque, r.err_drag_force, r.err_drag_torque})
    *out++ = static_cast<float>(e);
  if (basis)
    for (const MaterialBasis& b : r.basis)
      for (const Wrench* w : {&b.absorb, &b.specular, &b.diffuse, &b.drag}) {  // channel::basis_terms order
        put(w->force);
        put(w->torque);
      }
  if (!rate_derivatives) return;
  for (const Eigen::Matrix3d* m : {&r.drag_rate.force, &r.drag_rate.torque})  // channel::drag_rate() order
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) *out++ = static_cast<float>((*m)(i, k));
}

// ------------------------------------------------------------------------------------------ metadata, hash

std::string solver_settings_json(const SolverSettings& s) {
  // error_sigmas: what the error channels mean (tables before it held 3 sigma; docs/solver.md).
  nlohmann::json j = {{"pixel", s.pixel},       {"tolerance", s.tolerance}, {"max_depth", s.max_depth},
                            {"adaptive", s.adaptive}, {"jitter", s.jitter},       {"seed", s.seed},
                            {"basis", s.basis},       {"error_sigmas", kErrorSigmas},
                            {"method", to_string(s.method)}};
  // Only when set: tables of the classic law keep the settings, and so the model hash, they always had.
  if (s.bounces > 0) j["bounces"] = s.bounces;
  if (s.bounces > 0 && s.diffuse_samples > 0) j["diffuse_samples"] = s.diffuse_samples;
  if (s.rate_derivatives) j["rate_derivatives"] = true;
  if (s.body_rate) j["body_rate"] = {s.body_rate->x(), s.body_rate->y(), s.body_rate->z()};  // omega / V, 1/m
  return j.dump();  // keys sorted, shortest round-trip numbers: deterministic
}

namespace {

// FNV-1a 64 (Fowler, Noll, Vo): stable across platforms and runs, enough to tell inputs apart.
struct Fnv1a {
  uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const char* p, size_t n) {
    for (size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 0x100000001b3ULL;
  }
  void u64(uint64_t v) {
    char b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<char>(v >> (8 * k));
    bytes(b, 8);
  }
  void str(const std::string& s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
};

// The file's size, then its bytes, streamed (meshes can be hundreds of MB).
void hash_file(Fnv1a& f, const fs::path& p) {
  std::error_code ec;
  const uintmax_t size = fs::file_size(p, ec);
  std::ifstream in(p, std::ios::binary);
  if (ec || !in) throw InputError(p.string() + ": cannot read the file to hash the model");
  f.u64(size);
  std::vector<char> buf(1 << 20);
  uintmax_t seen = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<size_t>(in.gcount());
    f.bytes(buf.data(), n);
    seen += n;
  }
  if (in.bad() || seen != size) throw InputError(p.string() + ": cannot read the file to hash the model");
}

}  // namespace

std::string model_hash(const ModelSpec& spec, const SolverSettings& settings) {
  Fnv1a f;
  f.str("facetray model hash 1");  // version of this recipe
  hash_file(f, spec.file);
  f.u64(spec.components.size());
  for (const auto& c : spec.components) hash_file(f, c.mesh);
  f.str(solver_settings_json(settings));
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

std::map<std::string, std::string> table_metadata(const ModelSpec& spec, const SolverSettings& s,
                                                  const std::string& hash) {
  nlohmann::json materials = nlohmann::json::object();
  for (const auto& m : spec.materials)
    materials[m.name] = {{"specular", m.specular},
                         {"diffuse", m.diffuse},
                         {"drag_cd", m.drag_cd},
                         {"accommodation", m.accommodation},
                         {"wall_temperature", m.wall_temperature},
                         {"sigma_n", m.sigma_n},
                         {"sigma_t", m.sigma_t}};
  for (const auto& m : spec.materials) {  // only when set, so that earlier tables' metadata stays as it was
    if (m.emissivity) materials[m.name]["emissivity"] = *m.emissivity;
    if (m.thermal == Material::Thermal::equilibrium) materials[m.name]["thermal"] = "equilibrium";
  }
  const physics::DragEnvironment env = physics::resolve_drag(spec.drag, spec.file.string());
  nlohmann::json drag = nlohmann::json::object();
  if (env.model != physics::DragModel::flat_plate && env.model != physics::DragModel::newton) {
    drag["speed_ratio"] = env.speed_ratio;
    drag["temperature"] = env.temperature;
  }
  return {{meta::model_name, spec.name},
          {meta::model_hash, hash},
          {meta::materials, materials.dump()},
          {meta::drag_model, physics::to_string(env.model)},
          {meta::drag_parameters, drag.dump()},
          {meta::solver_settings, solver_settings_json(s)}};
}

TableData table_from_unique(const GridNodes& nodes, const std::vector<std::string>& channels,
                            const std::vector<float>& values, std::map<std::string, std::string> metadata,
                            const Eigen::Vector3d& reference_point) {
  const Grid& grid = nodes.grid();
  const size_t N = grid.size(), C = channels.size();
  TableData t;
  t.grid = grid;
  t.channels = channels;
  t.values.assign(C * N, 0.0f);
  for (int j = 0; j < grid.n_el(); ++j)
    for (int i = 0; i < grid.n_az(); ++i) {
      const float* v = values.data() + nodes.unique_of(i, j) * C;
      const size_t at = grid.index(i, j);
      for (size_t c = 0; c < C; ++c) t.values[c * N + at] = v[c];
    }
  t.metadata = std::move(metadata);
  t.reference_point = reference_point;
  return t;
}

}  // namespace facetray
