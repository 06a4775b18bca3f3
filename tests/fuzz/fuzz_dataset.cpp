// The HDF5 demonstration reader (`ffr train --warm-start FILE`).
#include "analysis/dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = ffr::fuzz::input_file(data, size, ".h5");
  return ffr::fuzz::refuse_or_accept([&] { ffr::read_dataset(file); });
}
