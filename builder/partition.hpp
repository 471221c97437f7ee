#pragma once
// How a table's work is divided (docs/cluster.md): fixed tiles of the grid's unique directions, which depend on
// the grid alone, never on how many shards or ranks share them; each tile's expected cost; and the assignment
// of tiles to shards, balanced by that cost. Any result reuse between directions may happen only inside a tile.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "solver/table_builder.hpp"

namespace facetray {

// Inner rows and azimuth columns per tile side: 16 directions, about 1.6 s of work on Aquarius.
inline constexpr int kTileSide = 4;

// Names the tiling, the cost model and the assignment rule; kept in shard files and checkpoints so that a shard
// is never merged or resumed under a different recipe.
inline constexpr const char* kPartitionRecipe = "tiles 4x4 unique directions; cost facing area; LPT shards v1";

class Tiling {
 public:
  // Tile 0 holds the two poles; then inner elevation rows in bands of kTileSide, each band cut into azimuth
  // columns of kTileSide (the last of either may be narrower).
  explicit Tiling(const GridNodes& nodes);
  size_t count() const { return first_.size() - 1; }
  // The unique directions of tile t, ascending.
  std::span<const size_t> nodes(size_t t) const { return {nodes_.data() + first_[t], first_[t + 1] - first_[t]}; }

 private:
  std::vector<size_t> first_, nodes_;
};

// Expected cost per tile from a per-direction estimate (Solver::expected_cost), quantised to integers (1 to 10^6
// of the costliest tile) so that the assignment cannot change with the last bits of a floating-point sum.
std::vector<uint64_t> tile_costs(const Tiling& tiling, const std::function<double(size_t u)>& node_cost);

// Tiles by cost, costliest first, ties by index: the order in which a scheduler hands them out.
std::vector<size_t> costliest_first(const std::vector<uint64_t>& cost);

// Longest-processing-time-first list scheduling: tiles in costliest_first order, each to the shard with the least
// cost so far (ties: the lowest index). Graham (1969): no shard exceeds the mean by more than one tile's cost.
// Returns the shard of each tile.
std::vector<uint32_t> assign_shards(const std::vector<uint64_t>& cost, uint32_t shards);

// The unique directions shard k of n builds, ascending.
std::vector<size_t> shard_nodes(const Tiling& tiling, const std::vector<uint32_t>& shard_of_tile, uint32_t k);

// "K/N" with 0 <= K < N; InputError naming the option otherwise.
struct ShardSpec {
  uint32_t index = 0, count = 0;  // count 0: the whole table
  bool active() const { return count > 0; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
ShardSpec parse_shard(const std::string& text);

}  // namespace facetray
