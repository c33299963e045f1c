// Fuzz target: recorded kiosk input, "urushi-input 1" (core/interaction/recording.h); a recording that parses
// must also survive a write and a parse back, as the kiosk's --record and --replay rely on.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/interaction/recording.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto events = urushi::parse_recording(urushi::fuzz::text_of(data, size), "fuzz.txt");
  urushi::fuzz::check(events);
  if (!events) return 0;
  const std::string text = urushi::format_recording(*events);
  auto again = urushi::parse_recording(text, "formatted");
  if (!again || again->size() != events->size()) __builtin_trap();
  return 0;
}
