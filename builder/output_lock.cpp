// flock(2) on OUT.lock: released by the kernel when the holder exits, however it exits (kill -9 included).
#include "builder/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "tables/input_error.hpp"

namespace facetray {

OutputLock::OutputLock(const std::filesystem::path& output) {
  path_ = output;
  path_ += ".lock";
  for (int attempt = 0; attempt < 8; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError(output.string() + ": cannot create the lock file " + path_.string() + " (" +
                       std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      ::close(fd_);
      fd_ = -1;
      throw InputError(output.string() + ": another facetray build is writing this output" +
                       (n > 0 ? " (process " + std::string(buf, static_cast<size_t>(n)) + ")" : std::string()) +
                       "; wait for it to finish, or choose another --out");
    }
    // The holder before us may have removed the file after we opened it: then the lock is on a name nobody sees.
    struct stat held {}, now {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
        // The pid only improves the other process's message; the lock itself holds.
      }
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw InputError(output.string() + ": cannot take the lock " + path_.string() + " (it keeps changing)");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace facetray
