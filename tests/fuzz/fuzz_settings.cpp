// The settings reader: a `--config` file and `--set section.key=value` overrides, resolved
// as `ffr train` resolves them (environment and learner). The input's first line holds the
// overrides, separated by spaces; the rest is the file.
#include <sstream>
#include <vector>

#include "fuzz_input.hpp"
#include "learn/learn_settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t line_end = std::min(text.find('\n'), text.size());
  std::vector<std::string> overrides;
  std::istringstream words{std::string(text.substr(0, line_end))};
  for (std::string word; words >> word;) overrides.push_back(word);
  const std::size_t body = std::min(line_end + 1, size);
  const std::string file = ffr::fuzz::input_file(data + body, size - body, ".json");
  return ffr::fuzz::refuse_or_accept([&] { ffr::load_run_settings(file, overrides); });
}
