// EXR table files: bit-exact round trip, deterministic bytes, layout, and InputError (never a crash) on bad files.
#include <ImfChannelList.h>
#include <ImfCompressionAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfVecAttribute.h>
#include <Imath/half.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "facetray/version.hpp"
#include "tables/analytic_tables.hpp"
#include "tables/csv_io.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"

namespace fs = std::filesystem;
using namespace facetray;

namespace {

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("facetray_exr_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A table exercising everything the format stores: basis, error channels, odd float values, metadata.
TableData full_table() {
  test::Cube cube;
  TableData t = test::cube_table(cube, 15.0, {0.25, -1.5, 3.0}, true);
  for (const auto& e : channel::error) {
    float* p = t.add_channel(e);
    for (size_t k = 0; k < t.grid.size(); ++k) p[k] = 1e-3f * static_cast<float>(k % 7);
  }
  float* odd = t.add_channel("custom.odd");
  odd[0] = std::numeric_limits<float>::quiet_NaN();
  odd[1] = -0.0f;
  odd[2] = std::numeric_limits<float>::denorm_min();
  odd[3] = std::numeric_limits<float>::infinity();
  odd[4] = -std::numeric_limits<float>::max();
  t.metadata[meta::model_name] = "cube";
  t.metadata[meta::model_hash] = "0123456789abcdef";
  t.metadata[meta::materials] = R"({"solar": {"specular": 0.05, "diffuse": 0.1}, "mli": {"specular": 0.6}})";
  t.metadata[meta::drag_model] = "flat_plate";
  t.metadata["empty"] = "";
  t.metadata["unicode"] = "\xc2\xb5m \xe2\x80\x94 ok";
  return t;
}

bool same_data(const TableData& a, const TableData& b) {
  if (a.grid.az_step_deg != b.grid.az_step_deg || a.grid.el_step_deg != b.grid.el_step_deg) return false;
  if (a.reference_point != b.reference_point || a.metadata != b.metadata) return false;
  if (std::set<std::string>(a.channels.begin(), a.channels.end()) !=
      std::set<std::string>(b.channels.begin(), b.channels.end()) || a.channels.size() != b.channels.size())
    return false;
  for (const auto& c : a.channels)
    if (std::memcmp(a.find(c), b.find(c), sizeof(float) * a.grid.size()) != 0) return false;
  return true;
}

// Re-encodes a valid table file with a hand-edited header (all pixels carried over), to make bad files.
void rewrite(const fs::path& src, const fs::path& dst, const std::function<void(Imf::Header&)>& edit) {
  Imf::InputFile in(src.string().c_str());
  Imf::Header h = in.header();
  const Imath::Box2i dw = h.dataWindow();
  const int w = dw.max.x - dw.min.x + 1, rows = dw.max.y - dw.min.y + 1;
  std::map<std::string, std::vector<float>> planes;
  Imf::FrameBuffer fb;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    auto& p = planes[it.name()];
    p.resize(static_cast<size_t>(w) * rows);
    fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(p.data()), 4, 4 * static_cast<size_t>(w)));
  }
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  edit(h);
  Imf::FrameBuffer out_fb;
  std::map<std::string, std::vector<half>> halves;  // OpenEXR does not convert FLOAT buffers to HALF channels
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    auto& p = planes[it.name()];
    p.resize(static_cast<size_t>(w) * rows);
    if (it.channel().type == Imf::HALF) {
      auto& hp = halves[it.name()];
      hp.assign(p.begin(), p.end());
      out_fb.insert(it.name(), Imf::Slice(Imf::HALF, reinterpret_cast<char*>(hp.data()), sizeof(half),
                                          sizeof(half) * static_cast<size_t>(w)));
      continue;
    }
    out_fb.insert(it.name(),
                  Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(p.data()), 4, 4 * static_cast<size_t>(w)));
  }
  Imf::OutputFile out(dst.string().c_str(), h);
  out.setFrameBuffer(out_fb);
  out.writePixels(rows);
}

std::string read_error(const fs::path& p) {
  try {
    read_exr(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class ExrIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = temp_dir();
    good = dir / "good.exr";
    write_exr(full_table(), good);
  }
  fs::path dir, good;
};

}  // namespace

