// `facetray merge SHARD... --out TABLE.exr`: joins the shard files of `build --shard K/N` into the table one
// process would have built (docs/cluster.md).
#include <iostream>

#include "builder/merge.hpp"
#include "cli/command.hpp"

namespace facetray::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> shards;
  std::string out;
  bool quiet = false;
};

const Command kMerge("merge", "Join the shard files of `build --shard K/N` into one table", [](CLI::App& sub) {
  auto o = std::make_shared<MergeOptions>();
  sub.add_option("SHARDS", o->shards, "Every shard file of one build, in any order")->required();
  sub.add_option("--out", o->out, "Output table (.exr; written atomically: temp file, then rename)")->required();
  sub.add_flag("--quiet", o->quiet, "No summary line");
  sub.callback([o] {
    const std::vector<std::filesystem::path> files(o->shards.begin(), o->shards.end());
    const MergeOutcome r = merge_shards(files, o->out);
    if (!o->quiet)
      std::cerr << "merge: wrote " << o->out << " from " << r.shards << " shards (" << r.unique
                << " unique directions)\n";
  });
});

}  // namespace
}  // namespace facetray::cli
