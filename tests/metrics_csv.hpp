#pragma once
// What a seed decides in a run's metrics.csv: every column but the wall-clock ones.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ffr::test {

/// metrics.csv of `run` without its wall-clock columns (those named *_seconds).
inline std::string seeded_metrics(const std::filesystem::path& run) {
  std::ifstream file(run / "metrics.csv");
  std::string header, line, kept;
  std::getline(file, header);
  std::vector<bool> keep;
  for (std::istringstream h(header); std::getline(h, line, ',');) {
    keep.push_back(line.size() < 8 || line.compare(line.size() - 8, 8, "_seconds") != 0);
  }
  while (std::getline(file, line)) {
    std::istringstream fields(line);
    std::string field;
    for (std::size_t k = 0; std::getline(fields, field, ','); ++k) {
      if (k < keep.size() && keep[k]) kept += field + ",";
    }
    kept += "\n";
  }
  return kept;
}

}  // namespace ffr::test
