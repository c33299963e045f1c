// Fuzz target: MERL .binary BRDF files (core/brdf/merl.h). A whole MERL file is 35 MB, so the seeds are its
// header with a short or a wrong-sized body; what the target probes is the header and size checks before the
// table is allocated.
#include <cstddef>
#include <cstdint>

#include "core/brdf/merl.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)urushi::looks_like_merl(urushi::fuzz::bytes_of(data, size));
  urushi::fuzz::check(urushi::read_merl(urushi::fuzz::write_input("fuzz.binary", data, size).string()));
  return 0;
}
