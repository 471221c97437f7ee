#pragma once
// The magic numbers of the builder's own files (builder/), which are not tables: the table readers recognise
// them to say what the file is and what to do with it, instead of "not a table".
#include <filesystem>
#include <string>
#include <string_view>

namespace facetray {

inline constexpr char kCheckpointMagic[8] = {'F', 'T', 'R', 'Y', 'C', 'K', 'P', 'T'};
inline constexpr char kShardMagic[8] = {'F', 'T', 'R', 'Y', 'S', 'H', 'R', 'D'};

// Throws InputError naming the file when it is a shard file or a checkpoint (docs/cluster.md); returns otherwise,
// also when the file cannot be read (the caller reports that).
void refuse_builder_file(const std::filesystem::path& path);
// The same from the file's first bytes; `name` labels the message.
void refuse_builder_bytes(std::string_view head, const std::string& name);

}  // namespace facetray