TEST_F(ExrIo, RoundTripIsBitExactForEveryChannelAndMetadata) {
  const TableData original = full_table();
  const TableData back = read_exr(good);
  EXPECT_TRUE(same_data(original, back));
  EXPECT_EQ(back.written_by, FACETRAY_VERSION);
  EXPECT_TRUE(std::isnan(back.find("custom.odd")[0]));
  EXPECT_TRUE(std::signbit(back.find("custom.odd")[1]));
}

TEST_F(ExrIo, SameTableGivesByteIdenticalFilesWhateverThePlaneOrder) {
  TableData t = full_table();
  write_exr(t, dir / "again.exr");
  EXPECT_EQ(slurp(good), slurp(dir / "again.exr"));
  // Reverse the planes: the file stores channels sorted by name, so the bytes must not change.
  TableData r = t;
  r.channels.assign(t.channels.rbegin(), t.channels.rend());
  const size_t n = t.grid.size();
  for (size_t c = 0; c < r.channels.size(); ++c)
    std::memcpy(r.values.data() + c * n, t.find(r.channels[c]), sizeof(float) * n);
  write_exr(r, dir / "reversed.exr");
  EXPECT_EQ(slurp(good), slurp(dir / "reversed.exr"));
}

TEST_F(ExrIo, LayoutIsLatLongWithElevationPlus90OnRowZeroAndTypedAttributes) {
  const TableData t = full_table();
  Imf::InputFile in(good.string().c_str());
  const Imf::Header& h = in.header();
  const Imath::Box2i dw = h.dataWindow();
  EXPECT_EQ(dw.min.x, 0);
  EXPECT_EQ(dw.min.y, 0);
  EXPECT_EQ(dw.max.x, t.grid.n_az() - 1);  // 360 / 15 + 1 = 25 azimuths
  EXPECT_EQ(dw.max.y, t.grid.n_el() - 1);  // 180 / 15 + 1 = 13 elevations
  EXPECT_EQ(t.grid.n_az(), 25);
  EXPECT_EQ(h.compression(), Imf::ZIP_COMPRESSION);
  EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("facetray:format_version").value(), 1);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("facetray:az_step_deg").value(), 15.0);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("facetray:el_step_deg").value(), 15.0);
  EXPECT_EQ(h.typedAttribute<Imf::V3dAttribute>("facetray:reference_point").value(), Imath::V3d(0.25, -1.5, 3.0));
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("facetray:meta:model_name").value(), "cube");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("facetray:version").value(), FACETRAY_VERSION);
  EXPECT_NE(h.findTypedAttribute<Imf::StringAttribute>("facetray:units"), nullptr);
  EXPECT_NE(h.findTypedAttribute<Imf::StringAttribute>("facetray:conventions"), nullptr);
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) EXPECT_EQ(it.channel().type, Imf::FLOAT);

  // The cube's +z face is lit only from above: lit_area is side^2 = 4 at el +90 (file row 0), 0 at el -90.
  const int w = t.grid.n_az(), rows = t.grid.n_el();
  std::vector<float> lit(static_cast<size_t>(w) * rows);
  Imf::FrameBuffer fb;
  fb.insert("lit_area", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(lit.data()), 4, 4 * static_cast<size_t>(w)));
  in.setFrameBuffer(fb);
  in.readPixels(0, rows - 1);
  EXPECT_FLOAT_EQ(lit[0], 4.0f);
  EXPECT_FLOAT_EQ(lit[static_cast<size_t>(rows - 1) * w], 4.0f);  // el -90: the -z face, also 4
  // Row y holds el = 90 - 15 y; pixel x holds az = -180 + 15 x: check against the analytic lit area.
  test::Cube cube;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < w; ++x) {
      constexpr double deg = M_PI / 180.0;
      const double az = (-180.0 + 15.0 * x) * deg, el = (90.0 - 15.0 * y) * deg;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      EXPECT_NEAR(lit[static_cast<size_t>(y) * w + x], cube.lit_area(d), 1e-5) << x << "," << y;
    }
}

TEST_F(ExrIo, WriteIsAtomicAndLeavesNoTempFiles) {
  write_exr(full_table(), good);  // overwrite in place
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_THROW(write_exr(full_table(), dir / "no_such_folder" / "t.exr"), InputError);
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
  TableData bad = full_table();
  bad.values.pop_back();
  EXPECT_THROW(write_exr(bad, dir / "bad.exr"), InputError);
  EXPECT_FALSE(fs::exists(dir / "bad.exr"));
}

