// The builder's binary files: atomic writes, whole-file reads, the digest.
#include "builder/binary_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

void write_atomically(const fs::path& path, const std::string& bytes, const std::string& what) {
  fs::path tmp = path;
  tmp += ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path.string() + ": cannot write " + what + " (" + std::strerror(errno) + ")");
  size_t off = 0;
  bool ok = true;
  while (ok && off < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (w < 0 && errno == EINTR) continue;  // a signal (Ctrl-C) landed on this thread
    ok = w > 0;
    if (ok) off += static_cast<size_t>(w);
  }
  const int err = ok ? 0 : errno;
  // fsync before rename: after a power cut the name never points at unwritten blocks.
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string() + ": cannot write " + what + " (" +
                     std::strerror(err ? err : (errno ? errno : EIO)) + ")");
  }
}


std::string read_whole_file(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read " + what);
  return std::move(ss).str();
}

uint64_t fnv1a64(const char* p, size_t n) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 0x100000001b3ULL;
  return h;
}

void verify_digest(const std::string& bytes, const std::string& corrupt) {
  if (bytes.size() < 8) throw InputError(corrupt);
  uint64_t sum;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (sum != fnv1a64(bytes.data(), bytes.size() - 8)) throw InputError(corrupt);
}

void write_identity(ByteWriter& w, const TableIdentity& id) {
  w.str(id.facetray_version);
  w.str(id.model_hash);
  w.str(id.solver_settings);
  w.f64(id.az_step_deg);
  w.f64(id.el_step_deg);
  w.u64(id.unique);
  w.u32(static_cast<uint32_t>(id.channels.size()));
  for (const auto& c : id.channels) w.str(c);
}

TableIdentity read_identity(ByteReader& r) {
  constexpr uint32_t kMaxChannels = 1u << 16;
  TableIdentity id;
  id.facetray_version = r.str();
  id.model_hash = r.str();
  id.solver_settings = r.str();
  id.az_step_deg = r.f64();
  id.el_step_deg = r.f64();
  id.unique = r.u64();
  const uint32_t c = r.u32();
  if (c == 0 || c > kMaxChannels) throw InputError(r.corrupt);
  for (uint32_t k = 0; k < c; ++k) id.channels.push_back(r.str());
  return id;
}

}  // namespace facetray
