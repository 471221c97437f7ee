// Telling a user who hands a shard or a checkpoint to a table reader what it is.
#include "tables/builder_files.hpp"

#include <cstring>
#include <fstream>

#include "tables/input_error.hpp"

namespace facetray {

void refuse_builder_file(const std::filesystem::path& path) {
  char b[8] = {};
  std::ifstream in(path, std::ios::binary);
  if (in.read(b, 8)) refuse_builder_bytes(std::string_view(b, 8), path.string());
}

void refuse_builder_bytes(std::string_view b, const std::string& name) {
  if (b.size() < 8) return;
  if (std::memcmp(b.data(), kShardMagic, 8) == 0)
    throw InputError(name + ": is a facetray shard file (one part of a table built with build --shard), "
                     "not a table: join every shard with `facetray merge SHARDS... --out TABLE.exr` first");
  if (std::memcmp(b.data(), kCheckpointMagic, 8) == 0)
    throw InputError(name + ": is a facetray build checkpoint, not a table: finish the build with "
                     "`facetray build ... --resume`");
}

}  // namespace facetray
