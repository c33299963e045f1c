// Fuzz target: Wavefront OBJ text (core/geometry/obj.h), through the in-memory parser behind load_obj.
#include <cstddef>
#include <cstdint>

#include "core/geometry/obj.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  urushi::fuzz::check(urushi::parse_obj(urushi::fuzz::text_of(data, size), "fuzz.obj"));
  return 0;
}
