#pragma once
#include <string>
#include <vector>

namespace ffr {

/// The items one after another with `separator` between them: a list in a message.
inline std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string all;
  for (const std::string& item : items) all += (all.empty() ? "" : separator) + item;
  return all;
}

}  // namespace ffr
