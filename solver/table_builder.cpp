// Table builder: unique grid directions solved in parallel with TBB, progress and periodic checkpoints on the
// calling thread, then one deterministic EXR write.
#include "solver/table_builder.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "facetray/version.hpp"
#include "solver/checkpoint.hpp"
#include "solver/facet_laws.hpp"
#include "tables/exr_io.hpp"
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

std::vector<std::string> table_channels(const ModelSpec& spec, bool basis) {
  std::vector<std::string> out = channel::required();
  out.insert(out.end(), channel::error.begin(), channel::error.end());
  if (!basis) return out;
  for (const auto& m : spec.materials)
    for (const auto& term : channel::basis_terms)
      for (const char* q : {"force", "torque"})
        for (int a = 0; a < 3; ++a) out.push_back(channel::basis_channel(m.name, term, q, a));
  return out;
}

void direction_values(const DirectionResult& r, bool basis, float* out) {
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
  if (!basis) return;
  for (const MaterialBasis& b : r.basis)
    for (const Wrench* w : {&b.absorb, &b.specular, &b.diffuse, &b.drag}) {  // channel::basis_terms order
      put(w->force);
      put(w->torque);
    }
}

// ------------------------------------------------------------------------------------------ metadata, hash

std::string solver_settings_json(const SolverSettings& s) {
  // error_sigmas: what the error channels mean (tables before it held 3 sigma; docs/solver.md).
  const nlohmann::json j = {{"pixel", s.pixel},       {"tolerance", s.tolerance}, {"max_depth", s.max_depth},
                            {"adaptive", s.adaptive}, {"jitter", s.jitter},       {"seed", s.seed},
                            {"basis", s.basis},       {"error_sigmas", kErrorSigmas},
                            {"method", to_string(s.method)}};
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

fs::path checkpoint_path(const fs::path& output) {
  fs::path p = output;
  p += ".partial";
  return p;
}

// ---------------------------------------------------------------------------------------------- the build

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Unique directions in a golden-ratio stride order: every stretch of the work samples the whole sphere, so the
// rate (and the ETA) is representative from the start. Order never changes results.
std::vector<size_t> work_order(const std::vector<uint8_t>& done_flags) {
  const size_t n = done_flags.size();
  size_t stride = std::max<size_t>(1, static_cast<size_t>(0.6180339887498949 * static_cast<double>(n)));
  while (std::gcd(stride, n) != 1) ++stride;
  std::vector<size_t> order;
  order.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t u = static_cast<size_t>((static_cast<unsigned __int128>(k) * stride) % n);
    if (!done_flags[u]) order.push_back(u);
  }
  return order;
}

void check_grid(const Grid& g) {
  if (!g.valid() || g.az_step_deg < kMinGridStepDeg || g.el_step_deg < kMinGridStepDeg) {
    std::ostringstream s;
    s.precision(17);
    s << "grid: azimuth step " << g.az_step_deg << " deg and elevation step " << g.el_step_deg
      << " deg must divide 360 and 180 and be at least " << kMinGridStepDeg << " deg";
    throw InputError(s.str());
  }
}

}  // namespace

