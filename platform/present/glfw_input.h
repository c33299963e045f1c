// GLFW's key codes and modifier bits, as the kiosk's platform-independent input (core/interaction/input.h).
// Pure functions of integers, so tests check the mapping without a window.
#pragma once

#include "core/interaction/input.h"

namespace urushi::glfw_input {

// A GLFW_KEY_* code as a kiosk Key; keys the kiosk does not name are Key::kOther (the caller keeps the code).
Key key_from_glfw(int glfw_key);

// GLFW_MOD_* bits as kShift | kControl | kAlt | kSuper (Caps Lock and Num Lock are dropped).
unsigned modifiers_from_glfw(int glfw_mods);

}  // namespace urushi::glfw_input
