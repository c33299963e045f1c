// The window presenter: the CPU framebuffer shown through GLFW and the oldest OpenGL there is. urushi renders
// every pixel itself; GL only carries the finished frame to the screen, so this file asks for nothing beyond
// GL 1.1 (one texture, glTexSubImage2D, one quad), which every driver has — Mesa's software GL on a kiosk
// without a GPU included (LIBGL_ALWAYS_SOFTWARE=1). A frame of another size than the window is scaled to fit,
// keeping its aspect ratio (black bars, letterbox); a frame of the window's size is copied pixel for pixel.
//
// Input: GLFW's callbacks queue events while poll() runs glfwPollEvents, and poll() stamps them with the caller's
// clock. GLFW 3.3 has no touch API: a touch screen reaches us as the mouse most kiosk panels emulate (one
// finger = the primary button), and pinch is not available (the kiosk has zoom buttons and the wheel for that).
// Key repeats are not reported: a held key is the time between its kKeyDown and kKeyUp.
//
// GLFW is process-global and must be used from the main thread: the presenters share one glfwInit, counted.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "platform/present/glfw_input.h"
#include "platform/present/presenter.h"
#include "platform/present/window_testing.h"

#if URUSHI_HAVE_X11
#include <X11/Xlib.h>
#include <X11/Xutil.h>
// Xlib's `#define Status int` would hide urushi::Status in the rest of this file.
#undef Status
// From glfw3native.h, declared here because that header also pulls in Xrandr's headers, which we do not need.
extern "C" Display* glfwGetX11Display(void);
extern "C" Window glfwGetX11Window(GLFWwindow* window);
#endif

namespace urushi {
namespace {

std::string g_glfw_error;  // GLFW's last complaint, for our one-line errors
int g_open_windows = 0;

void remember_glfw_error(int, const char* description) {
  g_glfw_error = description ? description : "unknown";
}

std::string display_name() {
  const char* display = std::getenv("DISPLAY");
  if (display && *display) return std::string("DISPLAY=") + display;
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return std::string("WAYLAND_DISPLAY=") + (wayland ? wayland : "");
}

bool has_display() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(name);
    if (value && *value) return true;
  }
  return false;
}

