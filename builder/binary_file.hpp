#pragma once
// The builder's own binary files (checkpoints, shards): little-endian fields, a trailing FNV-1a 64 digest, and
// atomic writes, so that a name only ever points at a complete file.
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "tables/input_error.hpp"

namespace facetray {

// Writes bytes to path + ".tmp", fsyncs, and renames it over path; `what` names the file in the InputError
// thrown when it cannot be written ("checkpoint", "shard file"). The temporary file is removed on failure.
void write_atomically(const std::filesystem::path& path, const std::string& bytes, const std::string& what);

// The whole file; InputError "PATH: cannot open WHAT" when it cannot be read.
std::string read_whole_file(const std::filesystem::path& path, const std::string& what);

// FNV-1a 64 (Fowler, Noll, Vo): the trailing digest of builder files, which detects a torn or corrupted file.
uint64_t fnv1a64(const char* p, size_t n);

// Throws InputError(corrupt) unless the file's last 8 bytes are the FNV-1a 64 of the bytes before them.
void verify_digest(const std::string& bytes, const std::string& corrupt);

// Raw float / double bytes are written as the host holds them; every supported host is little-endian.
static_assert(std::endian::native == std::endian::little, "builder files are little-endian");

struct ByteWriter {
  std::string b;
  void raw(const void* p, size_t n) {
    if (n > 0) b.append(static_cast<const char*>(p), n);
  }
  void u32(uint32_t v) { raw(&v, 4); }
  void u64(uint64_t v) { raw(&v, 8); }
  void f64(double v) { raw(&v, 8); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
};

// Reads fields in order; any read past the end throws InputError(corrupt).
struct ByteReader {
  const std::string& b;
  std::string corrupt;  // the message for a short or inconsistent file
  size_t pos = 0;
  // Bounds a corrupted header's string lengths before anything is allocated.
  static constexpr uint32_t kMaxString = 1u << 20;
  void need(uint64_t n) const {
    if (n > b.size() - pos) throw InputError(corrupt);
  }
  void raw(void* p, size_t n) {
    need(n);
    if (n > 0) std::memcpy(p, b.data() + pos, n);
    pos += n;
  }
  uint32_t u32() { uint32_t v; raw(&v, 4); return v; }
  uint64_t u64() { uint64_t v; raw(&v, 8); return v; }
  double f64() { double v; raw(&v, 8); return v; }
  std::string str() {
    const uint32_t n = u32();
    if (n > kMaxString) throw InputError(corrupt);
    need(n);
    std::string s(n, '\0');
    raw(s.data(), n);
    return s;
  }
  size_t left() const { return b.size() - pos; }
};

// What identifies one table build, the common first fields of checkpoints and shard files.
struct TableIdentity {
  std::string facetray_version;
  std::string model_hash;
  std::string solver_settings;  // solver_settings_json()
  double az_step_deg = 0.0, el_step_deg = 0.0;
  uint64_t unique = 0;          // the table's unique directions (GridNodes::unique_count)
  std::vector<std::string> channels;
};

// In that order: three strings, two f64, a u64, a u32 count and the channel names.
void write_identity(ByteWriter& w, const TableIdentity& id);
// InputError(r.corrupt) on a count beyond any real table (no channels, or more than 2^16).
TableIdentity read_identity(ByteReader& r);

}  // namespace facetray
