// Benchmark 5: peak resident memory per triangle of the scene build and of a table build.
//
// Each measurement runs in a fresh child process (this executable again, with --child ROLE), so one stage's
// peak never hides in another's; the child prints its getrusage peak as one JSON line. "baseline" is a child
// that only starts (libraries mapped), subtracted so the figure is what the model itself costs. "Retained" is the
// RSS after a stage once malloc_trim has returned freed heap: the live data, not what glibc happens to keep.
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/common.hpp"
#include "geometry/scene.hpp"
#include "solver/exposed_sides.hpp"
#include "solver/solver.hpp"
#include "builder/build.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Resident set now, after handing freed heap back to the OS, so that it counts live data only.
uint64_t current_rss_bytes() {
  malloc_trim(0);
  std::ifstream f("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  f >> size >> resident;
  return resident * uint64_t(sysconf(_SC_PAGESIZE));
}

// The child side: do one stage and report.
int child(const std::string& role, const fs::path& model, const fs::path& work) {
  json j;
  j["role"] = role;
  if (role == "baseline") {
    j["peak_rss"] = peak_rss_bytes();
    std::cout << j.dump() << std::endl;
    return 0;
  }
  double t0 = now_s();
  const Geometry g = load_geometry(model);
  j["triangles"] = g.size();
  j["vertices"] = g.vertices.size();
  j["load_s"] = now_s() - t0;
  j["peak_rss_after_load"] = peak_rss_bytes();
  j["rss_after_load"] = current_rss_bytes();
  if (role == "scene") {
    {
      t0 = now_s();
      const Solver solver(g, settings_from_model(g.spec));
      j["scene_s"] = now_s() - t0;
      j["rss_after_scene"] = current_rss_bytes();
      j["peak_rss"] = peak_rss_bytes();  // the Solver's peak, before the breakdown below builds its parts again
    }
    // What each part of the Solver holds: the exposed-side groups, then the Embree scene on top of them. Counted
    // from the RSS once the Solver is gone: what it leaves resident (Embree's and TBB's threads) is no part.
    j["rss_before_parts"] = current_rss_bytes();
    const std::vector<SideGroup> groups = group_exposed_sides(g);
    j["groups"] = groups.size();
    j["rss_after_groups"] = current_rss_bytes();
    const Scene scene(g);
    j["rss_after_embree"] = current_rss_bytes();
    std::cout << j.dump() << std::endl;
    return 0;
  } else if (role == "table") {
    BuildConfig cfg;
    cfg.grid = Grid{30.0, 30.0};  // per-direction buffers, not the grid, set the peak: a coarse grid suffices
    cfg.output = work / ("memory-" + std::to_string(getpid()) + ".exr");
    t0 = now_s();
    build_table(g, settings_from_model(g.spec), cfg);
    j["table_s"] = now_s() - t0;
    std::error_code ec;
    fs::remove(cfg.output, ec);
  } else {
    throw std::invalid_argument("unknown child role " + role);
  }
  j["peak_rss"] = peak_rss_bytes();
  std::cout << j.dump() << std::endl;
  return 0;
}

json spawn(const std::string& role, const fs::path& model, const fs::path& work) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string cmd = "'" + self.string() + "' --child " + role + " '" + model.string() + "' --work '" +
                          work.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run " + cmd);
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (status != 0) throw std::runtime_error("child failed (" + std::to_string(status) + "): " + cmd);
  return json::parse(out.substr(out.rfind('{')));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    if (o.rest.size() >= 2 && o.rest[0] == "--child")
      return child(o.rest[1], o.rest.size() > 2 ? fs::path(o.rest[2]) : fs::path(), o.work);
    const auto names = models_or(o, {"sample-100k", "sample-1m"});
    json result;
    result["machine"] = machine_info();
    const double base = spawn("baseline", "", o.work)["peak_rss"].get<double>();
    result["baseline_peak_rss"] = base;
    TextTable t({"model", "triangles", "stage", "peak MiB", "B/triangle", "retained B/tri", "seconds"});
    for (const std::string& name : names) {
      const ModelRef m = model_ref(name, o.work);  // written here, so the children only read it
      const json scene = spawn("scene", m.path, o.work);
      const json table = spawn("table", m.path, o.work);
      const double tri = scene["triangles"].get<double>();
      auto per = [&](double bytes) { return (bytes - base) / tri; };
      json jm;
      jm["triangles"] = tri;
      jm["load"] = {{"peak_rss", scene["peak_rss_after_load"]},
                    {"bytes_per_triangle", per(scene["peak_rss_after_load"].get<double>())},
                    {"retained_bytes_per_triangle", per(scene["rss_after_load"].get<double>())},
                    {"seconds", scene["load_s"]}};
      jm["scene_build"] = {{"peak_rss", scene["peak_rss"]},
                           {"bytes_per_triangle", per(scene["peak_rss"].get<double>())},
                           {"retained_bytes_per_triangle", per(scene["rss_after_scene"].get<double>())},
                           {"seconds", scene["scene_s"]}};
      jm["groups"] = scene["groups"];
      jm["retained_bytes_per_triangle_groups"] =
          (scene["rss_after_groups"].get<double>() - scene["rss_before_parts"].get<double>()) / tri;
      jm["retained_bytes_per_triangle_embree"] =
          (scene["rss_after_embree"].get<double>() - scene["rss_after_groups"].get<double>()) / tri;
      jm["table_build"] = {{"peak_rss", table["peak_rss"]},
                           {"bytes_per_triangle", per(table["peak_rss"].get<double>())},
                           {"seconds", table["table_s"]},
                           {"grid_step_deg", 30}};
      result["models"][name] = jm;
      const double mib = 1.0 / (1024.0 * 1024.0);
      t.add({name, fmt(tri, 0), "load (mesh import)", fmt(scene["peak_rss_after_load"].get<double>() * mib, 0),
             fmt(per(scene["peak_rss_after_load"].get<double>()), 0), fmt(per(scene["rss_after_load"].get<double>()), 0),
             fmt(scene["load_s"].get<double>(), 2)});
      t.add({name, fmt(tri, 0), "load + scene build", fmt(scene["peak_rss"].get<double>() * mib, 0),
             fmt(per(scene["peak_rss"].get<double>()), 0), fmt(per(scene["rss_after_scene"].get<double>()), 0),
             fmt(scene["scene_s"].get<double>(), 2)});
      t.add({name, fmt(tri, 0), "  of which side groups (" + scene["groups"].dump() + ")", "", "",
             fmt(jm["retained_bytes_per_triangle_groups"].get<double>(), 0), ""});
      t.add({name, fmt(tri, 0), "  of which Embree scene", "", "",
             fmt(jm["retained_bytes_per_triangle_embree"].get<double>(), 0), ""});
      t.add({name, fmt(tri, 0), "load + table build", fmt(table["peak_rss"].get<double>() * mib, 0),
             fmt(per(table["peak_rss"].get<double>()), 0), "", fmt(table["table_s"].get<double>(), 2)});
    }
    t.print("Peak RSS (getrusage, fresh process per row; B/triangle = (peak - " + fmt(base / 1048576.0, 0) +
            " MiB baseline) / triangles; goal <= 150)");
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_memory: " << e.what() << "\n";
    return 1;
  }
}