int next_power_of_two(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

class GlfwPresenter final : public Presenter {
 public:
  explicit GlfwPresenter(GLFWwindow* window) : window_(window) {
    glfwSetWindowUserPointer(window_, this);
    glfwGetFramebufferSize(window_, &size_.x, &size_.y);
    size_ = glm::max(size_, glm::ivec2(1));
    glfwGetCursorPos(window_, &cursor_.x, &cursor_.y);

    // Non-power-of-two textures are core from GL 2.0; older drivers get a power-of-two texture used in part.
    int major = 1, minor = 0;
    if (const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION)))
      std::sscanf(version, "%d.%d", &major, &minor);
    npot_ = major >= 2;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_);

    glfwSetFramebufferSizeCallback(
        window_, [](GLFWwindow* w, int width, int height) { self(w).on_framebuffer_size(width, height); });
    glfwSetWindowCloseCallback(window_, [](GLFWwindow* w) {
      glfwSetWindowShouldClose(w, GLFW_FALSE);  // the kiosk decides (it ignores the request unless unlocked)
      self(w).push({.kind = InputEvent::Kind::kClose});
    });
    glfwSetMouseButtonCallback(
        window_, [](GLFWwindow* w, int button, int action, int mods) { self(w).on_button(button, action, mods); });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { self(w).on_cursor(x, y); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double x, double y) {
      self(w).push({.kind = InputEvent::Kind::kScroll, .x = float(x), .y = float(y)});
    });
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
      self(w).on_key(key, scancode, action, mods);
    });
    glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int focused) {
      if (!focused) self(w).release_all_buttons();
    });
  }

  ~GlfwPresenter() override {
    glfwMakeContextCurrent(window_);
    if (texture_) glDeleteTextures(1, &texture_);
    glfwDestroyWindow(window_);
    if (--g_open_windows == 0) glfwTerminate();
  }

  GlfwPresenter(const GlfwPresenter&) = delete;
  GlfwPresenter& operator=(const GlfwPresenter&) = delete;

  glm::ivec2 size() const override { return size_; }

  Status present(const ImageRgba8& frame) override {
    if (frame.empty()) return Error{"window: an empty frame cannot be shown"};
    glfwMakeContextCurrent(window_);
    if (Status ready = ensure_texture(frame.width(), frame.height()); !ready) return ready;
    while (glGetError() != GL_NO_ERROR) {
    }

    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);  // Rgba8 rows are whole 4-byte pixels
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, frame.width(), frame.height(), GL_RGBA, GL_UNSIGNED_BYTE, frame.data());

    // Letterbox: the largest rectangle of the frame's aspect that fits, centred on whole pixels so that a frame
    // of the window's size lands exactly on the window's pixels.
    const double scale = std::min(double(size_.x) / frame.width(), double(size_.y) / frame.height());
    const int width = std::max(1L, std::lround(frame.width() * scale));
    const int height = std::max(1L, std::lround(frame.height() * scale));
    const int left = (size_.x - width) / 2, top = (size_.y - height) / 2;
    const bool one_to_one = width == frame.width() && height == frame.height();
    const GLint filter = one_to_one ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);

    glViewport(0, 0, size_.x, size_.y);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, size_.x, size_.y, 0, -1, 1);  // window pixels, y down: image row 0 at the top
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    const float u = float(frame.width()) / texture_size_.x, v = float(frame.height()) / texture_size_.y;
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0), glVertex2i(left, top);
    glTexCoord2f(u, 0), glVertex2i(left + width, top);
    glTexCoord2f(u, v), glVertex2i(left + width, top + height);
    glTexCoord2f(0, v), glVertex2i(left, top + height);
    glEnd();
    glDisable(GL_TEXTURE_2D);

    if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
      char message[64];
      std::snprintf(message, sizeof message, "window: OpenGL error 0x%04x while showing a frame", error);
      return Error{message};
    }
    if (capture_) {
      captured_ = ImageRgba8(size_.x, size_.y);
      glReadBuffer(GL_BACK);
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      glReadPixels(0, 0, size_.x, size_.y, GL_RGBA, GL_UNSIGNED_BYTE, captured_.data());
      captured_ = captured_.flipped_vertically();  // GL's row 0 is the bottom
    }
    glfwSwapBuffers(window_);
    return {};
  }

  std::vector<InputEvent> poll(double now) override {
    glfwPollEvents();
    std::vector<InputEvent> events;
    events.swap(pending_);
    for (InputEvent& event : events) event.time_s = now;
    return events;
  }

  GLFWwindow* window() const { return window_; }
  void capture() { capture_ = true; }
  const ImageRgba8& captured() const { return captured_; }

 private:
  static GlfwPresenter& self(GLFWwindow* window) {
    return *static_cast<GlfwPresenter*>(glfwGetWindowUserPointer(window));
  }

  void push(InputEvent event) { pending_.push_back(event); }

  Status ensure_texture(int width, int height) {
    if (width > max_texture_ || height > max_texture_)
      return Error{"window: the frame is " + std::to_string(width) + "x" + std::to_string(height) +
                   ", larger than this OpenGL's largest texture (" + std::to_string(max_texture_) + ")"};
    const glm::ivec2 needed =
        npot_ ? glm::ivec2(width, height) : glm::ivec2(next_power_of_two(width), next_power_of_two(height));
    if (texture_ && needed == texture_size_) return {};
    if (!texture_) glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, needed.x, needed.y, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    texture_size_ = needed;
    return {};
  }

  // GLFW reports the cursor in screen coordinates; frames and kResize are in framebuffer pixels, which differ
  // on high-density screens.
  glm::vec2 to_pixels(glm::dvec2 cursor) const {
    int window_width = 1, window_height = 1;
    glfwGetWindowSize(window_, &window_width, &window_height);
    return {float(cursor.x * size_.x / std::max(1, window_width)),
            float(cursor.y * size_.y / std::max(1, window_height))};
  }

  void on_framebuffer_size(int width, int height) {
    if (width <= 0 || height <= 0) return;  // minimised: keep the last real size
    size_ = {width, height};
    push({.kind = InputEvent::Kind::kResize, .x = float(width), .y = float(height)});
  }

  void on_button(int button, int action, int mods) {
    if (button < 0 || button >= 32) return;
    const unsigned bit = 1u << button;
    const glm::vec2 at = to_pixels(cursor_);
    InputEvent event{.x = at.x, .y = at.y, .pointer = button, .modifiers = glfw_input::modifiers_from_glfw(mods)};
    if (action == GLFW_PRESS) {
      if (buttons_down_ & bit) return;
      buttons_down_ |= bit;
      event.kind = InputEvent::Kind::kPointerDown;
    } else {
      if (!(buttons_down_ & bit)) return;
      buttons_down_ &= ~bit;
      event.kind = InputEvent::Kind::kPointerUp;
    }
    push(event);
  }

  // Kept for every move, so a press is placed where the pointer is without asking the server; reported only
  // while a button is down (one move per held button, as each finger of a touch would be).
  void on_cursor(double x, double y) {
    cursor_ = {x, y};
    if (!buttons_down_) return;
    const glm::vec2 at = to_pixels(cursor_);
    for (int button = 0; button < 32; ++button)
      if (buttons_down_ & (1u << button))
        push({.kind = InputEvent::Kind::kPointerMove, .x = at.x, .y = at.y, .pointer = button});
  }

  // A window that loses focus in the middle of a drag never hears the release: end the drag instead of leaving
  // the piece stuck to a finger that has gone.
  void release_all_buttons() {
    const glm::vec2 at = to_pixels(cursor_);
    for (int button = 0; button < 32; ++button)
      if (buttons_down_ & (1u << button))
        push({.kind = InputEvent::Kind::kPointerUp, .x = at.x, .y = at.y, .pointer = button});
    buttons_down_ = 0;
  }

  void on_key(int key, int scancode, int action, int mods) {
    if (action == GLFW_REPEAT) return;
    push({.kind = action == GLFW_PRESS ? InputEvent::Kind::kKeyDown : InputEvent::Kind::kKeyUp,
          .key = glfw_input::key_from_glfw(key),
          .code = key == GLFW_KEY_UNKNOWN ? scancode : key,
          .modifiers = glfw_input::modifiers_from_glfw(mods)});
  }

  GLFWwindow* window_;
  glm::ivec2 size_{1, 1};
  glm::dvec2 cursor_{0, 0};
  unsigned buttons_down_ = 0;
  std::vector<InputEvent> pending_;
  GLuint texture_ = 0;
  glm::ivec2 texture_size_{0, 0};
  bool npot_ = true;
  GLint max_texture_ = 0;
  bool capture_ = false;  // tests only (window_testing.h)
  ImageRgba8 captured_;
};

