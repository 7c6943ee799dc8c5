// SPDX-License-Identifier: MIT
// libFuzzer target over the scene reader and the World's input validation (see
// scene_fuzz_body.h). Built by tests/fuzz/run.sh with clang -fsanitize=fuzzer,address,undefined.
#include <cstddef>
#include <cstdint>

#include "scene_fuzz_body.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz_scene_input(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
