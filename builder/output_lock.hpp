#pragma once
// One build per output: an exclusive lock on OUT.lock, held while a build writes OUT and its checkpoint, so a
// second build of the same output fails at once with a clear message and the files are never a mixture of two.
#include <filesystem>

namespace facetray {

class OutputLock {
 public:
  // InputError naming the output (and the holder's process id) when another process holds the lock.
  explicit OutputLock(const std::filesystem::path& output);
  ~OutputLock();  // removes OUT.lock
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace facetray
