#pragma once
// The tests' one temporary folder. TempDir makes a fresh folder named after its prefix, the
// process and the running test, and removes it when it goes out of scope, unless the
// environment sets KEEP_TMP (to look at what a test wrote). TempDirTest is the same folder as
// a fixture: one per test, in tmp_.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

namespace smctune::test_util {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() /
              (prefix + std::to_string(::getpid()) + "_" + TestName())) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    if (!std::getenv("KEEP_TMP")) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  /// Writes text to the file name inside the folder.
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
  }

 private:
  /// "Suite.Name" of the running test ('/' of a parameterised one as '_'), "none" outside one.
  static std::string TestName() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    if (!info) return "none";
    std::string n = std::string(info->test_suite_name()) + "." + info->name();
    std::replace(n.begin(), n.end(), '/', '_');
    return n;
  }
  std::filesystem::path path_;
};

class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(const std::string& prefix) : prefix_(prefix) {}
  void SetUp() override {
    dir_.emplace(prefix_);
    tmp_ = dir_->path();
  }
  void TearDown() override { dir_.reset(); }
  void Write(const std::string& name, const std::string& text) { dir_->Write(name, text); }
  std::filesystem::path tmp_;

 private:
  std::string prefix_;
  std::optional<TempDir> dir_;
};

}  // namespace smctune::test_util
