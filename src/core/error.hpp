#pragma once
#include <stdexcept>
#include <string>

namespace ffr {

/// A user-facing error: bad input, an unknown name, an out-of-range setting, an I/O
/// failure. The message names the problem and the file or setting involved; the CLI
/// prints it and exits with status 2.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ffr