BuildOutcome build_table(const Geometry& geometry, SolverSettings settings, const BuildConfig& cfg) {
  const Clock::time_point t0 = Clock::now();
  settings.parallel = false;  // parallel over directions; nesting would only oversubscribe
  check_grid(cfg.grid);
  if (cfg.output.empty()) throw InputError("build: no output file given");
  const fs::path folder = cfg.output.has_parent_path() ? cfg.output.parent_path() : fs::path(".");
  if (!fs::is_directory(folder))
    throw InputError(cfg.output.string() + ": output folder " + folder.string() + " does not exist");
  if (fs::is_directory(cfg.output)) throw InputError(cfg.output.string() + ": is a folder, expected a file name");

  // --threads caps everything from here on, the Embree scene build in the Solver included.
  std::optional<tbb::global_control> cap;
  if (cfg.threads > 0) cap.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(cfg.threads));

  const ModelSpec& spec = geometry.spec;
  const GridNodes nodes(cfg.grid);
  const size_t U = nodes.unique_count(), N = cfg.grid.size();
  const std::vector<std::string> channels = table_channels(spec, settings.basis);
  const size_t C = channels.size();
  const std::string hash = model_hash(spec, settings);
  const CheckpointHeader header{FACETRAY_VERSION, hash, solver_settings_json(settings), cfg.grid.az_step_deg,
                                cfg.grid.el_step_deg, U, channels};
  const fs::path ckpt = checkpoint_path(cfg.output);

  std::vector<float> values(U * C, 0.0f);
  std::unique_ptr<std::atomic<uint8_t>[]> done(new std::atomic<uint8_t>[U]);
  std::vector<uint8_t> done_at_start(U, 0);
  size_t resumed = 0;
  if (fs::exists(ckpt)) {
    if (!cfg.resume)
      throw InputError(ckpt.string() + ": a checkpoint of an interrupted build of this table exists: resume it "
                       "(--resume) or delete it to start over");
    Checkpoint cp = read_checkpoint(ckpt);
    check_resumable(cp.header, header, ckpt);
    values = std::move(cp.values);
    done_at_start = std::move(cp.done);
  }
  for (size_t u = 0; u < U; ++u) {
    done[u].store(done_at_start[u], std::memory_order_relaxed);
    if (done_at_start[u]) resumed += nodes.multiplicity(u);
  }

  const Solver solver(geometry, settings);
  const std::vector<size_t> todo = work_order(done_at_start);

  // A stop that arrived while the scene was built (a Ctrl-C during loading) starts no work at all.
  std::atomic<bool> cancel{cfg.stop != nullptr && cfg.stop->load()};
  std::atomic<size_t> nodes_done{resumed}, solved{0}, untolerated{0};
  std::exception_ptr error;
  std::mutex m;
  std::condition_variable cv;
  bool finished = false;
  tbb::task_arena arena(cfg.threads > 0 ? cfg.threads : tbb::task_arena::automatic);
  const Clock::time_point t_work = Clock::now();  // the rate counts solving only, not loading and the scene build
  std::thread worker([&] {
    try {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size()), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t k = r.begin(); k != r.end(); ++k) {
            if (cancel.load(std::memory_order_relaxed)) return;  // in-flight directions finish; no new ones
            const size_t u = todo[k];
            const DirectionResult res = solver.solve(nodes.direction(u));
            if (!res.tolerance_met) untolerated.fetch_add(1, std::memory_order_relaxed);
            direction_values(res, settings.basis, values.data() + u * C);
            done[u].store(1, std::memory_order_release);  // publishes the values to the checkpoint writer
            nodes_done.fetch_add(nodes.multiplicity(u), std::memory_order_relaxed);
            solved.fetch_add(1, std::memory_order_relaxed);
          }
        });
      });
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    finished = true;
    cv.notify_all();
  });

  BuildProgress p;
  p.stopping = cancel.load();
  p.total = N;
  p.resumed = resumed;
  auto report = [&](bool final) {
    if (!cfg.progress) return;
    p.done = nodes_done.load(std::memory_order_relaxed);
    p.elapsed_s = seconds_since(t_work);
    p.final = final;
    cfg.progress(p);
  };
  Clock::time_point last_ckpt = Clock::now(), last_report = Clock::now() - std::chrono::hours(1);
  double write_cost = 0.0;
  size_t solved_at_ckpt = 0;
  auto checkpoint = [&] {
    const Clock::time_point t = Clock::now();
    solved_at_ckpt = solved.load(std::memory_order_relaxed);
    write_checkpoint(ckpt, header, done.get(), values.data());
    write_cost = seconds_since(t);
    last_ckpt = Clock::now();
  };

  try {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m);
        const double wait = std::clamp(cfg.progress_interval_s, 0.01, 0.1);
        if (cv.wait_for(lock, std::chrono::duration<double>(wait), [&] { return finished; })) break;
      }
      if (!p.stopping && cfg.stop && cfg.stop->load(std::memory_order_relaxed)) {
        p.stopping = true;
        cancel.store(true, std::memory_order_relaxed);
      }
      if (seconds_since(last_report) >= cfg.progress_interval_s) {
        report(false);
        last_report = Clock::now();
      }
      // Periodic, but never more than ~5% of the time spent writing (large basis tables).
      const double interval = std::max(cfg.checkpoint_interval_s, 20.0 * write_cost);
      if (!p.stopping && seconds_since(last_ckpt) >= interval && solved.load() > solved_at_ckpt) checkpoint();
    }
  } catch (...) {
    cancel.store(true);
    worker.join();
    throw;
  }
  worker.join();

  BuildOutcome out;
  out.total = N;
  out.resumed = resumed;
  out.solved = solved.load();
  out.tolerance_not_met = untolerated.load();
  out.done = nodes_done.load();
  out.checkpoint = ckpt;
  if (error) {
    // Keep what was finished before the failure, then report the failure itself.
    try {
      if (out.solved > 0) write_checkpoint(ckpt, header, done.get(), values.data());
    } catch (const std::exception&) {
    }
    std::rethrow_exception(error);
  }
  if (out.done < N) {  // stopped: every finished direction goes into the checkpoint
    checkpoint();
    out.seconds = seconds_since(t0);
    report(true);
    return out;
  }

  TableData t;
  t.grid = cfg.grid;
  t.channels = channels;
  t.values.assign(C * N, 0.0f);
  for (int j = 0; j < cfg.grid.n_el(); ++j)
    for (int i = 0; i < cfg.grid.n_az(); ++i) {
      const float* v = values.data() + nodes.unique_of(i, j) * C;
      const size_t at = cfg.grid.index(i, j);
      for (size_t c = 0; c < C; ++c) t.values[c * N + at] = v[c];
    }
  t.metadata = table_metadata(spec, settings, hash);
  t.reference_point = spec.reference_point;
  try {
    write_exr(t, cfg.output);
  } catch (...) {
    try {  // the work is kept: a --resume only has to write the file
      if (out.solved > 0) write_checkpoint(ckpt, header, done.get(), values.data());
    } catch (const std::exception&) {
    }
    throw;
  }
  std::error_code ec;
  fs::remove(ckpt, ec);
  fs::path tmp = ckpt;
  tmp += ".tmp";
  fs::remove(tmp, ec);
  out.complete = true;
  out.seconds = seconds_since(t0);
  report(true);
  return out;
}

}  // namespace facetray
