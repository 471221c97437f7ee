// OpenEXR table files (docs/table-format.md): in-memory streams so writes are atomic and reads are bounds-checked.
#include "tables/exr_io.hpp"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfVecAttribute.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>


#include "facetray/version.hpp"
#include "tables/builder_files.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray {

namespace {

namespace fs = std::filesystem;

// Attribute names: the contract in docs/table-format.md.
const std::string kPrefix = "facetray:";
const std::string kMetaPrefix = "facetray:meta:";
const std::string kFormatVersion = "facetray:format_version";
const std::string kAzStep = "facetray:az_step_deg";
const std::string kElStep = "facetray:el_step_deg";
const std::string kUnits = "facetray:units";
const std::string kConventions = "facetray:conventions";
const std::string kReferencePoint = "facetray:reference_point";
const std::string kVersion = "facetray:version";
const std::string kChecksum = "facetray:checksum";

const char* const kUnitsText =
    "force: m^2 (N per Pa of pressure); torque: m^3 (N m per Pa); lit_area: m^2; error.*: the unit of the "
    "quantity; pressure is P for srp.*, q = rho v^2 / 2 for drag.*";
const char* const kConventionsText =
    "body frame; dir = unit vector from the spacecraft toward the Sun (srp) or along the spacecraft velocity "
    "relative to the air (drag); azimuth = atan2(y, x), elevation = asin(z), degrees; pixel x = i: azimuth "
    "-180 + i * az_step_deg; row y: elevation 90 - y * el_step_deg (row 0 = +90); force = physical force on the "
    "spacecraft; torque about facetray:reference_point (m)";

// Seekable growable byte buffer: OpenEXR seeks back to patch the line offset table.
class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("<memory>") {}
  void write(const char c[], int n) override {
    if (pos_ + n > bytes_.size()) bytes_.resize(pos_ + n);
    std::memcpy(bytes_.data() + pos_, c, static_cast<size_t>(n));
    pos_ += n;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  uint64_t pos_ = 0;
};

// Reads never run past the buffer: OpenEXR gets an exception instead of an out-of-bounds read.
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || pos_ > bytes_.size() || static_cast<uint64_t>(n) > bytes_.size() - pos_)
      throw std::runtime_error("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, static_cast<size_t>(n));
    pos_ += n;
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }
  void clear() override {}

 private:
  const std::string& bytes_;
  uint64_t pos_ = 0;
};

// FNV-1a 64 (Fowler, Noll, Vo): a cheap deterministic digest; detects corruption of bytes zlib does not cover.
struct Fnv1a {
  uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 0x100000001b3ULL;
  }
  void str(const std::string& s) {
    const uint64_t n = s.size();
    u64(n);
    bytes(s.data(), s.size());
  }
  void u64(uint64_t v) {
    unsigned char b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<unsigned char>(v >> (8 * k));  // little endian everywhere
    bytes(b, 8);
  }
  void f64(double d) {
    uint64_t v;
    std::memcpy(&v, &d, 8);
    u64(v);
  }
};

