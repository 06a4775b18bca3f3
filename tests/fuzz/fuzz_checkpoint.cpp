// The checkpoint loader, as `ffr eval --policy`, `ffr rollout` and `ffr compare` use it:
// the file is opened, its metadata and settings read, and the networks loaded.
#include "fuzz_input.hpp"
#include "learn/policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = ffr::fuzz::input_file(data, size, ".pt");
  return ffr::fuzz::refuse_or_accept([&] { ffr::PolicyController policy(file, true, 0); });
}
