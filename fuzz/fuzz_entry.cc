// libFuzzer entry point: compiled once per reader, HOLISTIC_FUZZ_READER naming the
// function of fuzz/targets.h it drives (fuzz/CMakeLists.txt).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  holistic::fuzz::HOLISTIC_FUZZ_READER(data, size);
  return 0;
}
