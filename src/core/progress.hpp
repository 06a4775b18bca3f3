#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace ffr {

/// A live progress line on stderr for long work: done/total, rate, ETA. On a terminal it
/// redraws one line; otherwise it prints a line at most every few seconds.
class Progress {
 public:
  Progress(std::string label, std::int64_t total, std::string unit);
  /// Reports that `done` units are finished; `extra` is appended to the line.
  void update(std::int64_t done, const std::string& extra = "");
  /// Prints the final line with the units actually done (fewer than total if stopped).
  void finish(std::int64_t done, const std::string& extra = "");

 private:
  void print(std::int64_t done, const std::string& extra, bool final_line);

  std::string label_, unit_;
  std::int64_t total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

/// "1 h 02 min", "3 min 05 s", "12 s".
std::string format_duration(double seconds);

}  // namespace ffr
