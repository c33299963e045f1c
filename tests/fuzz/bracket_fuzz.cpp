// Fuzz target: bracket sidecars, "urushi-bracket 1" JSON (core/hdr/bracket.h). The sidecar is the input; the
// shots it may name are real fixture files beside it (the simulated camera's gold sample, a JPEG and an
// OpenEXR), so that mutations reach the checks across shots — sizes, depths, exposures — and not only the JSON.
#include <cstddef>
#include <cstdint>

#include "core/hdr/bracket.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool copied = [] {
    urushi::fuzz::copy_fixtures(
        {"makie/samples/gold/shot_0.png", "makie/samples/gold/shot_1.png", "makie/samples/gold/shot_2.png",
         "makie/samples/gold/shot_3.png", "makie/samples/gold/shot_4.png", "makie/samples/gold/shot_5.png",
         "makie/samples/gold/shot_6.png", "makie/samples/gold/shot_7.png", "makie/samples/gold/shot_8.png",
         "image/gradient.jpg", "image/gray.jpg", "image/radiance.exr", "image/checker.png"});
    return true;
  }();
  (void)copied;
  urushi::fuzz::check(urushi::read_bracket(urushi::fuzz::write_input("bracket.json", data, size)));
  return 0;
}
