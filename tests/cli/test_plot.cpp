// `facetray plot` and `facetray view`: the PNGs decode with libpng at the stated size and are not uniform; the
// map's orientation and colour maps follow analytic fields (north warm for +z, east warm for +y, viridis for
// magnitudes); bad input exits 2 and leaves no file behind.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "tables/exr_io.hpp"
#include "tables/table_data.hpp"
#include "tests/cli/scratch_dir.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

using Output = facetray::test::CliRun;

// Decoded with the system libpng (simplified API). test_cli does not link libpng, so it is opened at run time.
struct Decoded {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  std::string error;
  const uint8_t* at(int x, int y) const { return rgb.data() + (size_t(y) * width + x) * 3; }
};

Decoded decode_png(const fs::path& path) {
  Decoded d;
  static void* lib = dlopen("libpng16.so.16", RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    d.error = "cannot open libpng16.so.16";
    return d;
  }
  auto begin = reinterpret_cast<decltype(&png_image_begin_read_from_file)>(dlsym(lib, "png_image_begin_read_from_file"));
  auto finish = reinterpret_cast<decltype(&png_image_finish_read)>(dlsym(lib, "png_image_finish_read"));
  auto release = reinterpret_cast<decltype(&png_image_free)>(dlsym(lib, "png_image_free"));
  if (!begin || !finish || !release) {
    d.error = "libpng lacks the simplified read API";
    return d;
  }
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!begin(&im, path.c_str())) {
    d.error = im.message;
    release(&im);
    return d;
  }
  im.format = PNG_FORMAT_RGB;
  d.width = int(im.width);
  d.height = int(im.height);
  d.rgb.resize(PNG_IMAGE_SIZE(im));
  if (!finish(&im, nullptr, d.rgb.data(), 0, nullptr)) d.error = im.message;
  release(&im);
  return d;
}

size_t distinct_colours(const Decoded& d) {
  std::set<uint32_t> s;
  for (size_t i = 0; i + 2 < d.rgb.size(); i += 3) s.insert(uint32_t(d.rgb[i]) << 16 | d.rgb[i + 1] << 8 | d.rgb[i + 2]);
  return s.size();
}

bool warm(const uint8_t* p) { return p[0] > p[2] + 60; }   // cool-warm's red half
bool cool(const uint8_t* p) { return p[2] > p[0] + 60; }   // its blue half

class PlotCli : public facetray::test::ScratchDirTest {
 protected:
  PlotCli() : ScratchDirTest("plot") {}
  // A 5-degree table whose channels are simple functions of the direction d: srp.torque = d (so torque.z is
  // +sin(el), torque.y is +cos(el) sin(az)), srp.force = -2 d, lit_area = 1 + d.x; everything else 0.
  fs::path analytic_table() {
    facetray::TableData t;
    t.grid = {5.0, 5.0};
    for (const auto& name : facetray::channel::required()) t.add_channel(name);
    t.metadata["model_name"] = "analytic";
    for (int j = 0; j < t.grid.n_el(); ++j)
      for (int i = 0; i < t.grid.n_az(); ++i) {
        const Eigen::Vector3d d = t.grid.direction(i, j);
        const size_t k = t.grid.index(i, j);
        for (int a = 0; a < 3; ++a) {
          t.find(facetray::channel::srp_torque[a])[k] = float(d[a]);
          t.find(facetray::channel::srp_force[a])[k] = float(-2.0 * d[a]);
        }
        t.find(facetray::channel::lit_area)[k] = float(1.0 + d.x());
      }
    const fs::path p = dir_ / "analytic.exr";
    facetray::write_exr(t, p);
    return p;
  }
};

