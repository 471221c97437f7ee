// The reader bugs fuzzing found (tests/data/reliability/, from ../shared/reliability/reproducers): each input now
// ends in a clear InputError, exit status 2, naming the file, within 1 s and 64 MB (docs/reliability.md).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/cli/child_process.hpp"
#include "tests/solver/build_test_models.hpp"

namespace {

namespace fs = std::filesystem;
using facetray::test::contains;
using facetray::test::Finished;

const fs::path kData = fs::path(FACETRAY_TEST_DATA) / "reliability";

struct Case {
  std::string file;                 // in tests/data/reliability
  std::vector<std::string> command;  // facetray arguments; FILE is replaced by the reproducer's path
  std::string message;              // part of the error
};

// Runs facetray with the reproducer (stdout and stderr together: check-spad lists violations on stdout) and holds it to the contract: status 2, the file and the reason named, no
// crash, within the time and memory bounds (sanitizer builds run slower and map shadow memory: the bounds are
// then reported, not asserted).
void expect_clean_refusal(const Case& c, const fs::path& file) {
  std::vector<std::string> argv = {FACETRAY_EXE};
  for (const auto& a : c.command) argv.push_back(a == "FILE" ? file.string() : a);
  const fs::path err = fs::temp_directory_path() / ("facetray-repro-" + std::to_string(::getpid()) + ".err");
  const auto t0 = std::chrono::steady_clock::now();
  const Finished f = facetray::test::wait_for(facetray::test::start_child(argv, err, /*merge_stdout=*/true));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove(err);
  EXPECT_EQ(f.signal, 0) << c.file << ": killed by signal " << f.signal;
  EXPECT_EQ(f.status, 2) << c.file << "\n" << f.err;
  EXPECT_TRUE(contains(f.err, file.filename().string())) << c.file << ": the file is not named\n" << f.err;
  EXPECT_TRUE(contains(f.err, c.message)) << c.file << "\n" << f.err;
  EXPECT_FALSE(contains(f.err, "Sanitizer")) << f.err;
#ifdef FACETRAY_SANITIZED
  std::cout << c.file << ": " << seconds << " s, " << f.max_rss_kb / 1024 << " MB (sanitizer build: not asserted)\n";
#else
  EXPECT_LT(seconds, 1.0) << c.file;
  EXPECT_LT(f.max_rss_kb, 64 * 1024) << c.file;
#endif
}

TEST(Reproducers, EachEndsInAClearInputError) {
  const std::vector<Case> cases = {
      {"spad-torque-before-force.spo", {"import-spad", "FILE", "--out", "/tmp/facetray-repro.exr"},
       "must come after Force(X)"},
      {"spad-torque-before-force.spo", {"check-spad", "FILE"}, "comes before the Force columns"},
      {"gltf-draco-float-indices.gltf", {"inspect", "FILE", "--no-rays"}, "glTF indices must be unsigned"},
      {"glb-json-chunk-704MB.glb", {"inspect", "FILE", "--no-rays"}, "GLB header declares"},
      {"glb-json-chunk-over-1GiB.glb", {"inspect", "FILE", "--no-rays"}, "GLB header declares"},
      {"exr-huge-string-attribute.exr", {"info", "FILE"}, "declares 1600610674 bytes"},
      {"exr-huge-string-attribute.exr", {"query", "FILE", "--dir", "1,0,0"}, "declares 1600610674 bytes"},
      // Found by tests/fuzz (mesh target): assimp leaks inside its STL reader (assimp#5946); still a clean refusal.
      {"assimp-stl-ascii-leak.stl", {"inspect", "FILE", "--no-rays"}, "STL: Invalid number of vertices"},
      // Found by tests/fuzz (obj target): an mtllib name too long for the OS made the missing-library check throw
      // std::filesystem_error (exit 1) instead of warning.
      {"obj-mtllib-name-too-long.obj", {"inspect", "FILE", "--no-rays"}, "empty mesh: no triangles"},
      // Found by tests/fuzz (mesh target): a face with no vertices left assimp's primitive flags wrong, and its
      // triangulation aborted the process on an ai_assert (exit 134). The fuzzed file now stops at its header;
      // the hand-made one (a valid header, a face of 0 vertices) reaches the face check.
      {"ply-assimp-triangulate-abort.ply", {"inspect", "FILE", "--no-rays"}, "is not a PLY header statement"},
      {"ply-face-without-vertices.ply", {"inspect", "FILE", "--no-rays"}, "face 1 has no vertices"},
      // Found by tests/fuzz (mesh target): assimp loops for minutes on a PLY header without end_header.
      {"ply-no-end-header.ply", {"inspect", "FILE", "--no-rays"}, "'end[header' is not a PLY header statement"},
      // Found by tests/fuzz (mesh target): a .gltf that is no JSON sent assimp guessing the format from the
      // content, and its irrMesh reader hung.
      {"gltf-not-json-assimp-hang.gltf", {"inspect", "FILE", "--no-rays"}, "not a glTF file"},
      // Found by tests/fuzz (mesh target): a malformed property line made assimp allocate 15 GB.
      {"ply-malformed-property-oom.ply", {"inspect", "FILE", "--no-rays"}, "is not a PLY header statement"},
  };
  for (const Case& c : cases) expect_clean_refusal(c, kData / c.file);
  EXPECT_FALSE(fs::exists("/tmp/facetray-repro.exr"));
}

// A checkpoint is read by `build --resume` from OUT.partial: each crafted one is refused before any work.
TEST(Reproducers, CraftedCheckpointsAreRefused) {
  facetray::build_test::TempDir dir("repro-ckpt");
  const fs::path model = facetray::build_test::write_box_model(dir.path);
  for (const char* name : {"checkpoint-count-underflow.exr.partial", "checkpoint-zero-unique.exr.partial"}) {
    fs::copy_file(kData / name, dir / "t.exr.partial", fs::copy_options::overwrite_existing);
    fs::permissions(dir / "t.exr.partial", fs::perms::owner_read | fs::perms::owner_write);
    expect_clean_refusal({name, {"build", model.string(), "--step", "30", "--out", (dir / "t.exr").string(),
                                 "--resume", "--quiet"}, "checkpoint is truncated or corrupted"},
                         dir / "t.exr.partial");
    EXPECT_FALSE(fs::exists(dir / "t.exr"));
  }
}

}  // namespace
