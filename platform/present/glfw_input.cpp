#include "platform/present/glfw_input.h"

#include <GLFW/glfw3.h>

namespace urushi::glfw_input {

Key key_from_glfw(int glfw_key) {
  switch (glfw_key) {
    case GLFW_KEY_LEFT:
      return Key::kLeft;
    case GLFW_KEY_RIGHT:
      return Key::kRight;
    case GLFW_KEY_UP:
      return Key::kUp;
    case GLFW_KEY_DOWN:
      return Key::kDown;
    // '+' is Shift+'=' on most layouts; GLFW reports the physical key, so '=' is zoom-in with or without Shift.
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      return Key::kPlus;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      return Key::kMinus;
    case GLFW_KEY_L:
      return Key::kLight;
    case GLFW_KEY_HOME:
      return Key::kHome;
    case GLFW_KEY_F:
      return Key::kOverlay;
    case GLFW_KEY_ESCAPE:
      return Key::kEscape;
    case GLFW_KEY_Q:
      return Key::kQ;
    default:
      return Key::kOther;
  }
}

unsigned modifiers_from_glfw(int glfw_mods) {
  unsigned modifiers = 0;
  if (glfw_mods & GLFW_MOD_SHIFT) modifiers |= kShift;
  if (glfw_mods & GLFW_MOD_CONTROL) modifiers |= kControl;
  if (glfw_mods & GLFW_MOD_ALT) modifiers |= kAlt;
  if (glfw_mods & GLFW_MOD_SUPER) modifiers |= kSuper;
  return modifiers;
}

}  // namespace urushi::glfw_input
