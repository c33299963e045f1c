// Fuzz target: OpenEXR files (core/image/exr.h), whose library throws: nothing may leave read_exr but a value.
#include <cstddef>
#include <cstdint>

#include "core/image/exr.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  urushi::fuzz::check(urushi::read_exr(urushi::fuzz::write_input("fuzz.exr", data, size)));
  return 0;
}