// Digest of everything the file carries for facetray: grid, reference point, metadata, channels by name, values.
std::string checksum(const TableData& t) {
  Fnv1a f;
  f.f64(t.grid.az_step_deg);
  f.f64(t.grid.el_step_deg);
  for (int k = 0; k < 3; ++k) f.f64(t.reference_point[k]);
  f.u64(t.metadata.size());
  for (const auto& [k, v] : t.metadata) {
    f.str(k);
    f.str(v);
  }
  std::vector<std::string> names = t.channels;
  std::sort(names.begin(), names.end());  // independent of plane order, as the file is
  const size_t n = t.grid.size();
  for (const auto& name : names) {
    f.str(name);
    const float* p = t.find(name);
    for (size_t k = 0; k < n; ++k) {
      uint32_t v;
      std::memcpy(&v, p + k, 4);
      unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                            static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
      f.bytes(b, 4);
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, f.h);
  return buf;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open table file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read table file");
  return std::move(ss).str();
}

bool has_exr_magic(const std::string& bytes) {
  return bytes.size() >= 4 && static_cast<unsigned char>(bytes[0]) == 0x76 &&
         static_cast<unsigned char>(bytes[1]) == 0x2f && static_cast<unsigned char>(bytes[2]) == 0x31 &&
         static_cast<unsigned char>(bytes[3]) == 0x01;
}

// Rows are flipped between memory (j = 0 at el -90) and file (y = 0 at el +90): the lat-long map convention.
void flip_rows(const float* src, float* dst, int n_az, int n_el) {
  for (int y = 0; y < n_el; ++y)
    std::memcpy(dst + static_cast<size_t>(y) * n_az, src + static_cast<size_t>(n_el - 1 - y) * n_az,
                sizeof(float) * static_cast<size_t>(n_az));
}

template <class A>
const A& required_attribute(const Imf::Header& h, const std::string& name, const std::string& file) {
  const A* a = h.findTypedAttribute<A>(name);
  if (!a) {
    if (h.find(name) != h.end())
      throw InputError(file + ": attribute '" + name + "' has type " + h[name].typeName() + ", expected " +
                       A::staticTypeName());
    throw InputError(file + ": missing attribute '" + name + "'");
  }
  return *a;
}

// Walks the header's attribute list (OpenEXR file layout: magic, version, then name\0 type\0 size value, ended
// by an empty name) before OpenEXR does: OpenEXR allocates a declared size before reading it, so a few bytes that
// claim a gigabyte would hang it. Also refuses what no facetray table is (multi-part, deep).
void check_exr_header(const std::string& bytes, const std::string& file) {
  if (!has_exr_magic(bytes)) {
    refuse_builder_bytes(bytes, file);
    throw InputError(file + ": not an OpenEXR file (bad magic number)");
  }
  if (bytes.size() < 8) throw InputError(file + ": truncated OpenEXR header");
  uint32_t version;
  std::memcpy(&version, bytes.data() + 4, 4);
  if (version & 0x1800u) throw InputError(file + ": a multi-part or deep OpenEXR file is not a facetray table");
  size_t at = 8;
  auto cstring = [&](const char* what) {
    const size_t end = bytes.find('\0', at);
    if (end == std::string::npos || end - at > 255)
      throw InputError(file + ": corrupted OpenEXR header (" + what + " not terminated)");
    std::string out = bytes.substr(at, end - at);
    at = end + 1;
    return out;
  };
  std::set<std::string> seen;
  int32_t window[4] = {0, 0, -1, -1};  // dataWindow: x min, y min, x max, y max
  size_t channels = 0;
  for (;;) {
    const std::string name = cstring("attribute name");
    if (name.empty()) break;
    const std::string type = cstring("attribute type");
    if (bytes.size() - at < 4) throw InputError(file + ": truncated OpenEXR header (attribute '" + name + "')");
    int32_t size;
    std::memcpy(&size, bytes.data() + at, 4);
    at += 4;
    if (size < 0 || static_cast<uint64_t>(size) > bytes.size() - at)
      throw InputError(file + ": OpenEXR header attribute '" + name + "' declares " + std::to_string(size) +
                       " bytes; the file has " + std::to_string(bytes.size() - at) + " left");
    if (name == "dataWindow" && type == "box2i" && size == 16) std::memcpy(window, bytes.data() + at, 16);
    if (name == "channels" && type == "chlist")  // name\0, then 16 bytes per channel, then a closing \0
      for (size_t c = at; c < at + static_cast<size_t>(size) && bytes[c] != '\0'; ++channels) {
        const size_t end = bytes.find('\0', c);
        if (end == std::string::npos || end + 17 > at + static_cast<size_t>(size)) break;
        c = end + 17;
      }
    seen.insert(name);
    at += static_cast<size_t>(size);
  }
  // The attributes OpenEXR requires of every file: without them it falls back to defaults that can make it read
  // for seconds.
  for (const char* required : {"channels", "compression", "dataWindow", "displayWindow", "lineOrder",
                               "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth"})
    if (!seen.count(required)) throw InputError(file + ": OpenEXR header has no '" + required + "' attribute");
  // The data window against the file: its line offset table (8 bytes per block of at most 16 lines) must fit in
  // what is left, and its pixels in what Deflate could have compressed into the whole file.
  const int64_t w = int64_t(window[2]) - window[0] + 1, h = int64_t(window[3]) - window[1] + 1;
  const double pixels = double(w) * double(h) * double(std::max<size_t>(channels, 1)) * 4.0;
  if (w <= 0 || h <= 0 || static_cast<uint64_t>(8 * ((h + 15) / 16)) > bytes.size() - at ||
      pixels > 2048.0 * double(bytes.size()) + 1e6)
    throw InputError(file + ": OpenEXR data window (" + std::to_string(window[0]) + "," + std::to_string(window[1]) +
                     ")-(" + std::to_string(window[2]) + "," + std::to_string(window[3]) + ") does not fit a " +
                     std::to_string(bytes.size()) + "-byte file (corrupted)");
}

TableData decode(const std::string& bytes, const std::string& file) {
  check_exr_header(bytes, file);
  MemoryIStream stream(bytes, file);
  Imf::InputFile in(stream, 0);  // 0 threads: the runtime starts no hidden thread pools
  const Imf::Header& h = in.header();

  if (!h.findTypedAttribute<Imf::IntAttribute>(kFormatVersion))
    throw InputError(file + ": not a facetray table (no '" + kFormatVersion + "' int attribute)");
  const int version = h.typedAttribute<Imf::IntAttribute>(kFormatVersion).value();
  if (version != kTableFormatVersion)
    throw InputError(file + ": unsupported table format version " + std::to_string(version) +
                     " (this facetray reads " + std::to_string(kTableFormatVersion) + ")");

  TableData t;
  t.grid.az_step_deg = required_attribute<Imf::DoubleAttribute>(h, kAzStep, file).value();
  t.grid.el_step_deg = required_attribute<Imf::DoubleAttribute>(h, kElStep, file).value();
  if (!t.grid.valid() || t.grid.az_step_deg < kMinGridStepDeg || t.grid.el_step_deg < kMinGridStepDeg)
    throw InputError(file + ": invalid grid: az_step_deg " + std::to_string(t.grid.az_step_deg) +
                     ", el_step_deg " + std::to_string(t.grid.el_step_deg) + " (must divide 360 and 180, >= " +
                     std::to_string(kMinGridStepDeg) + ")");
  const Imath::V3d r = required_attribute<Imf::V3dAttribute>(h, kReferencePoint, file).value();
  t.reference_point = {r.x, r.y, r.z};
  if (!t.reference_point.allFinite()) throw InputError(file + ": non-finite '" + kReferencePoint + "'");
  if (const auto* v = h.findTypedAttribute<Imf::StringAttribute>(kVersion)) t.written_by = v->value();
  const std::string expected_sum = required_attribute<Imf::StringAttribute>(h, kChecksum, file).value();
  for (auto it = h.begin(); it != h.end(); ++it) {
    const std::string name = it.name();
    if (name.rfind(kMetaPrefix, 0) != 0) continue;
    const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
    if (!s) throw InputError(file + ": attribute '" + name + "' must be a string");
    t.metadata[name.substr(kMetaPrefix.size())] = s->value();
  }

  const int n_az = t.grid.n_az(), n_el = t.grid.n_el();
  const Imath::Box2i dw = h.dataWindow();
  if (dw.min.x != 0 || dw.min.y != 0 || dw.max.x != n_az - 1 || dw.max.y != n_el - 1)
    throw InputError(file + ": data window (" + std::to_string(dw.min.x) + "," + std::to_string(dw.min.y) + ")-(" +
                     std::to_string(dw.max.x) + "," + std::to_string(dw.max.y) + ") does not match the grid (" +
                     std::to_string(n_az) + " azimuths x " + std::to_string(n_el) + " elevations)");
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    if (it.channel().type != Imf::FLOAT)
      throw InputError(file + ": channel '" + it.name() + "' is not 32-bit FLOAT");
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
      throw InputError(file + ": channel '" + it.name() + "' is subsampled");
    t.channels.push_back(it.name());
  }
  for (const auto& c : channel::required())
    if (std::find(t.channels.begin(), t.channels.end(), c) == t.channels.end())
      throw InputError(file + ": missing required channel '" + c + "'");

  const size_t plane = t.grid.size();
  // Deflate never compresses better than ~1032:1 (all-zero tables reach ~980:1), so a claim beyond 2048:1 is a
  // corrupted header: refuse before allocating.
  const double raw_bytes = 4.0 * static_cast<double>(plane) * static_cast<double>(t.channels.size());
  if (raw_bytes > 2048.0 * static_cast<double>(bytes.size()) + 1e6)
    throw InputError(file + ": header claims " + std::to_string(raw_bytes) + " bytes of pixels in a " +
                     std::to_string(bytes.size()) + "-byte file (corrupted)");
  std::vector<float> file_order(t.channels.size() * plane);
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < t.channels.size(); ++c)
    fb.insert(t.channels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(file_order.data() + c * plane),
                                        sizeof(float), sizeof(float) * static_cast<size_t>(n_az)));
  in.setFrameBuffer(fb);
  in.readPixels(0, n_el - 1);

  t.values.resize(file_order.size());
  for (size_t c = 0; c < t.channels.size(); ++c)
    flip_rows(file_order.data() + c * plane, t.values.data() + c * plane, n_az, n_el);
  if (checksum(t) != expected_sum)
    throw InputError(file + ": checksum mismatch (file corrupted): header says " + expected_sum);
  t.check(file);
  return t;
}

}  // namespace

