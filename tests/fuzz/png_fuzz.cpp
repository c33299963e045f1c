// Fuzz target: PNG files (core/image/png.h) at both depths, and the header-only size read of exhibit textures
// (core/exhibit/image_header.h), which must agree with the decoder on what is a PNG.
#include <cstddef>
#include <cstdint>

#include "core/exhibit/image_header.h"
#include "core/image/png.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = urushi::fuzz::write_input("fuzz.png", data, size);
  urushi::fuzz::check(urushi::read_image_size(path));
  urushi::fuzz::check(urushi::read_png(path));
  urushi::fuzz::check(urushi::read_png16(path));
  return 0;
}
