// What a visitor does, as the kiosk sees it: platform-independent input events. The window presenter
// (platform/present) turns GLFW's mouse, touch, scroll and key callbacks into these; recordings store them; the
// attract/interaction state machine (core/interaction) turns them into a pose of the piece and of the light.
#pragma once

#include <cstdint>

namespace urushi {

// Keys the kiosk reacts to; everything else arrives as kOther with the platform's code in `code`.
enum class Key : std::uint8_t {
  kOther,
  kLeft,
  kRight,
  kUp,
  kDown,  // turn the piece
  kPlus,
  kMinus,    // zoom
  kLight,    // 'L': the next arrows move the light instead of the piece
  kHome,     // back to the home pose
  kOverlay,  // 'F': the frame-time overlay
  kEscape,
  kQ,  // with modifiers: part of the operator's quit chord
};

// Modifier bits of InputEvent::modifiers.
inline constexpr unsigned kShift = 1u, kControl = 2u, kAlt = 4u, kSuper = 8u;

struct InputEvent {
  enum class Kind : std::uint8_t {
    kPointerDown,  // a mouse button or a finger touches: x, y in window pixels, `pointer` which one
    kPointerMove,  // x, y of the pointer while down (hover moves are not reported)
    kPointerUp,
    kScroll,  // wheel: y > 0 zooms in (x is horizontal scroll)
    kKeyDown,
    kKeyUp,
    kResize,  // x, y = the new framebuffer size in pixels
    kClose,   // the window manager asks the window to close (the kiosk ignores it unless unlocked)
  };
  Kind kind = Kind::kPointerMove;
  double time_s = 0;   // seconds on the kiosk's clock
  float x = 0, y = 0;  // window pixels, y down; scroll offsets; or the new size
  int pointer = 0;     // 0 = primary button or first finger, 1 = secondary button or second finger, ...
  Key key = Key::kOther;
  int code = 0;  // the platform's key code, for Key::kOther
  unsigned modifiers = 0;
};

}  // namespace urushi
