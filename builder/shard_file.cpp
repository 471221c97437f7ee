// Shard files: a little-endian binary layout (docs/cluster.md) with a trailing FNV-1a 64 digest.
#include "builder/shard_file.hpp"

#include <cstring>

#include "builder/binary_file.hpp"
#include "tables/builder_files.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

namespace {
constexpr uint32_t kMaxMetadata = 1u << 10;
}  // namespace

void write_shard(const fs::path& path, const Shard& s) {
  const ShardHeader& h = s.header;
  ByteWriter w;
  w.b.reserve(4096 + s.nodes.size() * 8 + s.values.size() * 4);
  w.raw(kShardMagic, 8);
  w.u32(kShardFormatVersion);
  write_identity(w, h);
  w.u32(static_cast<uint32_t>(h.metadata.size()));
  for (const auto& [k, v] : h.metadata) {
    w.str(k);
    w.str(v);
  }
  for (int a = 0; a < 3; ++a) w.f64(h.reference_point[a]);
  w.u32(h.index);
  w.u32(h.count);
  w.str(h.partition);
  w.u64(s.nodes.size());
  w.raw(s.nodes.data(), 8 * s.nodes.size());
  w.raw(s.values.data(), 4 * s.values.size());
  w.u64(fnv1a64(w.b.data(), w.b.size()));
  write_atomically(path, w.b, "shard file");
}

Shard read_shard(const fs::path& path) { return read_shard_bytes(read_whole_file(path, "shard file"), path.string()); }

Shard read_shard_bytes(const std::string& bytes, const std::string& file) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kShardMagic, 8) != 0)
    throw InputError(file + ": not a facetray shard file (bad magic number; shards are written by build --shard)");
  const std::string corrupt = file + ": shard file is truncated or corrupted: build this shard again";
  if (bytes.size() < 16) throw InputError(corrupt);
  verify_digest(bytes, corrupt);

  ByteReader r{bytes, corrupt, 8};
  const uint32_t version = r.u32();
  if (version != kShardFormatVersion)
    throw InputError(file + ": shard format version " + std::to_string(version) + " (this facetray reads " +
                     std::to_string(kShardFormatVersion) + "): build the shards with one facetray version");
  Shard s;
  ShardHeader& h = s.header;
  static_cast<TableIdentity&>(h) = read_identity(r);
  const uint64_t c = h.channels.size();
  const uint32_t m = r.u32();
  if (m > kMaxMetadata) throw InputError(corrupt);
  for (uint32_t k = 0; k < m; ++k) {
    std::string key = r.str();
    h.metadata[key] = r.str();
  }
  for (int a = 0; a < 3; ++a) h.reference_point[a] = r.f64();
  h.index = r.u32();
  h.count = r.u32();
  h.partition = r.str();
  if (h.count == 0 || h.index >= h.count) throw InputError(corrupt);
  const uint64_t n = r.u64();
  // Exactly the nodes, the values and the digest remain: checked before anything is allocated.
  const uint64_t per = 8 + 4 * uint64_t(c);
  if (r.left() < 8 || n > (r.left() - 8) / per || r.left() - 8 != n * per || n > h.unique)
    throw InputError(corrupt);
  s.nodes.resize(n);
  r.raw(s.nodes.data(), 8 * n);
  for (uint64_t k = 0; k < n; ++k)
    if (s.nodes[k] >= h.unique || (k > 0 && s.nodes[k] <= s.nodes[k - 1])) throw InputError(corrupt);
  s.values.resize(n * c);
  r.raw(s.values.data(), 4 * s.values.size());
  return s;
}

}  // namespace facetray
