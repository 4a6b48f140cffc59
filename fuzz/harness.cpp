// libFuzzer's entry point for one target of targets.h, chosen at build time
// (FLEXMBD_FUZZ_TARGET=model, modes, ...: fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flexmbd::fuzz::FLEXMBD_FUZZ_TARGET(data, size);
  return 0;
}