GlfwPresenter* as_window(Presenter& presenter) {
  return dynamic_cast<GlfwPresenter*>(&presenter);
}

Error not_a_window() {
  return Error{"window testing: this presenter is not a GLFW window"};
}

}  // namespace

Result<std::unique_ptr<Presenter>> open_window_presenter(const WindowOptions& options) {
  if (!has_display()) return Error{"window: no display (DISPLAY and WAYLAND_DISPLAY are unset); use headless output"};
  glfwSetErrorCallback(remember_glfw_error);
  g_glfw_error.clear();
  if (g_open_windows == 0 && !glfwInit())
    return Error{"window: cannot connect to the display (" + display_name() + "): " + g_glfw_error};

  GLFWmonitor* monitor = nullptr;
  glm::ivec2 size = options.size;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  if (options.fullscreen) {
    // The monitor's own mode: no mode switch, the panel keeps its native resolution.
    monitor = glfwGetPrimaryMonitor();
    const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
    if (mode) {
      glfwWindowHint(GLFW_RED_BITS, mode->redBits);
      glfwWindowHint(GLFW_GREEN_BITS, mode->greenBits);
      glfwWindowHint(GLFW_BLUE_BITS, mode->blueBits);
      glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
      size = {mode->width, mode->height};
    } else {
      monitor = nullptr;  // no monitor reported (some virtual displays): a window of the asked size instead
    }
  }
  if (size.x < 1 || size.y < 1) {
    if (g_open_windows == 0) glfwTerminate();
    return Error{"window: the window size " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                 " is not positive"};
  }
  GLFWwindow* window = glfwCreateWindow(size.x, size.y, options.title.c_str(), monitor, nullptr);
  if (!window) {
    if (g_open_windows == 0) glfwTerminate();
    return Error{"window: cannot open a " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                 " OpenGL window on " + display_name() + ": " + g_glfw_error};
  }
  ++g_open_windows;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);  // vsync: no tearing while the piece turns
  if (options.hide_cursor) glfwSetInputMode(window, GLFW_CURSOR, GLFW_CURSOR_HIDDEN);
  return std::unique_ptr<Presenter>(std::make_unique<GlfwPresenter>(window));
}

namespace window_testing {

Status capture_presents(Presenter& presenter) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  window->capture();
  return {};
}

Result<ImageRgba8> last_captured_present(Presenter& presenter) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  if (window->captured().empty()) return Error{"window testing: nothing captured yet"};
  return window->captured();
}

Status request_window_size(Presenter& presenter, glm::ivec2 size) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  glfwSetWindowSize(window->window(), size.x, size.y);
  return {};
}

#if URUSHI_HAVE_X11

namespace {

// An XGetImage of `drawable`'s top-left `width` × `height` pixels as RGBA8, whatever the visual's channel masks.
Result<ImageRgba8> x11_pixels(Display* display, Drawable drawable, int width, int height) {
  XImage* image = XGetImage(display, drawable, 0, 0, width, height, AllPlanes, ZPixmap);
  if (!image) return Error{"window testing: XGetImage failed"};
  auto channel = [](unsigned long pixel, unsigned long mask) {
    if (!mask) return std::uint8_t(0);
    int shift = 0;
    while (!((mask >> shift) & 1)) ++shift;
    const unsigned long top = mask >> shift;
    return std::uint8_t(((pixel & mask) >> shift) * 255 / top);
  };
  ImageRgba8 pixels(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const unsigned long pixel = XGetPixel(image, x, y);
      pixels.at(x, y) = {channel(pixel, image->red_mask), channel(pixel, image->green_mask),
                         channel(pixel, image->blue_mask), 255};
    }
  XDestroyImage(image);
  return pixels;
}

}  // namespace

