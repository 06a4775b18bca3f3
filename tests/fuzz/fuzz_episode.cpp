// The episode-record reader (`ffr render --episode FILE`).
#include "core/file_io.hpp"
#include "env/record.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = ffr::fuzz::input_file(data, size, ".json");
  return ffr::fuzz::refuse_or_accept([&] { ffr::episode_from_json(ffr::read_json(file), file); });
}
