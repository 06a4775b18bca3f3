// The shape-file reader (`ffr shapes validate FILE`, `--task START:TARGET`).
#include "env/shape_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = ffr::fuzz::input_file(data, size, ".json");
  return ffr::fuzz::refuse_or_accept([&] { ffr::load_configuration(file); });
}