Result<ImageRgba8> x11_screenshot(Presenter& presenter) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  glfwMakeContextCurrent(window->window());
  glFinish();
  Display* display = glfwGetX11Display();
  const Window handle = glfwGetX11Window(window->window());
  XSync(display, False);
  XWindowAttributes attributes;
  if (!XGetWindowAttributes(display, handle, &attributes)) return Error{"window testing: XGetWindowAttributes failed"};
  return x11_pixels(display, handle, attributes.width, attributes.height);
}

Result<ImageRgba8> x11_root_screenshot(const std::string& display_name, glm::ivec2 size) {
  Display* display = XOpenDisplay(display_name.c_str());
  if (!display) return Error{"window testing: cannot open display " + display_name};
  Result<ImageRgba8> pixels = x11_pixels(display, DefaultRootWindow(display), size.x, size.y);
  XCloseDisplay(display);
  return pixels;
}

Status send_close_request(Presenter& presenter) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  Display* display = glfwGetX11Display();
  XEvent event{};
  event.xclient.type = ClientMessage;
  event.xclient.window = glfwGetX11Window(window->window());
  event.xclient.message_type = XInternAtom(display, "WM_PROTOCOLS", False);
  event.xclient.format = 32;
  event.xclient.data.l[0] = long(XInternAtom(display, "WM_DELETE_WINDOW", False));
  event.xclient.data.l[1] = CurrentTime;
  if (!XSendEvent(display, event.xclient.window, False, NoEventMask, &event))
    return Error{"window testing: XSendEvent of WM_DELETE_WINDOW failed"};
  XFlush(display);
  return {};
}

Status move_x11_pointer(Presenter& presenter, int x, int y) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  Display* display = glfwGetX11Display();
  XWarpPointer(display, 0, glfwGetX11Window(window->window()), 0, 0, 0, 0, x, y);
  XFlush(display);
  return {};
}

Status send_x11_button(Presenter& presenter, bool press, unsigned button) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  Display* display = glfwGetX11Display();
  XEvent event{};
  event.xbutton.type = press ? ButtonPress : ButtonRelease;
  event.xbutton.display = display;
  event.xbutton.window = glfwGetX11Window(window->window());
  event.xbutton.root = DefaultRootWindow(display);
  event.xbutton.time = CurrentTime;
  event.xbutton.button = button;
  event.xbutton.same_screen = True;
  const long mask = press ? ButtonPressMask : ButtonReleaseMask;
  if (!XSendEvent(display, event.xbutton.window, True, mask, &event))
    return Error{"window testing: XSendEvent of a button failed"};
  XFlush(display);
  return {};
}

Status send_x11_key(Presenter& presenter, bool press, unsigned long keysym, unsigned state) {
  GlfwPresenter* window = as_window(presenter);
  if (!window) return not_a_window();
  Display* display = glfwGetX11Display();
  XEvent event{};
  event.xkey.type = press ? KeyPress : KeyRelease;
  event.xkey.display = display;
  event.xkey.window = glfwGetX11Window(window->window());
  event.xkey.root = DefaultRootWindow(display);
  event.xkey.time = CurrentTime;
  event.xkey.state = state;
  event.xkey.keycode = XKeysymToKeycode(display, KeySym(keysym));
  event.xkey.same_screen = True;
  if (!event.xkey.keycode) return Error{"window testing: the X keymap has no key for this keysym"};
  const long mask = press ? KeyPressMask : KeyReleaseMask;
  if (!XSendEvent(display, event.xkey.window, True, mask, &event))
    return Error{"window testing: XSendEvent of a key failed"};
  XFlush(display);
  return {};
}

#else

Error no_x11() {
  return Error{"window testing: built without Xlib (libx11-dev)"};
}
Result<ImageRgba8> x11_screenshot(Presenter&) {
  return no_x11();
}
Result<ImageRgba8> x11_root_screenshot(const std::string&, glm::ivec2) {
  return no_x11();
}
Status send_close_request(Presenter&) {
  return no_x11();
}
Status move_x11_pointer(Presenter&, int, int) {
  return no_x11();
}
Status send_x11_button(Presenter&, bool, unsigned) {
  return no_x11();
}
Status send_x11_key(Presenter&, bool, unsigned long, unsigned) {
  return no_x11();
}

#endif

}  // namespace window_testing
}  // namespace urushi
