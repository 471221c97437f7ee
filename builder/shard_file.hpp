#pragma once
// Shard files (docs/cluster.md): the finished directions of one shard of a table build, with everything `merge`
// needs to check the shards against each other and write the table, bit for bit as one process would.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "builder/binary_file.hpp"

namespace facetray {

inline constexpr uint32_t kShardFormatVersion = 1;

struct ShardHeader : TableIdentity {
  std::map<std::string, std::string> metadata;  // the table's metadata (table_metadata())
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  uint32_t index = 0, count = 0;  // shard index of count
  std::string partition;          // kPartitionRecipe
};

struct Shard {
  ShardHeader header;
  std::vector<uint64_t> nodes;  // unique directions, strictly ascending
  std::vector<float> values;    // nodes.size() * channels floats, in nodes order
};

// Atomic write (a temp file, fsync, rename); InputError naming the file when it cannot be written.
void write_shard(const std::filesystem::path& path, const Shard& shard);

// Reads and verifies magic, version, sizes, ascending nodes and the trailing digest; InputError naming the file
// ("truncated or corrupted", "not a facetray shard file", ...) otherwise. Sizes are checked against the file's
// length before anything is allocated.
Shard read_shard(const std::filesystem::path& path);
// The same from the file's bytes; `name` labels the messages.
Shard read_shard_bytes(const std::string& bytes, const std::string& name);

}  // namespace facetray
