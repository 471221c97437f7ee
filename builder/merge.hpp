#pragma once
// `facetray merge`: checks a complete set of shard files against each other and joins them into the table that
// one process would have built, byte for byte (docs/cluster.md).
#include <cstddef>
#include <filesystem>
#include <vector>

namespace facetray {

struct MergeOutcome {
  size_t shards = 0;   // files joined
  size_t unique = 0;   // unique directions in the table
};

// InputError naming the file and what differs: an unreadable, truncated or corrupted shard; shards of different
// models, settings, grids, channels, facetray versions, partitions or shard counts; a repeated or missing shard;
// nodes that overlap or leave gaps. Writes `out` atomically (never a partial table).
MergeOutcome merge_shards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out);

}  // namespace facetray
