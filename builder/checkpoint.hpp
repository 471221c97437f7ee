#pragma once
// The table builder's checkpoint (FILE.exr.partial, format in docs/building-tables.md): every finished
// direction's float values, bit for bit, so a resumed build writes the same bytes as an uninterrupted one.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "builder/binary_file.hpp"

namespace facetray {

// 2 added `scope`; version 1 files still read, as scope "all".
inline constexpr uint32_t kCheckpointFormatVersion = 2;

// The scope of a build of the whole table.
inline constexpr const char* kScopeAll = "all";

// What a checkpoint must match to be resumed.
struct CheckpointHeader : TableIdentity {
  std::string scope = kScopeAll;  // "all", or "shard K/N; " + kPartitionRecipe: what this build must finish
};

struct Checkpoint {
  CheckpointHeader header;
  std::vector<uint8_t> done;    // per unique direction: 1 = values hold its result
  std::vector<float> values;    // unique * channels floats, direction-major; zeros where not done
};

// Writes atomically (path + ".tmp", fsync, rename). done[u] is read with acquire order and values of u only when
// it is 1, so workers may keep filling other directions meanwhile. Returns the number of done directions written.
// Throws InputError naming the file when it cannot be written.
uint64_t write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                          const std::atomic<uint8_t>* done, const float* values);

// Reads and verifies (magic, format version, sizes, trailing FNV-1a 64); InputError naming the file otherwise.
Checkpoint read_checkpoint(const std::filesystem::path& path);
// The same from the file's bytes; `name` labels the messages.
Checkpoint read_checkpoint_bytes(const std::string& bytes, const std::string& name);

// InputError naming the checkpoint and the first field that differs, with what to do about it.
void check_resumable(const CheckpointHeader& saved, const CheckpointHeader& wanted,
                     const std::filesystem::path& path);

}  // namespace facetray
