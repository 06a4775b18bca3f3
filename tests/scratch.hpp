#pragma once
// A fresh, empty temporary folder for a test, unique to the process and the label; and a
// fixture that gives each test of a suite its own, removed afterwards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace ffr::test {

inline std::filesystem::path scratch_dir(const std::string& suite, const std::string& label) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("ffr_" + suite + "_" + std::to_string(::getpid()) + "_" + label);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// A test fixture with a fresh folder per test, named after the suite and the test.
class ScratchFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = scratch_dir(info->test_suite_name(), info->name());
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::string file(const std::string& name) const { return (folder_ / name).string(); }

  std::filesystem::path folder_;
};

}  // namespace ffr::test
