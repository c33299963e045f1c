// Fuzz target: nashiji coat files, "urushi-nashiji 1" JSON (core/nashiji/coat_file.h), with the whole
// validation behind it (flake sizes against their layers, the flake budget, density maps). The text is read as
// if it were a file in fixtures/nashiji/, so a motif or density map named there decodes.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/nashiji/coat_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = std::filesystem::path(URUSHI_FIXTURES) / "nashiji/fuzz.json";
  urushi::fuzz::check(urushi::parse_nashiji(urushi::fuzz::text_of(data, size), file));
  return 0;
}
