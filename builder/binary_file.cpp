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

}  // namespace facetray
