// `facetray inspect` on bad model files: exit status 2 (bad input) and the located message on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kModels = fs::path(FACETRAY_TEST_DATA) / "models";

using facetray::test::CliRun;

CliRun run_inspect(const fs::path& model) { return facetray::test::run_facetray("inspect '" + model.string() + "'"); }

// 1-based line of the first line of the file that contains `needle`: the truth for the reported line.
int line_in_file(const fs::path& file, const std::string& needle) {
  std::ifstream in(file);
  std::string line;
  for (int i = 1; std::getline(in, line); ++i)
    if (line.find(needle) != std::string::npos) return i;
  return 0;
}

void expect_bad(const std::string& name, const std::string& needle, const std::string& fragment) {
  ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << "build the facetray target first: " << FACETRAY_EXE;
  const fs::path model = kModels / name;
  const int line = line_in_file(model, needle);
  ASSERT_GT(line, 0) << "fixture " << name << " lacks '" << needle << "'";
  const CliRun r = run_inspect(model);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(model.string() + ":" + std::to_string(line) + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(ModelErrorsCli, UnknownKey) {
  expect_bad("bad-unknown-key.toml", "specularr", "unknown key 'specularr' in [materials.mli]; did you mean 'specular'?");
}

TEST(ModelErrorsCli, MissingMesh) {
  expect_bad("bad-missing-mesh.toml", "mesh =", (kModels / "meshes" / "no-such-bus.obj").string());
}

TEST(ModelErrorsCli, SyntaxError) { expect_bad("bad-syntax.toml", "0.50,", "TOML syntax error"); }

TEST(ModelErrorsCli, UndefinedMaterial) {
  expect_bad("bad-material-ref.toml", "kaptn", "material 'kaptn' is not defined in [materials]; did you mean 'kapton'?");
}

TEST(ModelErrorsCli, MissingModelFileIsBadInput) {
  ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << FACETRAY_EXE;
  const fs::path model = kModels / "no-such-model.toml";
  const CliRun r = run_inspect(model);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(model.string()), std::string::npos) << r.err;
}

TEST(ModelErrorsCli, GoodModelIsNotAnError) {
  // The counterpart of the cases above: the same reader accepts the documented example.
  ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << FACETRAY_EXE;
  const CliRun r = run_inspect(kModels / "demo-sat.toml");
  EXPECT_EQ(r.status, 0) << r.err;
}

}  // namespace
