// Fuzz target: exhibit files, "urushi-exhibit 1" JSON (core/exhibit/parse.h). The text is read as if it were a
// file in fixtures/exhibit/good/, so the seeds' relative paths reach real meshes and textures whose headers
// parse_exhibit checks against the texture budget.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/exhibit/parse.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = std::filesystem::path(URUSHI_FIXTURES) / "exhibit/good/fuzz.json";
  urushi::fuzz::check(urushi::parse_exhibit(urushi::fuzz::text_of(data, size), file));
  return 0;
}
