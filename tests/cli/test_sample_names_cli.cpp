// `facetray sample [NAME]`: every name writes its documented files into sample-NAME (or --out), an unknown name or a
// triangle count for a fixed-mesh sample exits 2 naming the choices, and the sat's files are unchanged byte for
// byte from before the attitude samples existed (docs/sample-spacecraft.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;
using facetray::test::CliRun;
using facetray::test::quoted;
using facetray::test::run_facetray;

namespace {

class SampleNamesCli : public facetray::test::ScratchDirTest {
 protected:
  SampleNamesCli() : ScratchDirTest("sample-names") {}
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// FNV-1a (64 bit) over each file's name, a NUL and its bytes, in name order.
uint64_t folder_hash(const fs::path& dir) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (const std::string& name : listing(dir)) {
    const std::string bytes = name + std::string(1, '\0') + slurp(dir / name);
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  }
  return h;
}

// The documented file set of each sample (docs/sample-spacecraft.md), sorted.
const std::map<std::string, std::vector<std::string>> kFiles = {
    {"sat",
     {"bus.obj", "hga_dish.obj", "hga_mast.obj", "mag_boom.obj", "magnetometer.obj", "sample-sat.toml", "wing_my.obj",
      "wing_py.obj", "yoke_my.obj", "yoke_py.obj"}},
    {"shuttlecock",
     {"bus.obj", "feather_my.obj", "feather_mz.obj", "feather_py.obj", "feather_pz.obj", "sample-shuttlecock.toml"}},
    {"gg-boom", {"boom.obj", "bus.obj", "sample-gg-boom.toml", "tip_mass.obj"}},
    {"spinner", {"drum.obj", "sample-spinner.toml"}},
    {"dual-spinner", {"body.obj", "sample-dual-spinner.toml"}},
    {"cubesail", {"bus.obj", "cubesail-rcd.toml", "sail.obj", "sample-cubesail.toml"}},
};

}  // namespace

TEST_F(SampleNamesCli, EveryNameWritesItsFilesIntoItsDefaultFolder) {
  for (const auto& [name, files] : kFiles) {
    const CliRun r = run_facetray("sample " + name, dir_);
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    const fs::path folder = dir_ / ("sample-" + name);
    ASSERT_TRUE(fs::is_directory(folder)) << name;
    EXPECT_EQ(listing(folder), files) << name;
    EXPECT_NE(r.out.find("sample-" + name + ".toml"), std::string::npos) << r.out;
    // The model file is the last written and names every mesh it places.
    const std::string model = slurp(folder / ("sample-" + name + ".toml"));
    for (const std::string& f : files)
      if (f.ends_with(".obj")) EXPECT_NE(model.find("mesh = \"" + f + "\""), std::string::npos) << name << " " << f;
    // Written twice without --force: refused, exit 2, the file named.
    const CliRun again = run_facetray("sample " + name, dir_);
    EXPECT_EQ(again.status, 2) << name;
    EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
    EXPECT_EQ(run_facetray("sample " + name + " --force", dir_).status, 0) << name;
  }
  // --out overrides the default folder; the CubeSail's controller file comes along.
  const CliRun r = run_facetray("sample cubesail --out " + quoted(dir_ / "elsewhere"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(listing(dir_ / "elsewhere"), kFiles.at("cubesail"));
  EXPECT_NE(slurp(dir_ / "elsewhere" / "cubesail-rcd.toml").find("[[rcd.panels]]"), std::string::npos);
}

TEST_F(SampleNamesCli, UnknownNameFailsAndListsTheNames) {
  const CliRun r = run_facetray("sample shuttlecok --out " + quoted(dir_ / "x"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'shuttlecok'"), std::string::npos) << r.err;
  for (const auto& [name, files] : kFiles) EXPECT_NE(r.err.find(name), std::string::npos) << name << ": " << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  // A fixed-mesh sample refuses a triangle count rather than ignoring it.
  const CliRun t = run_facetray("sample spinner --triangles 5000 --out " + quoted(dir_ / "y"));
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("--triangles"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("sat"), std::string::npos) << t.err;
  EXPECT_FALSE(fs::exists(dir_ / "y"));
}

TEST_F(SampleNamesCli, SatOutputIsUnchanged) {
  // Hashes of the files `facetray sample` wrote before NAME existed (FNV-1a as above): --triangles 2000 and the
  // default 20000. Changing the sat on purpose means updating them here and saying so in docs/sample-spacecraft.md.
  ASSERT_EQ(run_facetray("sample --out " + quoted(dir_ / "a") + " --triangles 2000").status, 0);
  ASSERT_EQ(run_facetray("sample sat --out " + quoted(dir_ / "b") + " --triangles 2000").status, 0);
  EXPECT_EQ(listing(dir_ / "a"), kFiles.at("sat"));
  for (const std::string& f : kFiles.at("sat")) EXPECT_EQ(slurp(dir_ / "a" / f), slurp(dir_ / "b" / f)) << f;
  EXPECT_EQ(folder_hash(dir_ / "a"), 0x3588c6ea9aa0f8b7ull);
  const CliRun r = run_facetray("sample sat", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sample-sat/sample-sat.toml (20092 triangles, requested 20000)"), std::string::npos) << r.out;
  EXPECT_EQ(folder_hash(dir_ / "sample-sat"), 0x81c13978a6589532ull);
  EXPECT_EQ(run_facetray("sample sat --triangles 1999 --out " + quoted(dir_ / "c")).status, 2);
}
