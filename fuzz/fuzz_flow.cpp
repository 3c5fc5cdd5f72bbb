// libFuzzer entry point of the flow target (fuzz/flow.hpp).
#include "flow.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return talus::fuzz::run_flow(data, size);
}
