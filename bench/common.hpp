#pragma once
// Shared pieces of the facetray benchmarks (docs/performance.md): the benchmark models, command-line options,
// wall clocks, Fibonacci directions, fixed-width tables on stdout and the JSON result file.
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/geometry.hpp"

namespace facetray::bench {

// --work DIR (generated sample models are cached there), --json FILE, --full, --threads N, --models a,b,...
struct Options {
  std::filesystem::path work = std::filesystem::temp_directory_path() / "facetray-bench";
  std::filesystem::path json;     // "" = no JSON file
  bool full = false;              // full 1 deg builds and longer runs
  int threads = 0;                // 0 = every core
  std::vector<std::string> models;  // empty = the benchmark's default list
  std::vector<std::string> rest;    // anything not understood (a child-process role, say)
};
Options parse_options(int argc, char** argv);

// A benchmark model: a name for the tables, the file it loads from and how many triangles it has.
struct ModelRef {
  std::string name;               // "sample-100k", "aquarius", "lro"
  std::filesystem::path path;     // model file or bare mesh
};

// Known names: sample (as `facetray sample` writes it), sample-10k, sample-100k, sample-1m (the sample spacecraft
// written once into `work`), aquarius (tests/data/aquarius/Aquarius_A.glb, an MLI-like material), lro (tests/data/lro/*.obj assembled by a TOML written into `work`).
// Throws std::invalid_argument for an unknown name.
ModelRef model_ref(const std::string& name, const std::filesystem::path& work);
// Default model lists of the benchmarks.
std::vector<std::string> models_or(const Options& o, std::vector<std::string> defaults);

// The bounding-sphere radius Scene computes (box centre, farthest vertex), without building a BVH for it.
double bounding_radius(const Geometry& g);

double now_s();  // steady clock, seconds
// CPU seconds (user + system, all threads) this process has used: on a shared machine a rate per CPU second
// is steadier than one per wall second, because time spent waiting for a core is not counted.
double cpu_s();

// n well-spread unit directions (Fibonacci lattice): the same set for every measurement of one run.
std::vector<Eigen::Vector3d> fibonacci_directions(int n);

// Peak resident set of this process so far (getrusage ru_maxrss), bytes.
uint64_t peak_rss_bytes();

// Machine facts recorded with every result: lscpu model name, logical CPUs, load average, date, host.
nlohmann::json machine_info();

// A table on stdout: columns padded to the widest cell; numbers are formatted by the caller.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : rows_{std::move(header)} {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print(const std::string& title) const;

 private:
  std::vector<std::vector<std::string>> rows_;
};
std::string fmt(double v, int precision = 3);  // fixed notation with `precision` decimals
std::string sci(double v, int precision = 2);  // scientific notation

// A 1 deg table (65,341 nodes, the size of a real build) of smooth synthetic values, scale x cos(h + 2 x) sin(1 + y
// - z) per channel (h from the channel's name), written to EXR: the lookup benchmarks' table, whose query cost does
// not depend on the values. rate_derivatives adds the 18 drag_rate.* channels.
void write_synthetic_table(const std::filesystem::path& path, double scale, const Eigen::Vector3d& reference_point,
                           bool rate_derivatives = false);

// Writes j to `path` via a temporary file and a rename (no partial files); no-op for an empty path.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace facetray::bench
