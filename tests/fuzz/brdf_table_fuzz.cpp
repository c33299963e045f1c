// Fuzz target: specular-frame table files (core/brdf/table_file.h), text whose header sizes the grid.
#include <cstddef>
#include <cstdint>

#include "core/brdf/table_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)urushi::looks_like_table(urushi::fuzz::bytes_of(data, size));
  urushi::fuzz::check(urushi::read_table(urushi::fuzz::write_input("fuzz.table", data, size)));
  return 0;
}
