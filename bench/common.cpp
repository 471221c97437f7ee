// Shared benchmark helpers: models, options, clocks, directions, text tables and JSON output.
#include "bench/common.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "samples/sample.hpp"
#include "tables/exr_io.hpp"
#include "tables/table_data.hpp"
#include "tables/text_io.hpp"

namespace facetray::bench {

namespace fs = std::filesystem;

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--work") {
      o.work = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--full") {
      o.full = true;
    } else if (a == "--threads") {
      o.threads = std::stoi(value());
    } else if (a == "--models") {
      std::stringstream s(value());
      for (std::string m; std::getline(s, m, ',');)
        if (!m.empty()) o.models.push_back(m);
    } else {
      o.rest.push_back(a);
    }
  }
  return o;
}

std::vector<std::string> models_or(const Options& o, std::vector<std::string> defaults) {
  return o.models.empty() ? defaults : o.models;
}

namespace {

// The sample is written once per triangle count; its model file is written last, so its presence means done.
fs::path sample_model(int64_t triangles, const fs::path& work) {
  const fs::path dir = work / ("sample-" + std::to_string(triangles));
  const fs::path model = dir / "sample-sat.toml";
  if (fs::exists(model)) return model;
  fs::create_directories(dir);
  return write_sample(dir, SampleOptions{triangles}, true);
}

// WORK/NAME/NAME.toml holding `toml`, written atomically.
fs::path write_model(const fs::path& work, const std::string& name, const std::string& toml) {
  fs::create_directories(work / name);
  const fs::path model = work / name / (name + ".toml");
  text::write_atomically(model, [&](std::ostream& out) { out << toml; });
  return model;
}

// LRO as one model: the three pyRTX meshes share one frame already, so no component is moved.
fs::path lro_model(const fs::path& work) {
  const fs::path data = FACETRAY_BENCH_DATA;
  std::ostringstream t;
  t << "name = \"lro\"\nunits = \"m\"\n\n"
    << "[materials.mli]\nspecular = 0.10\ndiffuse = 0.50\n\n"
    << "[materials.cells]\nspecular = 0.05\ndiffuse = 0.15\n\n"
    << "[materials.kapton]\nspecular = 0.30\ndiffuse = 0.70\n\n";
  const std::pair<const char*, const char*> parts[] = {{"bus", "mli"}, {"SA", "cells"}, {"HGA", "kapton"}};
  for (const auto& [name, mat] : parts) {
    t << "[[components]]\nname = \"" << name << "\"\nmesh = \"" << (data / "lro" / (std::string(name) + ".obj")).string()
      << "\"\nmaterial = \"" << mat << "\"\n";
    if (std::string(name) == "SA") t << "back_material = \"kapton\"\n";
    t << "\n";
  }
  return write_model(work, "lro", t.str());
}

// Aquarius as one component of a specular and diffuse MLI-like material (the Draco glTF carries no optics), the
// same model tests/solver/test_reference_agreement.cpp checks.
fs::path aquarius_model(const fs::path& work) {
  std::ostringstream t;
  t << "name = \"aquarius\"\nunits = \"m\"\n\n[materials.mli]\nspecular = 0.25\ndiffuse = 0.35\n\n"
    << "[[components]]\nname = \"aquarius\"\nmesh = \""
    << (fs::path(FACETRAY_BENCH_DATA) / "aquarius" / "Aquarius_A.glb").string() << "\"\nmaterial = \"mli\"\n";
  return write_model(work, "aquarius", t.str());
}

}  // namespace

ModelRef model_ref(const std::string& name, const fs::path& work) {
  static const std::map<std::string, int64_t> samples = {
      {"sample", SampleOptions{}.target_triangles}, {"sample-10k", 10'000}, {"sample-100k", 100'000},
      {"sample-1m", 1'000'000}};
  if (auto it = samples.find(name); it != samples.end()) return {name, sample_model(it->second, work)};
  if (name == "aquarius") return {name, aquarius_model(work)};
  if (name == "lro") return {name, lro_model(work)};
  throw std::invalid_argument("unknown benchmark model '" + name +
                              "' (expected sample, sample-10k, sample-100k, sample-1m, aquarius or lro)");
}

double bounding_radius(const Geometry& g) {
  Eigen::AlignedBox3d box;
  for (const auto& v : g.vertices) box.extend(v);
  const Eigen::Vector3d c = box.center();
  double r2 = 0;
  for (const auto& v : g.vertices) r2 = std::max(r2, (v - c).squaredNorm());
  return std::sqrt(r2);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::vector<Eigen::Vector3d> fibonacci_directions(int n) {
  std::vector<Eigen::Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n;  // midpoints: no direction sits exactly on a pole
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

uint64_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return uint64_t(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

nlohmann::json machine_info() {
  nlohmann::json m;
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      m["cpu_model"] = line.substr(line.find(':') + 2);
      break;
    }
  m["logical_cpus"] = sysconf(_SC_NPROCESSORS_ONLN);
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) m["load_average_1m"] = load[0];
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  m["host"] = host;
  const std::time_t t = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  m["date"] = date;
  return m;
}

void TextTable::print(const std::string& title) const {
  std::vector<size_t> width;
  for (const auto& r : rows_) {
    width.resize(std::max(width.size(), r.size()), 0);
    for (size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  std::cout << "\n" << title << "\n";
  for (size_t i = 0; i < rows_.size(); ++i) {
    std::string line;
    for (size_t c = 0; c < rows_[i].size(); ++c) {
      const std::string& s = rows_[i][c];
      // First column left-aligned (names), the rest right-aligned (numbers).
      line += c == 0 ? s + std::string(width[c] - s.size(), ' ') : std::string(width[c] - s.size(), ' ') + s;
      if (c + 1 < rows_[i].size()) line += "  ";
    }
    std::cout << line << "\n";
    if (i == 0) {
      size_t total = 0;
      for (size_t w : width) total += w + 2;
      std::cout << std::string(total - 2, '-') << "\n";
    }
  }
  std::cout.flush();
}

std::string fmt(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string sci(double v, int precision) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(precision) << v;
  return s.str();
}

void write_synthetic_table(const fs::path& path, double scale, const Eigen::Vector3d& reference_point,
                           bool rate_derivatives) {
  TableData t;
  t.grid = Grid{1.0, 1.0};
  std::vector<std::string> names = channel::required();
  if (rate_derivatives)
    for (const std::string& c : channel::drag_rate()) names.push_back(c);
  for (const std::string& c : names) {
    float* p = t.add_channel(c);
    const size_t h = std::hash<std::string>{}(c) % 7;
    for (int j = 0; j < t.grid.n_el(); ++j)
      for (int i = 0; i < t.grid.n_az(); ++i) {
        const Eigen::Vector3d d = t.grid.direction(i, j);
        p[t.grid.index(i, j)] = float(scale * std::cos(double(h) + 2.0 * d.x()) * std::sin(1.0 + d.y() - d.z()));
      }
  }
  t.reference_point = reference_point;
  write_exr(t, path);
}

void write_json(const fs::path& path, const nlohmann::json& j) {
  if (path.empty()) return;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(dir);
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp-" + std::to_string(getpid()));
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace facetray::bench