bool is_exr_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char b[4] = {};
  if (!in.read(b, 4)) return false;
  return has_exr_magic(std::string(b, 4));
}

void write_exr(const TableData& t, const fs::path& path) {
  t.check(path.string());
  const int n_az = t.grid.n_az(), n_el = t.grid.n_el();
  Imf::Header h(n_az, n_el);
  h.compression() = Imf::ZIP_COMPRESSION;  // lossless; 16-line blocks
  h.insert(kFormatVersion, Imf::IntAttribute(kTableFormatVersion));
  h.insert(kAzStep, Imf::DoubleAttribute(t.grid.az_step_deg));
  h.insert(kElStep, Imf::DoubleAttribute(t.grid.el_step_deg));
  h.insert(kUnits, Imf::StringAttribute(kUnitsText));
  h.insert(kConventions, Imf::StringAttribute(kConventionsText));
  h.insert(kReferencePoint,
           Imf::V3dAttribute(Imath::V3d(t.reference_point.x(), t.reference_point.y(), t.reference_point.z())));
  h.insert(kVersion, Imf::StringAttribute(FACETRAY_VERSION));
  h.insert(kChecksum, Imf::StringAttribute(checksum(t)));
  for (const auto& [key, value] : t.metadata) {
    if (key.empty()) throw InputError(path.string() + ": empty metadata key");
    h.insert(kMetaPrefix + key, Imf::StringAttribute(value));
  }

  const size_t plane = t.grid.size();
  std::vector<float> file_order(t.values.size());
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < t.channels.size(); ++c) {
    h.channels().insert(t.channels[c], Imf::Channel(Imf::FLOAT));
    flip_rows(t.values.data() + c * plane, file_order.data() + c * plane, n_az, n_el);
    fb.insert(t.channels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(file_order.data() + c * plane),
                                        sizeof(float), sizeof(float) * static_cast<size_t>(n_az)));
  }

  MemoryOStream stream;
  try {
    Imf::OutputFile out(stream, h, 0);  // 0 threads: byte-identical output whatever the caller's thread pool
    out.setFrameBuffer(fb);
    out.writePixels(n_el);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": cannot encode OpenEXR table: " + e.what());
  }

  text::write_atomically(path, [&](std::ostream& out) {
    out.write(stream.bytes().data(), static_cast<std::streamsize>(stream.bytes().size()));
  });
}

