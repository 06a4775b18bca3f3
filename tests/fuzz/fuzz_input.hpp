#pragma once
// What every fuzz target shares: the input written to a file (ffr's readers take paths, and
// the path is what a user gives them), and the rule that a reader may only succeed or throw
// ffr::Error. Anything else (a crash, a sanitizer report, another exception) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace ffr::fuzz {

/// A file holding `data`, in a folder of this process' own; `extension` as the reader expects.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path folder = [] {
    const auto p = std::filesystem::temp_directory_path() / ("ffr_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  const std::string path = (folder / ("input" + extension)).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return path;
}

/// Runs `read`; an ffr::Error is the clean refusal every bad input must get.
template <class Read>
int refuse_or_accept(Read read) {
  try {
    read();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace ffr::fuzz