TEST_F(ExrIo, TruncatedFilesGiveInputError) {
  const std::string bytes = slurp(good);
  const size_t n = bytes.size();
  for (size_t cut : {size_t{0}, size_t{1}, size_t{3}, size_t{4}, size_t{8}, size_t{64}, size_t{300}, n / 4, n / 2,
                     3 * n / 4, n - 64, n - 5, n - 1}) {
    spit(dir / "cut.exr", bytes.substr(0, cut));
    EXPECT_THROW(read_exr(dir / "cut.exr"), InputError) << "cut at " << cut << " of " << n;
  }
}

TEST_F(ExrIo, CorruptedBytesGiveInputErrorOrTheSameData) {
  const std::string bytes = slurp(good);
  const TableData original = read_exr(good);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> where(0, bytes.size() - 1);
  std::uniform_int_distribution<int> flip(1, 255);
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string bad = bytes;
    const int hits = 1 + trial % 3;
    for (int h = 0; h < hits; ++h) bad[where(rng)] ^= static_cast<char>(flip(rng));
    spit(dir / "corrupt.exr", bad);
    try {
      const TableData t = read_exr(dir / "corrupt.exr");
      // Accepted only if the corruption hit bytes that carry no table data (e.g. pixelAspectRatio).
      EXPECT_TRUE(same_data(original, t)) << "trial " << trial << ": corrupted file read as different data";
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 150);  // most random hits land in compressed pixel data, which zlib and the checksum guard
}

TEST_F(ExrIo, HighlyCompressibleAllZeroTableReadsBack) {
  // ~980:1 compression: the reader's size sanity check must still accept it.
  TableData t;
  t.grid = {0.5, 0.5};
  for (const auto& c : channel::required()) t.add_channel(c);
  for (int k = 0; k < 60; ++k) t.add_channel("zero." + std::to_string(k));
  write_exr(t, dir / "zeros.exr");
  EXPECT_GT(static_cast<double>(t.values.size() * 4) / static_cast<double>(fs::file_size(dir / "zeros.exr")), 500.0);
  EXPECT_TRUE(same_data(t, read_exr(dir / "zeros.exr")));
}