TEST_F(PlotCli, SignedChannelIsDivergingWithNorthUp) {
  const fs::path table = analytic_table(), png = dir_ / "map.png";
  const Output r = facetray::test::run_facetray("plot '" + table.string() + "' --channel srp.torque.z --out '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Decoded d = decode_png(png);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.width, 1200);  // the default width
  EXPECT_GT(d.height, 600);  // a 2:1 map plus margins
  EXPECT_GT(distinct_colours(d), 50u);
  // Down the middle column (az ~ 0, inside the map): torque.z = sin(el) is warm in the north, cool in the south.
  double warm_rows = 0, cool_rows = 0;
  int n_warm = 0, n_cool = 0;
  for (int y = 0; y < d.height; ++y) {
    const uint8_t* p = d.at(d.width / 2, y);
    if (warm(p)) warm_rows += y, ++n_warm;
    if (cool(p)) cool_rows += y, ++n_cool;
  }
  ASSERT_GT(n_warm, 100);
  ASSERT_GT(n_cool, 100);
  EXPECT_LT(warm_rows / n_warm, cool_rows / n_cool);
  // Nothing is left beside the picture (the temp file was renamed).
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.path().extension() != ".txt";
  EXPECT_EQ(files, 2u);  // analytic.exr, map.png
}

TEST_F(PlotCli, AzimuthRunsLeftToRight) {
  const fs::path table = analytic_table(), png = dir_ / "y.png";
  const Output r = facetray::test::run_facetray("plot '" + table.string() + "' --channel srp.torque.y --width 800 --out '" +
                                          png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Decoded d = decode_png(png);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.width, 800);
  // Across the middle row (near el = 0): torque.y = cos(el) sin(az) is warm for az in (0, 180), east of centre.
  double warm_cols = 0, cool_cols = 0;
  int n_warm = 0, n_cool = 0;
  for (int x = 0; x < d.width * 3 / 4; ++x) {  // stop short of the colour bar
    const uint8_t* p = d.at(x, d.height / 2);
    if (warm(p)) warm_cols += x, ++n_warm;
    if (cool(p)) cool_cols += x, ++n_cool;
  }
  ASSERT_GT(n_warm, 50);
  ASSERT_GT(n_cool, 50);
  EXPECT_GT(warm_cols / n_warm, cool_cols / n_cool);
}

TEST_F(PlotCli, MagnitudeUsesSequentialMap) {
  const fs::path table = analytic_table(), png = dir_ / "mag.png";
  const Output r = facetray::test::run_facetray("plot '" + table.string() + "' --channel '|srp.torque|' --out '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Decoded d = decode_png(png);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.width, 1200);
  // viridis has no red-dominant colour: the map column holds none, unlike a signed channel's.
  for (int y = 0; y < d.height; ++y) EXPECT_FALSE(warm(d.at(d.width / 2, y))) << "row " << y;
  // lit_area = 1 + x varies over the sphere: a non-uniform viridis map.
  const fs::path lit = dir_ / "lit.png";
  ASSERT_EQ(facetray::test::run_facetray("plot '" + table.string() + "' --channel lit_area --out '" + lit.string() + "'").status, 0);
  const Decoded l = decode_png(lit);
  ASSERT_TRUE(l.error.empty()) << l.error;
  EXPECT_GT(distinct_colours(l), 50u);
}

TEST_F(PlotCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path table = analytic_table();
  const fs::path png = dir_ / "out.png";
  Output r = facetray::test::run_facetray("plot '" + table.string() + "' --channel srp.torqe.z --out '" + png.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no channel 'srp.torqe.z'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("srp.torque.z"), std::string::npos) << r.err;  // suggested
  EXPECT_FALSE(fs::exists(png));

  r = facetray::test::run_facetray("plot '" + (dir_ / "missing.exr").string() + "' --out '" + png.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));

  const fs::path nowhere = dir_ / "no-such-folder" / "map.png";
  r = facetray::test::run_facetray("plot '" + table.string() + "' --out '" + nowhere.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no-such-folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(nowhere.parent_path()));
}

TEST_F(PlotCli, ViewWritesPictureAndLitFraction) {
  const fs::path model = fs::path(FACETRAY_TEST_DATA) / "models" / "demo-sat.toml", png = dir_ / "view.png";
  const Output r = facetray::test::run_facetray("view '" + model.string() + "' --dir 1,0.3,0.5 --from 0.2,-1,0.4 --width 400 --out '" +
                                          png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("lit fraction"), std::string::npos) << r.out;
  const Decoded d = decode_png(png);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.width, 400);
  EXPECT_GT(d.height, 400);  // the square picture plus the legend strip
  EXPECT_GT(distinct_colours(d), 20u);

  const Output bad = facetray::test::run_facetray("view '" + model.string() + "' --dir 0,0,0 --out '" + png.string() + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--dir"), std::string::npos) << bad.err;
}

}  // namespace
