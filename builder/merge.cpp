// Joining shard files: every consistency check first, then the one table layout every build path writes.
#include "builder/merge.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "builder/shard_file.hpp"
#include "solver/table_builder.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

namespace {

// The first field in which shard b differs from shard a, in words; empty when they belong to one build.
std::string difference(const ShardHeader& a, const ShardHeader& b) {
  // Most specific first: the model hash also covers the settings.
  if (a.solver_settings != b.solver_settings)
    return "has different solver settings (" + b.solver_settings + ", not " + a.solver_settings + ")";
  if (a.model_hash != b.model_hash)
    return "is of a different model (model hash " + b.model_hash + ", not " + a.model_hash + ")";
  if (a.az_step_deg != b.az_step_deg || a.el_step_deg != b.el_step_deg || a.unique != b.unique)
    return "is of a different grid";
  if (a.count != b.count)
    return "is one of " + std::to_string(b.count) + " shards, not of " + std::to_string(a.count);
  if (a.channels != b.channels) return "has different channels";
  if (a.partition != b.partition) return "was partitioned differently (" + b.partition + ")";
  if (a.facetray_version != b.facetray_version)
    return "was built by facetray " + b.facetray_version + ", not " + a.facetray_version;
  if (a.metadata != b.metadata || a.reference_point != b.reference_point) return "has different table metadata";
  return {};
}

}  // namespace

MergeOutcome merge_shards(const std::vector<fs::path>& files, const fs::path& out) {
  if (files.empty()) throw InputError("merge: no shard files given");
  for (const auto& f : files) {
    std::error_code ec;
    if (fs::exists(out) && fs::equivalent(f, out, ec))
      throw InputError(out.string() + ": the output is one of the shard files; choose another --out");
  }
  std::vector<Shard> shards;
  shards.reserve(files.size());
  std::map<uint32_t, size_t> by_index;
  for (size_t k = 0; k < files.size(); ++k) {
    shards.push_back(read_shard(files[k]));
    const ShardHeader& h = shards.back().header;
    if (k > 0) {
      const std::string d = difference(shards[0].header, h);
      if (!d.empty())
        throw InputError(files[k].string() + ": " + d + " than " + files[0].string() +
                         ": every shard must come from the same model, settings and --shard K/N count");
    }
    const auto [it, fresh] = by_index.emplace(h.index, k);
    if (!fresh)
      throw InputError(files[k].string() + ": repeats shard " + std::to_string(h.index) + "/" +
                       std::to_string(h.count) + " (also " + files[it->second].string() + ")");
  }
  const ShardHeader& h0 = shards[0].header;
  if (by_index.size() != h0.count) {
    std::ostringstream s;
    s << "merge: " << by_index.size() << " of " << h0.count << " shards given; missing shard";
    size_t missing = 0;
    for (uint32_t k = 0; k < h0.count; ++k)
      if (!by_index.count(k)) s << (missing++ ? ", " : " ") << k << "/" << h0.count;
    throw InputError(s.str() + " (build them with --shard K/" + std::to_string(h0.count) + ")");
  }

  Grid grid;
  grid.az_step_deg = h0.az_step_deg;
  grid.el_step_deg = h0.el_step_deg;
  if (!grid.valid()) throw InputError(files[0].string() + ": invalid grid in the shard header");
  const GridNodes nodes(grid);
  if (nodes.unique_count() != h0.unique) throw InputError(files[0].string() + ": grid and node count disagree");
  const size_t C = h0.channels.size();
  std::vector<float> values(h0.unique * C, 0.0f);
  std::vector<int64_t> owner(h0.unique, -1);
  for (size_t k = 0; k < shards.size(); ++k) {
    const Shard& s = shards[k];
    for (size_t n = 0; n < s.nodes.size(); ++n) {
      const uint64_t u = s.nodes[n];
      if (owner[u] >= 0)
        throw InputError(files[k].string() + ": direction " + std::to_string(u) + " is also in " +
                         files[static_cast<size_t>(owner[u])].string() + ": the shards overlap");
      owner[u] = static_cast<int64_t>(k);
      std::copy_n(s.values.begin() + static_cast<std::ptrdiff_t>(n * C), C,
                  values.begin() + static_cast<std::ptrdiff_t>(u * C));
    }
  }
  for (size_t u = 0; u < h0.unique; ++u)
    if (owner[u] < 0)
      throw InputError("merge: direction " + std::to_string(u) + " is in none of the shards: they leave gaps");
  write_exr(table_from_unique(nodes, h0.channels, values, h0.metadata, h0.reference_point), out);
  return {shards.size(), h0.unique};
}

}  // namespace facetray
