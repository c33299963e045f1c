// Writes fixtures/interaction/visitor.txt (described in the README there): one visitor's session, using every
// gesture the kiosk knows, with pauses long enough for the spin to resume once. Not a test; built on request:
//   cmake --build <build> --target make_interaction_fixtures
//   <build>/tests/interaction/make_interaction_fixtures fixtures/interaction
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/interaction/recording.h"

namespace {

using namespace urushi;
using K = InputEvent::Kind;

struct Session {
  std::vector<InputEvent> events;

  void pointer(K kind, double t, int id, float x, float y) {
    InputEvent e;
    e.kind = kind;
    e.time_s = t;
    e.pointer = id;
    e.x = x;
    e.y = y;
    events.push_back(e);
  }
  void key(K kind, double t, Key k, unsigned modifiers = 0) {
    InputEvent e;
    e.kind = kind;
    e.time_s = t;
    e.key = k;
    e.modifiers = modifiers;
    events.push_back(e);
  }
  void tap_key(double t, Key k, double held) {
    key(K::kKeyDown, t, k);
    key(K::kKeyUp, t + held, k);
  }
  void scroll(double t, float notches) {
    InputEvent e;
    e.kind = K::kScroll;
    e.time_s = t;
    e.y = notches;
    events.push_back(e);
  }
  // A drag of pointer `id` from (x, y) by (dx, dy) over `duration`, reported at 120 Hz.
  void drag(double t, int id, float x, float y, float dx, float dy, double duration) {
    pointer(K::kPointerDown, t, id, x, y);
    const int steps = static_cast<int>(duration * 120);
    for (int i = 1; i <= steps; ++i)
      pointer(K::kPointerMove, t + i / 120.0, id, x + dx * i / steps, y + dy * i / steps);
    pointer(K::kPointerUp, t + duration + 0.01, id, x + dx, y + dy);
  }
  // Two fingers: each end moves by its own offset over `duration`.
  void two_fingers(double t, float x0, float y0, float x1, float y1, float dx0, float dy0, float dx1, float dy1,
                   double duration) {
    pointer(K::kPointerDown, t, 0, x0, y0);
    pointer(K::kPointerDown, t + 0.03, 1, x1, y1);
    const int steps = static_cast<int>(duration * 60);
    for (int i = 1; i <= steps; ++i) {
      const double at = t + 0.03 + i / 60.0;
      pointer(K::kPointerMove, at, 0, x0 + dx0 * i / steps, y0 + dy0 * i / steps);
      pointer(K::kPointerMove, at + 0.002, 1, x1 + dx1 * i / steps, y1 + dy1 * i / steps);
    }
    const double end = t + 0.05 + duration;
    pointer(K::kPointerUp, end, 1, x1 + dx1, y1 + dy1);
    pointer(K::kPointerUp, end + 0.02, 0, x0 + dx0, y0 + dy0);
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_interaction_fixtures <fixtures/interaction>\n");
    return 2;
  }
  Session s;
  InputEvent resize;
  resize.kind = K::kResize;
  resize.x = 1280;
  resize.y = 720;
  s.events.push_back(resize);
  s.drag(0.5, 0, 640, 360, 300, 200, 1.5);  // rotate (yaw +75°, pitch +50° → limit)
  s.scroll(2.2, 1);                         // wheel in, in, in, out
  s.scroll(2.3, 1);
  s.scroll(2.4, 1);
  s.scroll(2.7, -1);
  s.two_fingers(3.0, 540, 400, 740, 400, -100, 0, 100, 0, 1.0);  // pinch apart (closer)
  s.pointer(K::kPointerDown, 5.0, 0, 1220, 560);                 // tap zoom-out
  s.pointer(K::kPointerUp, 5.1, 0, 1220, 560);
  s.pointer(K::kPointerDown, 5.5, 0, 1220, 640);  // hold zoom-in for 1.5 s
  s.pointer(K::kPointerUp, 7.0, 0, 1220, 640);
  s.drag(8.0, 1, 600, 300, 200, -120, 1.0);  // secondary drag: the light
  s.tap_key(10.0, Key::kLight, 0.05);        // L, then arrows move the light
  s.tap_key(10.1, Key::kRight, 0.9);
  s.tap_key(11.2, Key::kEscape, 0.05);  // back to the piece
  s.tap_key(11.5, Key::kLeft, 0.5);
  s.tap_key(12.2, Key::kPlus, 0.6);
  s.tap_key(12.9, Key::kDown, 0.3);
  // 5 s without input: the spin resumes at 16.2; the visitor comes back at 18.
  s.drag(18.0, 0, 400, 400, -150, -40, 0.8);
  s.tap_key(20.0, Key::kHome, 0.1);                              // glide home, stays interactive
  s.two_fingers(24.0, 500, 300, 700, 300, 80, 60, 80, 60, 0.8);  // two-finger drag: the light
  s.scroll(25.5, -2);
  s.tap_key(25.8, Key::kLight, 0.05);  // L left on: the idle reset must clear it
  InputEvent close;
  close.kind = K::kClose;
  close.time_s = 26.0;
  s.events.push_back(close);

  const std::filesystem::path out = std::filesystem::path(argv[1]) / "visitor.txt";
  if (Status status = write_recording(out, s.events); !status) {
    std::fprintf(stderr, "%s\n", status.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s (%zu events)\n", out.c_str(), s.events.size());
  return 0;
}
