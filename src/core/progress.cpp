#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ffr {

std::string format_duration(double seconds) {
  const auto s = static_cast<long>(std::lround(std::max(0.0, seconds)));
  char text[48];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%ld s", s);
  return text;
}

Progress::Progress(std::string label, std::int64_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::update(std::int64_t done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (terminal_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  print(done, extra, false);
}

void Progress::finish(std::int64_t done, const std::string& extra) { print(done, extra, true); }

void Progress::print(std::int64_t done, const std::string& extra, bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  // Work done in whole units (a training iteration) may pass the total: the line says so
  // in its counts, never in a percentage above 100 or a negative ETA.
  const double fraction = total_ > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 1.0;
  std::string line = label_ + " " + std::to_string(done) + "/" + std::to_string(total_) + " " + unit_;
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, " (%.0f%%) · %.3g %s/s · ", 100.0 * fraction, rate, unit_.c_str());
  line += numbers;
  line += final_line ? "took " + format_duration(elapsed)
                     : "ETA " + format_duration(rate > 0 ? static_cast<double>(std::max<std::int64_t>(total_ - done, 0)) / rate : 0.0);
  if (!extra.empty()) line += " · " + extra;
  if (terminal_) std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final_line ? "\n" : "");
  else std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace ffr
