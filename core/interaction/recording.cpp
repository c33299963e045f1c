#include "core/interaction/recording.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <span>
#include <system_error>

#include "core/base/atomic_file.h"
#include "core/base/line_reader.h"
#include "core/base/quote.h"
#include "core/base/read_file.h"

namespace urushi {

namespace {

constexpr std::string_view kHeader = "urushi-input";
constexpr int kVersion = 1;
constexpr int kMaxPointer = 9;  // Gestures tracks ten pointers

struct KeyName {
  Key key;
  std::string_view name;
};
constexpr std::array<KeyName, 11> kKeyNames = {{{Key::kLeft, "left"},
                                                {Key::kRight, "right"},
                                                {Key::kUp, "up"},
                                                {Key::kDown, "down"},
                                                {Key::kPlus, "plus"},
                                                {Key::kMinus, "minus"},
                                                {Key::kLight, "light"},
                                                {Key::kHome, "home"},
                                                {Key::kOverlay, "overlay"},
                                                {Key::kEscape, "escape"},
                                                {Key::kQ, "q"}}};

struct ModifierName {
  unsigned bit;
  std::string_view name;
};
constexpr std::array<ModifierName, 4> kModifierNames = {
    {{kShift, "shift"}, {kControl, "control"}, {kAlt, "alt"}, {kSuper, "super"}}};

struct KindName {
  InputEvent::Kind kind;
  std::string_view name;
};
constexpr std::array<KindName, 8> kKindNames = {{{InputEvent::Kind::kPointerDown, "down"},
                                                 {InputEvent::Kind::kPointerMove, "move"},
                                                 {InputEvent::Kind::kPointerUp, "up"},
                                                 {InputEvent::Kind::kScroll, "scroll"},
                                                 {InputEvent::Kind::kKeyDown, "key_down"},
                                                 {InputEvent::Kind::kKeyUp, "key_up"},
                                                 {InputEvent::Kind::kResize, "resize"},
                                                 {InputEvent::Kind::kClose, "close"}}};

// Shortest round-trip decimal (C++17 to_chars): reading it back gives the same bits.
template <class T>
void append_number(std::string& out, T value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

template <class T>
bool parse_number(std::string_view field, T& value) {
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && end == field.data() + field.size();
}

}  // namespace

std::string format_event(const InputEvent& e) {
  std::string line;
  append_number(line, e.time_s);
  line += ' ';
  for (const KindName& k : kKindNames)
    if (k.kind == e.kind) line += k.name;
  switch (e.kind) {
    case InputEvent::Kind::kPointerDown:
    case InputEvent::Kind::kPointerMove:
    case InputEvent::Kind::kPointerUp:
      line += ' ';
      append_number(line, e.pointer);
      [[fallthrough]];
    case InputEvent::Kind::kScroll:
    case InputEvent::Kind::kResize:
      line += ' ';
      append_number(line, e.x);
      line += ' ';
      append_number(line, e.y);
      break;
    case InputEvent::Kind::kKeyDown:
    case InputEvent::Kind::kKeyUp: {
      line += ' ';
      bool named = false;
      for (const KeyName& k : kKeyNames)
        if (k.key == e.key) {
          line += k.name;
          named = true;
        }
      if (!named) {
        line += "other:";
        append_number(line, e.code);
      }
      line += ' ';
      const std::size_t start = line.size();
      for (const ModifierName& m : kModifierNames)
        if (e.modifiers & m.bit) {
          if (line.size() > start) line += '+';
          line += m.name;
        }
      if (line.size() == start) line += '-';
      break;
    }
    case InputEvent::Kind::kClose:
      break;
  }
  return line;
}

std::string format_recording(std::span<const InputEvent> events) {
  std::string text = std::string(kHeader) + " " + std::to_string(kVersion) + "\n";
  for (const InputEvent& e : events) text += format_event(e) + "\n";
  return text;
}

Status write_recording(const std::filesystem::path& path, std::span<const InputEvent> events) {
  const std::string text = format_recording(events);
  return write_file_atomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

Result<std::vector<InputEvent>> parse_recording(std::string_view text, const std::string& name) {
  std::vector<InputEvent> events;
  bool header_seen = false;
  double previous_time = -INFINITY;
  LineReader reader(text, name);
  const auto fail = [&](const std::string& problem) { return reader.error(problem); };
  for (std::string_view line; reader.next(line);) {
    const std::vector<std::string_view> f = split_words(line);
    if (f.empty() || f[0].front() == '#') continue;

    if (!header_seen) {
      int version = 0;
      if (f.size() != 2 || f[0] != kHeader || !parse_number(f[1], version))
        return fail("not an urushi input recording (the first line must be \"urushi-input 1\")");
      if (version != kVersion)
        return fail("recording format version " + std::string(f[1]) + " is not supported (this urushi reads 1)");
      header_seen = true;
      continue;
    }

    InputEvent e;
    if (!parse_number(f[0], e.time_s) || !std::isfinite(e.time_s))
      return fail("bad time " + quote_input(f[0]) + " (seconds, a finite number)");
    if (e.time_s < previous_time)
      return fail("time " + std::string(f[0]) + " goes back (events must be in time order)");
    previous_time = e.time_s;
    if (f.size() < 2) return fail("missing event kind after the time");
    const KindName* kind = nullptr;
    for (const KindName& k : kKindNames)
      if (k.name == f[1]) kind = &k;
    if (!kind) return fail("unknown event kind " + quote_input(f[1]));
    e.kind = kind->kind;

    const auto expect = [&](std::size_t n, const char* fields) -> Status {
      if (f.size() != n + 2)
        return fail(std::string(f.size() < n + 2 ? "too few" : "too many") + " fields for " + std::string(f[1]) +
                    " (expected: time " + std::string(f[1]) + (n ? " " : "") + fields + ")");
      return {};
    };
    const auto coordinate = [&](std::string_view field, float& value, const char* what) -> Status {
      if (!parse_number(field, value) || !std::isfinite(value))
        return fail(std::string("bad ") + what + " " + quote_input(field) + " (a finite number)");
      return {};
    };
    Status status;
    switch (e.kind) {
      case InputEvent::Kind::kPointerDown:
      case InputEvent::Kind::kPointerMove:
      case InputEvent::Kind::kPointerUp:
        if (!(status = expect(3, "pointer x y"))) return status.error();
        if (!parse_number(f[2], e.pointer) || e.pointer < 0 || e.pointer > kMaxPointer)
          return fail("bad pointer " + quote_input(f[2]) + " (an integer 0.." + std::to_string(kMaxPointer) + ")");
        if (!(status = coordinate(f[3], e.x, "x"))) return status.error();
        if (!(status = coordinate(f[4], e.y, "y"))) return status.error();
        break;
      case InputEvent::Kind::kScroll:
        if (!(status = expect(2, "x y"))) return status.error();
        if (!(status = coordinate(f[2], e.x, "scroll x"))) return status.error();
        if (!(status = coordinate(f[3], e.y, "scroll y"))) return status.error();
        break;
      case InputEvent::Kind::kResize:
        if (!(status = expect(2, "width height"))) return status.error();
        if (!(status = coordinate(f[2], e.x, "width"))) return status.error();
        if (!(status = coordinate(f[3], e.y, "height"))) return status.error();
        if (e.x < 0 || e.y < 0) return fail("negative window size");
        break;
      case InputEvent::Kind::kKeyDown:
      case InputEvent::Kind::kKeyUp: {
        if (!(status = expect(2, "key modifiers"))) return status.error();
        const std::string_view key = f[2];
        bool found = false;
        for (const KeyName& k : kKeyNames)
          if (k.name == key) {
            e.key = k.key;
            found = true;
          }
        if (!found) {
          constexpr std::string_view kOtherPrefix = "other:";
          if (key.substr(0, kOtherPrefix.size()) != kOtherPrefix ||
              !parse_number(key.substr(kOtherPrefix.size()), e.code))
            return fail("unknown key " + quote_input(key) +
                        " (left right up down plus minus light home overlay escape q, or other:<code>)");
          e.key = Key::kOther;
        }
        if (f[3] != "-") {
          std::string_view mods = f[3];
          while (true) {
            const std::size_t plus = mods.find('+');
            const std::string_view m = mods.substr(0, plus);
            bool known = false;
            for (const ModifierName& n : kModifierNames)
              if (n.name == m) {
                e.modifiers |= n.bit;
                known = true;
              }
            if (!known)
              return fail("unknown modifier " + quote_input(m) + " (\"-\" or shift, control, alt, super joined by +)");
            if (plus == std::string_view::npos) break;
            mods.remove_prefix(plus + 1);
          }
        }
        break;
      }
      case InputEvent::Kind::kClose:
        if (!(status = expect(0, ""))) return status.error();
        break;
    }
    events.push_back(e);
  }
  if (!header_seen) return error_at(name, "empty: not an urushi input recording (no \"urushi-input 1\" line)");
  return events;
}

Result<std::vector<InputEvent>> read_recording(const std::filesystem::path& path) {
  Result<std::vector<std::byte>> bytes = read_file(path);
  if (!bytes) return bytes.error();
  const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  if (text.find('\0') != std::string_view::npos) return error_at(path.string(), "binary data, not a text recording");
  return parse_recording(text, path.string());
}

ReplaySource::ReplaySource(std::vector<InputEvent> events, double time_offset_s) : recorded_(std::move(events)) {
  restart(time_offset_s);
}

void ReplaySource::restart(double time_offset_s) {
  offset_ = time_offset_s;
  events_ = recorded_;
  for (InputEvent& e : events_) e.time_s += offset_;
  next_ = 0;
}

double ReplaySource::end_time_s() const {
  return events_.empty() ? offset_ : events_.back().time_s;
}

std::span<const InputEvent> ReplaySource::take_until(double now_s) {
  const std::size_t first = next_;
  while (next_ < events_.size() && events_[next_].time_s <= now_s) ++next_;
  return std::span(events_).subspan(first, next_ - first);
}

}  // namespace urushi
