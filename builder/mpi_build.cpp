// The MPI table build: collective set-up, then rank 0 schedules tiles (costliest first) to its own solver threads
// and to the other ranks' requests, and alone checkpoints and writes the table.
#include "builder/mpi_build.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "builder/binary_file.hpp"
#include "builder/build_plan.hpp"
#include "builder/output_lock.hpp"
#include "builder/partition.hpp"
#include "tables/input_error.hpp"

namespace facetray {

bool mpi_built() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr int kTagExchange = 1;  // rank > 0 -> 0: finished tiles, and how many more it wants
constexpr int kTagWork = 2;      // 0 -> rank: tiles to solve, or that there are no more
enum WorkFlag : uint32_t { kMore = 0, kDrained = 1, kCancelled = 2 };

using Tile = std::vector<uint64_t>;  // unique directions

// Polls with Iprobe: a blocking receive would spin a core that the solver threads need.
bool poll(int source, int tag, MPI_Status& st) {
  int flag = 0;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
  return flag != 0;
}

std::string receive(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string b(static_cast<size_t>(n), '\0');
  MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

void send(const std::string& b, int dest, int tag) {
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// Every rank's string, on rank 0 (empty elsewhere).
std::vector<std::string> gather(const std::string& mine, int rank, int size) {
  const int n = static_cast<int>(mine.size());
  std::vector<int> lengths(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&n, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    for (int r = 0, at = 0; r < size; at += lengths[r], ++r) offsets[r] = at;
    all.resize(static_cast<size_t>(offsets.back() + lengths.back()));
  }
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (int r = 0; rank == 0 && r < size; ++r) out.push_back(all.substr(offsets[r], lengths[r]));
  return out;
}

int broadcast(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

// Tiles waiting to be solved on this rank. Solver threads block in take() until a tile comes or the pool closes.
class TilePool {
 public:
  void add(Tile t) {
    std::lock_guard<std::mutex> l(m_);
    tiles_.push_back(std::move(t));
    cv_.notify_one();
  }
  // Blocks; false once the pool is closed and empty.
  bool take(Tile& t) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return !tiles_.empty() || closed_; });
    if (tiles_.empty()) return false;
    t = std::move(tiles_.front());
    tiles_.pop_front();
    ++busy_;
    return true;
  }
  bool try_take(Tile& t) {
    std::lock_guard<std::mutex> l(m_);
    if (tiles_.empty()) return false;
    t = std::move(tiles_.front());
    tiles_.pop_front();
    return true;
  }
  void finished_one() {
    std::lock_guard<std::mutex> l(m_);
    --busy_;
  }
  void close(bool discard) {
    std::lock_guard<std::mutex> l(m_);
    closed_ = true;
    if (discard) tiles_.clear();
    cv_.notify_all();
  }
  size_t queued() {
    std::lock_guard<std::mutex> l(m_);
    return tiles_.size() + busy_;
  }
  bool closed() {
    std::lock_guard<std::mutex> l(m_);
    return closed_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Tile> tiles_;
  size_t busy_ = 0;
  bool closed_ = false;
};

// `threads` solver threads draining `pool`, one tile per thread at a time; each finished tile goes whole to
// on_tile(tile, results), results in the tile's order.
class SolverThreads {
 public:
  template <class OnTile>
  SolverThreads(int threads, const Solver& solver, const GridNodes& nodes, TilePool& pool, OnTile on_tile) {
    running_.store(threads);
    for (int k = 0; k < threads; ++k)
      threads_.emplace_back([&, on_tile] {
        try {
          Tile t;
          std::vector<DirectionResult> results;
          while (!failed_.load() && pool.take(t)) {
            results.clear();
            for (uint64_t u : t) results.push_back(solver.solve(nodes.direction(u)));
            on_tile(t, results);
            pool.finished_one();
          }
        } catch (...) {
          std::lock_guard<std::mutex> l(m_);
          if (!error_) error_ = std::current_exception();
          failed_.store(true);
          pool.close(true);
        }
        running_.fetch_sub(1);
      });
  }
  ~SolverThreads() {
    for (auto& t : threads_) t.join();
  }
  bool running() const { return running_.load() > 0; }
  std::exception_ptr error() {
    std::lock_guard<std::mutex> l(m_);
    return error_;
  }

 private:
  std::atomic<int> running_{0};
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
};

[[noreturn]] void abort_run(int rank, const std::string& what) {
  std::cerr << "facetray: error: rank " << rank << ": " << what << "\n" << std::flush;
  MPI_Abort(MPI_COMM_WORLD, 2);
  std::abort();
}

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

// One finished tile, as a rank sends it: count, directions, the tolerance misses, then every value.
void put_result(ByteWriter& w, const Tile& t, const std::vector<float>& values, uint64_t untolerated) {
  w.u64(t.size());
  w.u64(untolerated);
  w.raw(t.data(), 8 * t.size());
  w.raw(values.data(), 4 * values.size());
}

struct Finished {
  Tile tile;
  std::vector<float> values;
  uint64_t untolerated = 0;
};

void run_worker(const MpiSession& mpi, const Solver& solver, const GridNodes& nodes, size_t C, bool basis,
                bool rate, int threads) {
  TilePool pool;
  std::mutex out_m;
  std::vector<Finished> outbox;
  auto on_tile = [&](const Tile& t, const std::vector<DirectionResult>& results) {
    Finished f;
    f.tile = t;
    f.values.assign(t.size() * C, 0.0f);
    for (size_t k = 0; k < t.size(); ++k) {
      direction_values(results[k], basis, f.values.data() + k * C, rate);
      if (!results[k].tolerance_met) ++f.untolerated;
    }
    std::lock_guard<std::mutex> l(out_m);
    outbox.push_back(std::move(f));
  };

  SolverThreads workers(threads, solver, nodes, pool, on_tile);
  bool asked = false;
  // Tiles queued here: refilled below one per thread, up to two per thread, so that no thread waits for the
  // network; results travel with the refill requests (or every half second), so rank 0 sees few messages.
  const size_t ahead = 2 * static_cast<size_t>(threads), low = static_cast<size_t>(threads);
  Clock::time_point last_send = Clock::now();
  for (;;) {
    bool idle = true;
    if (workers.error()) abort_run(mpi.rank(), what_of(workers.error()));
    const bool closed = pool.closed();
    const size_t queued = pool.queued();
    const uint32_t want = (!asked && !closed && queued < low) ? static_cast<uint32_t>(ahead - queued) : 0;
    const bool finished = closed && !workers.running();  // no thread can add a result any more
    bool results = false;
    if (!finished && want == 0 && seconds_since(last_send) >= 0.5) {
      std::lock_guard<std::mutex> l(out_m);
      results = !outbox.empty();
    }
    if (want > 0 || finished || results) {
      std::vector<Finished> ready;
      {
        std::lock_guard<std::mutex> l(out_m);
        ready.swap(outbox);
      }
      ByteWriter w;
      w.u32(finished ? 1 : 0);
      w.u32(want);
      w.u32(static_cast<uint32_t>(ready.size()));
      for (const Finished& f : ready) put_result(w, f.tile, f.values, f.untolerated);
      send(w.b, 0, kTagExchange);
      last_send = Clock::now();
      asked = asked || want > 0;
      idle = false;
      if (finished) break;
    }
    MPI_Status st;
    if (asked && poll(0, kTagWork, st)) {
      const std::string b = receive(st);
      ByteReader r{b, "corrupt work message"};
      const uint32_t flag = r.u32(), n = r.u32();
      for (uint32_t k = 0; k < n; ++k) {
        Tile t(r.u64());
        r.raw(t.data(), 8 * t.size());
        pool.add(std::move(t));
      }
      if (flag != kMore) pool.close(flag == kCancelled);
      asked = false;
      idle = false;
    }
    if (idle) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

}  // namespace

BuildOutcome build_table_mpi(const MpiSession& mpi, const std::function<RankSetup()>& setup, BuildConfig cfg) {
  const Clock::time_point t0 = Clock::now();
  const double cpu0 = process_cpu_seconds();
  const int rank = mpi.rank(), size = mpi.size();
  const int threads = cfg.threads > 0
                          ? cfg.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / mpi.local_size());

  // Set-up on every rank, then one collective verdict: an error anywhere stops every rank cleanly.
  RankSetup rs;
  std::optional<Solver> solver;
  std::optional<BuildPlan> plan;
  std::optional<OutputLock> lock;
  std::string error, hash;
  try {
    if (cfg.shard.active()) throw InputError("build: --shard and mpirun are two ways to divide a build: use one");
    check_build_config(cfg);
    rs = setup();
    rs.settings.parallel = false;
    solver.emplace(*rs.geometry, rs.settings);
    if (rank == 0) {
      lock.emplace(cfg.output);
      plan.emplace(plan_build(*rs.geometry, rs.settings, *solver, cfg));
      hash = plan->hash;
    } else {
      hash = model_hash(rs.geometry->spec, rs.settings);
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  const std::vector<std::string> errors = gather(error, rank, size), hashes = gather(hash, rank, size);
  std::string verdict;
  for (int r = 0; rank == 0 && r < size && verdict.empty(); ++r)
    if (!errors[r].empty()) verdict = r == 0 ? errors[0] : "rank " + std::to_string(r) + ": " + errors[r];
  for (int r = 1; rank == 0 && r < size && verdict.empty(); ++r)
    if (hashes[r] != hashes[0])
      verdict = "rank " + std::to_string(r) + " read a different model (model hash " + hashes[r] + ", rank 0 " +
                hashes[0] + "): every rank must see the same model and mesh files";
  if (broadcast(verdict.empty() ? 0 : 1) != 0) {
    if (rank == 0) throw InputError(verdict);
    throw RankExit{2};
  }

  std::optional<GridNodes> own_nodes;
  const GridNodes& nodes = rank == 0 ? plan->nodes : own_nodes.emplace(cfg.grid);
  const size_t C = table_channels(rs.geometry->spec, rs.settings.basis, rs.settings.rate_derivatives).size();
  if (rank != 0) {
    run_worker(mpi, *solver, nodes, C, rs.settings.basis, rs.settings.rate_derivatives, threads);
    const int status = broadcast(0);
    if (status != 0) throw RankExit{status};
    BuildOutcome out;
    out.complete = true;
    out.seconds = seconds_since(t0);
    out.cpu_seconds = process_cpu_seconds() - cpu0;
    return out;
  }

  // Rank 0: the tiles still to do, costliest first.
  BuildPlan& p = *plan;
  TilePool pool;
  {
    const Tiling tiling(nodes);
    const std::vector<uint64_t> cost =
        tile_costs(tiling, [&](size_t u) { return solver->expected_cost(nodes.direction(u)); });
    for (size_t t : costliest_first(cost)) {
      Tile tile;
      for (size_t u : tiling.nodes(t))
        if (!p.done_at_start[u]) tile.push_back(u);
      if (!tile.empty()) pool.add(std::move(tile));
    }
    pool.close(false);  // nothing more will come; take() ends when it is empty
  }
  std::atomic<size_t> nodes_done{p.resumed}, solved{0}, untolerated{0};
  const bool basis = rs.settings.basis, rate = rs.settings.rate_derivatives;
  auto record = [&](size_t u) {
    p.done[u].store(1, std::memory_order_release);
    nodes_done.fetch_add(nodes.multiplicity(u), std::memory_order_relaxed);
    solved.fetch_add(1, std::memory_order_relaxed);
  };
  bool cancel = cfg.stop != nullptr && cfg.stop->load();
  if (cancel) pool.close(true);
  BuildMonitor monitor(p, cfg, nodes_done, solved, cancel);
  {
    SolverThreads local(threads, *solver, nodes, pool, [&](const Tile& t, const std::vector<DirectionResult>& r) {
      for (size_t k = 0; k < t.size(); ++k) {
        direction_values(r[k], basis, p.values.data() + t[k] * C, rate);
        if (!r[k].tolerance_met) untolerated.fetch_add(1, std::memory_order_relaxed);
        record(static_cast<size_t>(t[k]));
      }
    });
    int finished_ranks = 0;
    try {
      while (finished_ranks < size - 1 || local.running()) {
        bool idle = true;
        if (local.error()) {
          try {
            monitor.checkpoint();
          } catch (const std::exception&) {
          }
          abort_run(0, what_of(local.error()));
        }
        MPI_Status st;
        while (poll(MPI_ANY_SOURCE, kTagExchange, st)) {
          idle = false;
          const std::string b = receive(st);
          ByteReader r{b, "corrupt result message"};
          const uint32_t finished = r.u32(), want = r.u32(), n = r.u32();
          for (uint32_t k = 0; k < n; ++k) {
            Tile t(r.u64());
            untolerated.fetch_add(r.u64(), std::memory_order_relaxed);
            r.raw(t.data(), 8 * t.size());
            for (uint64_t u : t) {
              r.raw(p.values.data() + u * C, 4 * C);
              record(static_cast<size_t>(u));
            }
          }
          if (want > 0) {
            ByteWriter w;
            std::vector<Tile> given;
            Tile t;
            while (!cancel && given.size() < want && pool.try_take(t)) given.push_back(std::move(t));
            w.u32(cancel ? kCancelled : given.empty() ? kDrained : kMore);
            w.u32(static_cast<uint32_t>(given.size()));
            for (const Tile& g : given) {
              w.u64(g.size());
              w.raw(g.data(), 8 * g.size());
            }
            send(w.b, st.MPI_SOURCE, kTagWork);
          }
          finished_ranks += finished ? 1 : 0;
        }
        if (!cancel && monitor.stop_requested()) {
          cancel = true;
          pool.close(true);
        }
        monitor.tick();
        if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    } catch (const std::exception& e) {
      abort_run(0, e.what());
    }
  }

  BuildOutcome out;
  out.total = p.scope_total;
  out.resumed = p.resumed;
  out.solved = solved.load();
  out.tolerance_not_met = untolerated.load();
  out.done = nodes_done.load();
  out.checkpoint = p.checkpoint;
  int status = 0;
  std::exception_ptr failure;
  try {
    if (out.done < out.total) {
      monitor.checkpoint();
      status = 130;
    } else {
      write_build_output(p, *rs.geometry, rs.settings, cfg, out.solved);
      out.complete = true;
    }
  } catch (...) {
    failure = std::current_exception();
    status = 2;
  }
  broadcast(status);
  out.seconds = seconds_since(t0);
  out.cpu_seconds = process_cpu_seconds() - cpu0;
  if (failure) std::rethrow_exception(failure);
  monitor.report(true);
  return out;
}

}  // namespace facetray