TEST_F(ExrIo, WrongFormatVersionIsNamed) {
  rewrite(good, dir / "v2.exr", [](Imf::Header& h) { h.insert("facetray:format_version", Imf::IntAttribute(2)); });
  const std::string msg = read_error(dir / "v2.exr");
  EXPECT_NE(msg.find("unsupported table format version 2 (this facetray reads 1)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("v2.exr"), std::string::npos) << msg;
}

TEST_F(ExrIo, PlainExrWithoutFormatVersionIsNotATable) {
  // A copy without the attribute: OpenEXR 3.1's Header::erase leaks the erased attribute (LeakSanitizer).
  rewrite(good, dir / "plain.exr", [](Imf::Header& h) {
    Imf::Header fresh(h.displayWindow(), h.dataWindow());
    for (auto it = h.begin(); it != h.end(); ++it)
      if (std::string(it.name()) != "facetray:format_version") fresh.insert(it.name(), it.attribute());
    h = fresh;
  });
  EXPECT_NE(read_error(dir / "plain.exr").find("not a facetray table"), std::string::npos);
}

TEST_F(ExrIo, MissingRequiredChannelIsNamed) {
  rewrite(good, dir / "nodrag.exr", [](Imf::Header& h) {
    Imf::ChannelList kept;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it)
      if (std::string(it.name()) != "drag.torque.y") kept.insert(it.name(), it.channel());
    h.channels() = kept;
  });
  EXPECT_NE(read_error(dir / "nodrag.exr").find("missing required channel 'drag.torque.y'"), std::string::npos);
}

TEST_F(ExrIo, HalfChannelIsRejected) {
  rewrite(good, dir / "half.exr", [](Imf::Header& h) { h.channels()["lit_area"].type = Imf::HALF; });
  EXPECT_NE(read_error(dir / "half.exr").find("channel 'lit_area' is not 32-bit FLOAT"), std::string::npos);
}

TEST_F(ExrIo, GridInconsistentWithDataWindowIsRejected) {
  rewrite(good, dir / "grid.exr", [](Imf::Header& h) { h.insert("facetray:az_step_deg", Imf::DoubleAttribute(10)); });
  EXPECT_NE(read_error(dir / "grid.exr").find("does not match the grid"), std::string::npos);
  rewrite(good, dir / "grid7.exr", [](Imf::Header& h) { h.insert("facetray:el_step_deg", Imf::DoubleAttribute(7)); });
  EXPECT_NE(read_error(dir / "grid7.exr").find("invalid grid"), std::string::npos);
}

TEST_F(ExrIo, EditedPixelsFailTheChecksum) {
  // A re-encode that changes one value but keeps the header: the checksum attribute no longer matches.
  const fs::path edited = dir / "edited.exr";
  {
    TableData t = read_exr(good);
    t.find("lit_area")[5] += 1.0f;
    write_exr(t, edited);
  }
  rewrite(edited, dir / "mixed.exr", [&](Imf::Header& h) {
    Imf::InputFile orig(good.string().c_str());
    h.insert("facetray:checksum", orig.header()["facetray:checksum"]);
  });
  EXPECT_NE(read_error(dir / "mixed.exr").find("checksum mismatch"), std::string::npos);
}

TEST_F(ExrIo, NonExrAndMissingFilesGiveInputError) {
  spit(dir / "text.exr", "az,el,srp\n0,0,1\n");
  EXPECT_NE(read_error(dir / "text.exr").find("not an OpenEXR file"), std::string::npos);
  EXPECT_THROW(read_exr(dir / "absent.exr"), InputError);
  EXPECT_THROW(Table::load(dir / "text.exr"), InputError);
  EXPECT_THROW(Table::load(dir / "absent.exr"), InputError);
  EXPECT_FALSE(is_exr_file(dir / "text.exr"));
  EXPECT_TRUE(is_exr_file(good));
}

TEST_F(ExrIo, TableLoadReadsExr) {
  const Table t = Table::load(good);
  EXPECT_EQ(t.reference_point(), Eigen::Vector3d(0.25, -1.5, 3.0));
  EXPECT_TRUE(t.has_basis());
  EXPECT_TRUE(t.has_errors());
}

TEST_F(ExrIo, TableLoadReadsCsvByExtension) {
  const TableData t = full_table();
  write_csv(t, dir / "t.csv");
  const Table from_csv = Table::load(dir / "t.csv"), from_exr = Table::load(good);
  for (const Eigen::Vector3d d : {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-1, 0.1, -0.4)}) {
    EXPECT_EQ(from_csv.srp(d).force, from_exr.srp(d).force);
    EXPECT_EQ(from_csv.drag(d).torque, from_exr.drag(d).torque);
  }
}

TEST_F(ExrIo, AttributeListingIncludesTypedValues) {
  const auto attrs = read_exr_attributes(good);
  std::map<std::string, std::string> m(attrs.begin(), attrs.end());
  EXPECT_EQ(m.at("facetray:format_version"), "1");
  EXPECT_EQ(m.at("facetray:az_step_deg"), "15");
  EXPECT_EQ(m.at("facetray:reference_point"), "(0.25, -1.5, 3)");
  EXPECT_EQ(m.at("facetray:meta:model_name"), "cube");
}

TEST_F(ExrIo, ExrheaderListsTheChannels) {
  if (std::system("command -v exrheader > /dev/null 2>&1") != 0) GTEST_SKIP() << "exrheader not installed";
  const fs::path out = dir / "exrheader.txt";
  ASSERT_EQ(std::system(("exrheader '" + good.string() + "' > '" + out.string() + "' 2>&1").c_str()), 0);
  const std::string listing = slurp(out);
  for (const char* c : {"srp.force.x", "srp.torque.z", "drag.force.y", "lit_area", "error.srp_force",
                        "basis.solar.specular.force.x", "facetray:format_version", "facetray:reference_point",
                        "zip, multi-scanline blocks"})
    EXPECT_NE(listing.find(c), std::string::npos) << c << " not in:\n" << listing;
  EXPECT_NE(listing.find("32-bit floating-point"), std::string::npos);
}
