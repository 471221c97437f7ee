// Tiles, their costs, and longest-processing-time-first shard assignment.
#include "builder/partition.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

#include "tables/input_error.hpp"

namespace facetray {

Tiling::Tiling(const GridNodes& nodes) {
  const int n_az = nodes.grid().n_az(), n_el = nodes.grid().n_el();
  first_.push_back(0);
  nodes_ = {0, 1};  // the poles
  first_.push_back(nodes_.size());
  const int inner_rows = n_el - 2, columns = n_az - 1;  // +180 repeats -180
  for (int j0 = 0; j0 < inner_rows; j0 += kTileSide)
    for (int i0 = 0; i0 < columns; i0 += kTileSide) {
      for (int j = j0; j < std::min(j0 + kTileSide, inner_rows); ++j)
        for (int i = i0; i < std::min(i0 + kTileSide, columns); ++i) nodes_.push_back(nodes.unique_of(i, j + 1));
      std::sort(nodes_.begin() + static_cast<std::ptrdiff_t>(first_.back()), nodes_.end());
      first_.push_back(nodes_.size());
    }
}

std::vector<uint64_t> tile_costs(const Tiling& tiling, const std::function<double(size_t u)>& node_cost) {
  std::vector<double> raw(tiling.count(), 0.0);
  for (size_t t = 0; t < tiling.count(); ++t)
    for (size_t u : tiling.nodes(t)) raw[t] += std::max(0.0, node_cost(u));
  const double top = raw.empty() ? 0.0 : *std::max_element(raw.begin(), raw.end());
  std::vector<uint64_t> out(raw.size(), 1);
  if (!(top > 0.0) || !std::isfinite(top)) return out;  // no estimate: every tile alike
  for (size_t t = 0; t < raw.size(); ++t) out[t] = 1 + static_cast<uint64_t>(std::llround(1e6 * raw[t] / top));
  return out;
}

std::vector<size_t> costliest_first(const std::vector<uint64_t>& cost) {
  std::vector<size_t> order(cost.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  return order;
}

std::vector<uint32_t> assign_shards(const std::vector<uint64_t>& cost, uint32_t shards) {
  std::vector<uint32_t> shard_of(cost.size(), 0);
  if (shards == 0) return shard_of;
  std::vector<uint64_t> load(shards, 0);
  for (size_t t : costliest_first(cost)) {
    const auto k = static_cast<uint32_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shard_of[t] = k;
    load[k] += cost[t];
  }
  return shard_of;
}

std::vector<size_t> shard_nodes(const Tiling& tiling, const std::vector<uint32_t>& shard_of_tile, uint32_t k) {
  std::vector<size_t> out;
  for (size_t t = 0; t < tiling.count(); ++t)
    if (shard_of_tile[t] == k) out.insert(out.end(), tiling.nodes(t).begin(), tiling.nodes(t).end());
  std::sort(out.begin(), out.end());
  return out;
}

ShardSpec parse_shard(const std::string& text) {
  const std::string bad = "build: --shard " + text + ": expected K/N, the 0-based shard K of N shards (0 <= K < N)";
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError(bad);
  auto number = [&](std::string_view s) {
    uint32_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) throw InputError(bad);
    return v;
  };
  ShardSpec s;
  s.index = number(std::string_view(text).substr(0, slash));
  s.count = number(std::string_view(text).substr(slash + 1));
  if (s.count == 0 || s.index >= s.count) throw InputError(bad);
  return s;
}

}  // namespace facetray