TableData read_exr(const fs::path& path) { return read_exr_bytes(read_bytes(path), path.string()); }

TableData read_exr_bytes(const std::string& bytes, const std::string& file) {
  try {
    return decode(bytes, file);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // Iex::BaseExc and std::bad_alloc from a corrupted file
    throw InputError(file + ": corrupted or unreadable OpenEXR table: " + e.what());
  }
}

std::vector<std::pair<std::string, std::string>> read_exr_attributes(const fs::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_bytes(path);
  check_exr_header(bytes, file);
  std::vector<std::pair<std::string, std::string>> out;
  try {
    MemoryIStream stream(bytes, file);
    Imf::InputFile in(stream, 0);
    const Imf::Header& h = in.header();
    for (auto it = h.begin(); it != h.end(); ++it) {
      const Imf::Attribute& a = it.attribute();
      std::ostringstream v;
      v.precision(17);
      if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&a)) v << s->value();
      else if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&a)) v << i->value();
      else if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&a)) v << d->value();
      else if (auto* p = dynamic_cast<const Imf::V3dAttribute*>(&a))
        v << "(" << p->value().x << ", " << p->value().y << ", " << p->value().z << ")";
      else v << "<" << a.typeName() << ">";
      out.emplace_back(it.name(), v.str());
    }
  } catch (const std::exception& e) {
    throw InputError(file + ": corrupted or unreadable OpenEXR table: " + e.what());
  }
  return out;
}

}  // namespace facetray
