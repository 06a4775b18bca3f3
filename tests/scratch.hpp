#pragma once
// A fresh, empty temporary folder for a test, unique to the process and the label.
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

}  // namespace ffr::test
