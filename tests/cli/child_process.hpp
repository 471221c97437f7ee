#pragma once
// Starting a command as a child process from a test, in its own process group, to interrupt or kill it at a
// chosen moment (signals, kill -9) and then read its exit status and stderr.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tests/solver/build_test_models.hpp"

namespace facetray::test {

struct Child {
  pid_t pid = -1;  // also its process group
  std::filesystem::path err;  // stderr goes here
};

// Starts argv[0] with argv, stderr captured in `err` and stdout discarded (or, with merge_stdout, captured too).
inline Child start_child(std::vector<std::string> argv, const std::filesystem::path& err, bool merge_stdout = false) {
  Child c;
  c.err = err;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::setpgid(0, 0);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int o = merge_stdout ? e : ::open("/dev/null", O_WRONLY);
    ::dup2(e, 2);
    ::dup2(o, 1);
    std::vector<char*> p;
    for (auto& a : argv) p.push_back(a.data());
    p.push_back(nullptr);
    ::execv(p[0], p.data());
    ::_exit(127);
  }
  ::setpgid(c.pid, c.pid);
  return c;
}

struct Finished {
  int status = -1;  // exit status, or -1
  int signal = 0;   // killing signal, or 0
  std::string err;
  long max_rss_kb = 0;  // the child's peak resident set (getrusage)
};

inline Finished wait_for(const Child& c) {
  Finished f;
  int raw = 0;
  rusage ru{};
  if (::wait4(c.pid, &raw, 0, &ru) == c.pid) {
    f.max_rss_kb = ru.ru_maxrss;
    if (WIFEXITED(raw)) f.status = WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) f.signal = WTERMSIG(raw);
  }
  f.err = build_test::read_bytes(c.err);
  return f;
}

inline bool wait_until_exists(const std::filesystem::path& p, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (std::filesystem::exists(p)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace facetray::test
