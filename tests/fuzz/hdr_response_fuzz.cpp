// Fuzz target: camera response files, "urushi-response 1" (core/hdr/response.h).
#include <cstddef>
#include <cstdint>

#include "core/hdr/response.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  urushi::fuzz::check(urushi::read_response(urushi::fuzz::write_input("fuzz.response", data, size)));
  return 0;
}
