#pragma once
// Runs a shell command as a test's subject: its exit status and everything it printed.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace ffr::test {

struct Outcome {
  int status;          ///< the exit status, -1 when killed by a signal
  std::string output;  ///< stdout and stderr together
};

inline Outcome shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace ffr::test
