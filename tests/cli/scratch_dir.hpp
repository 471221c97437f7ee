#pragma once
// A fresh scratch folder per CLI test, removed afterwards, and a writer for small input files in it: the fixture the
// command-line tests share (the facetray binary must exist, or the test stops at once).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace facetray::test {

class ScratchDirTest : public ::testing::Test {
 protected:
  // The folder is TMP/facetray-<prefix>-<pid>-<test name>, so parallel CTest runs never share one.
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(FACETRAY_EXE)) << "build the facetray target first: " << FACETRAY_EXE;
    dir_ = std::filesystem::temp_directory_path() /
           ("facetray-" + prefix_ + "-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace facetray::test
