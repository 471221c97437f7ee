#pragma once
// Runs the facetray executable from a test and captures its exit status, stdout and stderr: one helper for
// every test folder that checks the command line (exit codes and messages are part of the contract).
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace facetray::test {

struct CliRun {
  int status = -1;  // exit status; -1 when the process did not exit normally
  std::string out, err;
};

// A path quoted for the shell command lines of run_facetray.
inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// `facetray ARGS`, run by the shell (quote paths inside args) in `cwd` when given.
inline CliRun run_facetray(const std::string& args, const std::filesystem::path& cwd = {}) {
  static std::atomic<int> counter{0};
  const std::string stem = "facetray-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto out = std::filesystem::temp_directory_path() / (stem + ".out");
  const auto err = std::filesystem::temp_directory_path() / (stem + ".err");
  std::string cmd = "'" + std::string(FACETRAY_EXE) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  CliRun r;
  const int raw = std::system(cmd.c_str());
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  r.out = slurp(out);
  r.err = slurp(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

}  // namespace facetray::test
