// Recorded input: the kiosk can write what visitors did and replay it, so tests (and bug reports) drive the
// state machine with a fake clock and exactly the same events.
//
// The format is text, one event a line, so a recording can be read, diffed and written by hand:
//
// clang-format off
//   urushi-input 1                    the first line that is not blank or a comment: format and version
//   # a comment                       blank lines and lines starting with # are ignored
//   <time_s> down <pointer> <x> <y>   kPointerDown: pointer 0..9, window pixels (y down)
//   <time_s> move <pointer> <x> <y>   kPointerMove
//   <time_s> up <pointer> <x> <y>     kPointerUp
//   <time_s> scroll <x> <y>           kScroll: y > 0 zooms in
//   <time_s> key_down <key> <mods>    kKeyDown and kKeyUp: key is left right up down plus minus light home
//   <time_s> key_up <key> <mods>      overlay escape q, or other:<code>; mods is "-" or shift, control, alt,
//                                     super joined by "+" (e.g. control+alt+shift)
//   <time_s> resize <width> <height>  kResize
//   <time_s> close                    kClose
// clang-format on
//
// Fields are separated by spaces or tabs. Times are seconds on any clock, never decreasing; numbers are
// written as the shortest decimal that reads back to the same float/double, so a round trip is exact.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/interaction/input.h"

namespace urushi {

// One event as a line of the format (without the newline), for a kiosk that appends as it goes.
std::string format_event(const InputEvent& event);
// The whole recording: header and one line per event.
std::string format_recording(std::span<const InputEvent> events);
Status write_recording(const std::filesystem::path& path, std::span<const InputEvent> events);  // atomic

// Errors are one line: "<name>:<line>: <problem>" (or "<name>: <problem>" for the file as a whole).
Result<std::vector<InputEvent>> parse_recording(std::string_view text, const std::string& name);
Result<std::vector<InputEvent>> read_recording(const std::filesystem::path& path);

// Hands a recording's events out by time: take_until(now) gives those due at or before `now` (shifted by
// `time_offset_s` onto the caller's clock), each exactly once, in order.
class ReplaySource {
 public:
  explicit ReplaySource(std::vector<InputEvent> events, double time_offset_s = 0);

  std::span<const InputEvent> take_until(double now_s);
  bool finished() const { return next_ == events_.size(); }
  // The last event's time on the caller's clock (the offset itself for an empty recording).
  double end_time_s() const;
  // Starts again, with the times shifted by a new offset.
  void restart(double time_offset_s);

 private:
  std::vector<InputEvent> recorded_;
  std::vector<InputEvent> events_;  // recorded_ shifted by the offset
  double offset_ = 0;
  std::size_t next_ = 0;
};

}  // namespace urushi
