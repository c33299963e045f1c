// The GLFW window presenter, opened for real on a private Xvfb with Mesa's software GL (LIBGL_ALWAYS_SOFTWARE=1,
// as on a kiosk without a GPU): a known frame comes back from GL's buffer (glReadPixels) and from the X server exactly
// (tolerance 0: a frame of the window's size is copied texel for pixel with GL_NEAREST, no arithmetic touches
// it), and equals the headless presenter's PNG of the same frame; a smaller frame is letterboxed; a resize, the
// window manager's close request, mouse, wheel and keys arrive as InputEvents stamped with the caller's clock;
// and with no display, or an unreachable one, opening fails with one line. Each test starts its own Xvfb (ctest
// runs each test in its own process) and skips when the binary is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <thread>
#include <vector>

#include "core/image/png.h"
#include "platform/present/presenter.h"
#include "platform/present/window_testing.h"
#include "tests/support/png_bomb.h"
#include "xvfb.h"

#if URUSHI_HAVE_GLFW
#include <GLFW/glfw3.h>

#include "platform/present/glfw_input.h"
#endif

namespace urushi {
namespace {

void expect_one_line(const Error& error) {
  EXPECT_FALSE(error.message.empty());
  EXPECT_EQ(error.message.find('\n'), std::string::npos) << error.message;
}

// Sets an environment variable for one scope, restoring the old value (or its absence) afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(NoDisplay, OpeningFailsWithOneLineNamingTheVariables) {
  ScopedEnv display("DISPLAY", nullptr), wayland("WAYLAND_DISPLAY", nullptr);
  const auto window = open_window_presenter({});
  ASSERT_FALSE(window.ok());
  expect_one_line(window.error());
#if URUSHI_HAVE_GLFW
  EXPECT_NE(window.error().message.find("DISPLAY"), std::string::npos) << window.error().message;
#else
  EXPECT_NE(window.error().message.find("without GLFW"), std::string::npos) << window.error().message;
#endif
}

TEST(NoDisplay, AnUnreachableDisplayFailsWithOneLine) {
  int number = 59999;  // a display nobody serves
  while (std::filesystem::exists("/tmp/.X11-unix/X" + std::to_string(number))) --number;
  const std::string name = ":" + std::to_string(number);
  ScopedEnv display("DISPLAY", name.c_str()), wayland("WAYLAND_DISPLAY", nullptr);
  const auto window = open_window_presenter({});
  ASSERT_FALSE(window.ok());
  expect_one_line(window.error());
#if URUSHI_HAVE_GLFW
  EXPECT_NE(window.error().message.find(name), std::string::npos) << window.error().message;
#endif
}

#if URUSHI_HAVE_GLFW

TEST(GlfwInput, KeysAndModifiersMapToTheKiosksNames) {
  using glfw_input::key_from_glfw;
  EXPECT_EQ(key_from_glfw(GLFW_KEY_LEFT), Key::kLeft);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_RIGHT), Key::kRight);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_UP), Key::kUp);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_DOWN), Key::kDown);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_EQUAL), Key::kPlus);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_KP_ADD), Key::kPlus);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_MINUS), Key::kMinus);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_KP_SUBTRACT), Key::kMinus);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_L), Key::kLight);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_HOME), Key::kHome);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_F), Key::kOverlay);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_ESCAPE), Key::kEscape);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_Q), Key::kQ);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_A), Key::kOther);
  EXPECT_EQ(key_from_glfw(GLFW_KEY_UNKNOWN), Key::kOther);
  EXPECT_EQ(glfw_input::modifiers_from_glfw(GLFW_MOD_SHIFT | GLFW_MOD_SUPER), kShift | kSuper);
  EXPECT_EQ(glfw_input::modifiers_from_glfw(GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_CAPS_LOCK), kControl | kAlt);
}

#endif

ImageRgba8 test_frame(int width, int height) {
  ImageRgba8 frame(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      frame.at(x, y) = {std::uint8_t(x * 3), std::uint8_t(y * 5), std::uint8_t((x * 7) ^ (y * 11)),
                        std::uint8_t(x + y)};  // alpha is data: the window must not blend with it
  return frame;
}

// The largest difference of R, G or B between two pictures of one size (-1 if the sizes differ).
int max_rgb_difference(const ImageRgba8& a, const ImageRgba8& b) {
  if (a.width() != b.width() || a.height() != b.height()) return -1;
  int worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Rgba8 p = a.pixels()[i], q = b.pixels()[i];
    worst = std::max({worst, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
  }
  return worst;
}

class Window : public ::testing::Test {
 protected:
  void SetUp() override {
#if !URUSHI_HAVE_GLFW
    GTEST_SKIP() << "urushi was built without GLFW: no window to test";
#endif
    const std::string binary = xvfb_testing::find_xvfb();
    if (binary.empty()) GTEST_SKIP() << "Xvfb is not installed (apt-get install xvfb): the window test is skipped";
    auto server = xvfb_testing::Xvfb::start(binary, 1024, 768);
    ASSERT_TRUE(server.ok()) << server.error().message;
    server_ = std::move(*server);
    display_.emplace("DISPLAY", server_->display().c_str());
    wayland_.emplace("WAYLAND_DISPLAY", nullptr);
    software_.emplace("LIBGL_ALWAYS_SOFTWARE", "1");
  }
  void TearDown() override {
    window_.reset();  // the window goes before its server
    server_.reset();
  }

  Presenter& open(glm::ivec2 size) {
    WindowOptions options;
    options.title = "urushi test";
    options.size = size;
    auto window = open_window_presenter(options);
    EXPECT_TRUE(window.ok()) << window.error().message;
    if (!window.ok()) throw std::runtime_error(window.error().message);
    window_ = std::move(*window);
    return *window_;
  }

  // Polls until `wanted` returns true for an event (at most 5 s); every event polled is appended to `seen`.
  bool poll_until(const std::function<bool(const InputEvent&)>& wanted, std::vector<InputEvent>& seen,
                  double now = 1.0) {
    for (int i = 0; i < 500; ++i) {
      bool found = false;
      for (const InputEvent& event : window_->poll(now)) {
        seen.push_back(event);
        found = found || wanted(event);
      }
      if (found) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  std::unique_ptr<xvfb_testing::Xvfb> server_;
  std::unique_ptr<Presenter> window_;
  std::optional<ScopedEnv> display_, wayland_, software_;
};

TEST_F(Window, ShowsTheFrameExactlyAsTheHeadlessPngHasIt) {
  Presenter& window = open({320, 200});
  ASSERT_EQ(window.size(), glm::ivec2(320, 200));  // no window manager: the size asked for
  const ImageRgba8 frame = test_frame(320, 200);
  ASSERT_TRUE(window_testing::capture_presents(window).ok());
  ASSERT_TRUE(window.present(frame).ok());
  window.poll(0);

  const auto drawn = window_testing::last_captured_present(window);
  ASSERT_TRUE(drawn.ok()) << drawn.error().message;
  EXPECT_EQ(max_rgb_difference(*drawn, frame), 0);
  const auto screenshot = window_testing::x11_screenshot(window);
  ASSERT_TRUE(screenshot.ok()) << screenshot.error().message;
  EXPECT_EQ(max_rgb_difference(*screenshot, frame), 0);

  const auto folder = std::filesystem::path(URUSHI_TEST_OUTPUT) / "platform" / "window_vs_headless";
  std::filesystem::remove_all(folder);
  auto headless = open_headless_presenter(folder, window.size());
  ASSERT_TRUE(headless.ok());
  ASSERT_TRUE((*headless)->present(frame).ok());
  const auto png = read_png(folder / "frame_000000.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(max_rgb_difference(*screenshot, *png), 0);
  if (HasFailure()) (void)write_png(folder / "screenshot.png", *screenshot);
}

TEST_F(Window, FullScreenTakesTheMonitorsMode) {
  WindowOptions options;
  options.fullscreen = true;
  options.size = {320, 200};  // ignored: the monitor's own mode wins
  auto window = open_window_presenter(options);
  ASSERT_TRUE(window.ok()) << window.error().message;
  window_ = std::move(*window);
  EXPECT_EQ(window_->size(), glm::ivec2(1024, 768));  // the Xvfb screen
  const ImageRgba8 frame = test_frame(1024, 768);
  ASSERT_TRUE(window_->present(frame).ok());
  const auto shown = window_testing::x11_screenshot(*window_);
  ASSERT_TRUE(shown.ok()) << shown.error().message;
  EXPECT_EQ(max_rgb_difference(*shown, frame), 0);
}

TEST_F(Window, ASmallerFrameIsLetterboxedKeepingItsAspect) {
  Presenter& window = open({320, 200});
  // 100x100 into 320x200: scaled by 2 to 200x200, centred, black bars of 60 pixels left and right.
  const Rgba8 colour{200, 100, 50, 7};
  ASSERT_TRUE(window.present(ImageRgba8(100, 100, colour)).ok());
  const auto shown = window_testing::x11_screenshot(window);
  ASSERT_TRUE(shown.ok()) << shown.error().message;
  int wrong_bar = 0, wrong_picture = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 320; ++x) {
      const Rgba8 p = shown->at(x, y);
      if (x < 60 || x >= 260)
        wrong_bar += p.r || p.g || p.b;
      else
        wrong_picture += p.r != colour.r || p.g != colour.g || p.b != colour.b;
    }
  EXPECT_EQ(wrong_bar, 0);
  EXPECT_EQ(wrong_picture, 0);
}

TEST_F(Window, AResizeIsReportedAndFollowed) {
  Presenter& window = open({320, 200});
  ASSERT_TRUE(window.present(test_frame(320, 200)).ok());
  ASSERT_TRUE(window_testing::request_window_size(window, {400, 300}).ok());
  std::vector<InputEvent> seen;
  const auto is_resize = [](const InputEvent& e) { return e.kind == InputEvent::Kind::kResize; };
  ASSERT_TRUE(poll_until(is_resize, seen, 42.5)) << "no kResize within 5 s";
  const InputEvent resize = *std::find_if(seen.begin(), seen.end(), is_resize);
  EXPECT_EQ(resize.x, 400);
  EXPECT_EQ(resize.y, 300);
  EXPECT_EQ(resize.time_s, 42.5);
  EXPECT_EQ(window.size(), glm::ivec2(400, 300));
  const ImageRgba8 frame = test_frame(400, 300);
  ASSERT_TRUE(window.present(frame).ok());
  const auto shown = window_testing::x11_screenshot(window);
  ASSERT_TRUE(shown.ok());
  EXPECT_EQ(max_rgb_difference(*shown, frame), 0);
}

TEST_F(Window, TheCloseButtonIsReportedAndTheWindowStays) {
  Presenter& window = open({160, 120});
  ASSERT_TRUE(window.present(test_frame(160, 120)).ok());
  ASSERT_TRUE(window_testing::send_close_request(window).ok());
  std::vector<InputEvent> seen;
  ASSERT_TRUE(poll_until([](const InputEvent& e) { return e.kind == InputEvent::Kind::kClose; }, seen))
      << "no kClose within 5 s";
  // The kiosk decides: the window is still there and still shows frames.
  ASSERT_TRUE(window.present(test_frame(160, 120)).ok());
  const auto shown = window_testing::x11_screenshot(window);
  ASSERT_TRUE(shown.ok());
  EXPECT_EQ(max_rgb_difference(*shown, test_frame(160, 120)), 0);
}

TEST_F(Window, MouseWheelAndKeysBecomeInputEvents) {
  Presenter& window = open({320, 200});
  ASSERT_TRUE(window.present(test_frame(320, 200)).ok());
  using K = InputEvent::Kind;
  std::vector<InputEvent> seen;
  const auto wait_for = [&](K kind) {
    return poll_until([kind](const InputEvent& e) { return e.kind == kind; }, seen, 7.0);
  };
  ASSERT_TRUE(window_testing::move_x11_pointer(window, 50, 60).ok());
  window.poll(7.0);  // (hover moves are not reported, but the position is kept for the press)
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  seen.clear();
  for (const InputEvent& e : window.poll(7.0)) seen.push_back(e);
  EXPECT_TRUE(seen.empty()) << "a hover move was reported";
  ASSERT_TRUE(window_testing::send_x11_button(window, true, 1).ok());
  ASSERT_TRUE(wait_for(K::kPointerDown));
  ASSERT_TRUE(window_testing::move_x11_pointer(window, 70, 80).ok());
  ASSERT_TRUE(wait_for(K::kPointerMove));
  ASSERT_TRUE(window_testing::send_x11_button(window, false, 1).ok());
  ASSERT_TRUE(wait_for(K::kPointerUp));
  ASSERT_TRUE(window_testing::send_x11_button(window, true, 4).ok());  // the wheel, away from the user
  ASSERT_TRUE(wait_for(K::kScroll));
  ASSERT_TRUE(window_testing::send_x11_key(window, true, 0xff51 /* XK_Left */, 1 /* ShiftMask */).ok());
  ASSERT_TRUE(wait_for(K::kKeyDown));
  ASSERT_TRUE(window_testing::send_x11_key(window, false, 0xff51, 1).ok());
  ASSERT_TRUE(wait_for(K::kKeyUp));
  ASSERT_TRUE(window_testing::send_x11_key(window, true, 'q', 4 /* ControlMask */).ok());
  ASSERT_TRUE(poll_until([](const InputEvent& e) { return e.key == Key::kQ; }, seen, 7.0));

  std::vector<InputEvent> events;
  for (const InputEvent& e : seen)
    if (e.kind != K::kPointerMove || events.empty() || events.back().kind != K::kPointerMove) events.push_back(e);
  ASSERT_EQ(events.size(), 7u);
  EXPECT_EQ(events[0].kind, K::kPointerDown);
  EXPECT_EQ(events[0].pointer, 0);
  EXPECT_EQ(events[0].x, 50);
  EXPECT_EQ(events[0].y, 60);
  EXPECT_EQ(events[1].kind, K::kPointerMove);
  EXPECT_EQ(events[1].x, 70);
  EXPECT_EQ(events[1].y, 80);
  EXPECT_EQ(events[2].kind, K::kPointerUp);
  EXPECT_EQ(events[3].kind, K::kScroll);
  EXPECT_GT(events[3].y, 0);  // zoom in
  EXPECT_EQ(events[4].kind, K::kKeyDown);
  EXPECT_EQ(events[4].key, Key::kLeft);
  EXPECT_EQ(events[4].modifiers, kShift);
  EXPECT_EQ(events[5].kind, K::kKeyUp);
  EXPECT_EQ(events[5].key, Key::kLeft);
  EXPECT_EQ(events[6].kind, K::kKeyDown);
  EXPECT_EQ(events[6].key, Key::kQ);
  EXPECT_EQ(events[6].modifiers, kControl);
  for (const InputEvent& e : events) EXPECT_EQ(e.time_s, 7.0);
}

namespace fs = std::filesystem;

std::string text_of(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

// urushi-kiosk started as a program on the test's X server, its stderr in a file; stopped with SIGTERM at the end.
class KioskProcess {
 public:
  KioskProcess(fs::path log, const std::vector<std::string>& args) : log_(std::move(log)) {
    // Through the shell, as URUSHI_KIOSK_BINARY may start with an emulator (tests/CMakeLists.txt); `exec` keeps
    // the pid the kiosk's, for the SIGTERM at the end.
    std::string command = std::string("exec ") + URUSHI_KIOSK_BINARY;
    for (const std::string& a : args) command += " '" + a + "'";
    pid_ = ::fork();
    if (pid_ == 0) {
      if (std::freopen(log_.c_str(), "w", stderr) == nullptr) ::_exit(126);
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~KioskProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  KioskProcess(const KioskProcess&) = delete;
  KioskProcess& operator=(const KioskProcess&) = delete;

  bool started() const { return pid_ > 0; }
  bool running() {
    int status = 0;
    return pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == 0;
  }
  std::string log() const { return text_of(log_); }
  // Whether the log shows `text` while the kiosk keeps running. Making a stage takes a second natively and 10 to
  // 40 times that under qemu beside another test (tools/arm64.sh), so the wait is bounded only to stay inside
  // ctest's 300 s TIMEOUT.
  bool shows(const std::string& text) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      if (log().find(text) != std::string::npos) return true;
      if (!running()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
};

// Waits past the file system's clock granularity, so that the next write gives the exhibit a new modification
// time and the kiosk reads it again.
void next_modification_time() {
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
}

// The kiosk in its window, given a broken nashiji exhibit: one line, the error card instead of an exit to the
// desktop, and the exhibit loaded once the file is fixed (issue 5's lock-down, for --nashiji too).
TEST_F(Window, KioskKeepsAnErrorCardUpForABrokenNashijiExhibitUntilItIsFixed) {
  const fs::path folder = fs::path(URUSHI_TEST_OUTPUT) / "platform" / "nashiji_error_card";
  fs::remove_all(folder);
  fs::create_directories(folder);
  fs::copy(fs::path(URUSHI_EXHIBITS) / "assets", folder / "assets", fs::copy_options::recursive);
  const std::string good = text_of(fs::path(URUSHI_EXHIBITS) / "nashiji_cup.json");
  std::string bad = good;
  const std::string key = "\"nashiji\": \"assets";
  ASSERT_NE(bad.find(key), std::string::npos);
  bad.replace(bad.find(key), key.size(), "\"nashiji_x\": \"assets");
  const fs::path exhibit = folder / "cup.json";
  write_text(exhibit, bad);

  KioskProcess kiosk(folder / "stderr.txt", {"--nashiji", exhibit.string(), "--windowed", "--size", "320x240"});
  ASSERT_TRUE(kiosk.started());
  EXPECT_TRUE(kiosk.shows("pieces[0].nashiji_x: unknown key 'nashiji_x'"));
  // A coat that once hung the reload (issue 20: 2.9e9 patches) is refused as quickly, and the kiosk runs on.
  std::string hang = good;
  const std::string coat = "\"nashiji\": \"assets/nashiji_coat.json\"";
  ASSERT_NE(hang.find(coat), std::string::npos);
  hang.replace(hang.find(coat), coat.size(),
               "\"nashiji\": {\"format\": \"urushi-nashiji 1\", \"panel\": {\"patch_side\": 2.5e-6}}");
  next_modification_time();
  write_text(exhibit, hang);
  EXPECT_TRUE(kiosk.shows("over the bound of 1e+07")) << kiosk.log();
  next_modification_time();
  write_text(exhibit, good);
  EXPECT_TRUE(kiosk.shows("cup.json: loaded"));
}

// Issue 20: every input that once crashed a program, written over the exhibit of a running kiosk, brings up the
// error card over the exhibit's last picture, dimmed; the kiosk keeps running and loads the file once it is good.
TEST_F(Window, KioskSurvivesHostileReloadsWithTheCardOverTheLastPicture) {
  const fs::path folder = fs::path(URUSHI_TEST_OUTPUT) / "platform" / "hostile_reloads";
  fs::remove_all(folder);
  fs::create_directories(folder);
  fs::copy(fs::path(URUSHI_EXHIBITS) / "assets", folder / "assets", fs::copy_options::recursive);
  const std::string good = text_of(fs::path(URUSHI_EXHIBITS) / "natsume.json");
  const std::string background = "\"background\": \"#101010\"";
  ASSERT_NE(good.find(background), std::string::npos);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  struct Hostile {
    std::string name, text, logged;
  };
  const std::vector<Hostile> hostile = {
      {"100,000 levels of [", with(background, "\"background\": " + std::string(100000, '[')),
       "nested deeper than 64 levels"},
      {"a number beyond double", with(background, "\"background\": 1e400"), "number overflow parsing '1e400'"},
      {"a key given twice", with(background, background + ", \"title\": \"again\""),
       "key \"title\" appears twice in one object"},
      {"a key with a line break and ESC", with(background, background + ", \"ti\\ntle\\u001b[31m\": 1"),
       "unknown key 'ti\\ntle\\x1b[31m'"},
      {"a PNG decompression bomb as the texture", with("assets/natsume_makie.png", "bomb.png"), "bomb.png"},
  };
  ASSERT_TRUE(testing::write_png_bomb(folder / "bomb.png", 16384, 14000));
  const fs::path exhibit = folder / "natsume.json";
  write_text(exhibit, good);
  KioskProcess kiosk(folder / "stderr.txt", {exhibit.string(), "--windowed", "--size", "320x240"});
  ASSERT_TRUE(kiosk.started());
  const glm::ivec2 size{320, 240};
  // The screen's top-left pixel: the exhibit's background once it shows, that pixel dimmed to 2/5 while the
  // card is up over it. Each screen is kept as a PNG to look at.
  int shots = 0;
  auto corner = [&]() -> Rgba8 {
    auto shot = window_testing::x11_root_screenshot(server_->display(), size);
    EXPECT_TRUE(shot.ok()) << (shot.ok() ? "" : shot.error().message);
    if (!shot.ok()) return Rgba8{0, 0, 0, 0};
    EXPECT_TRUE(write_png(folder / ("screen-" + std::to_string(shots++) + ".png"), *shot).ok());
    return shot->at(1, 1);
  };
  auto same = [](Rgba8 p, Rgba8 q) { return p.r == q.r && p.g == q.g && p.b == q.b; };
  // Whether the corner becomes `wanted` within the same bound as the log's (a frame may be slow under qemu).
  auto corner_becomes = [&](Rgba8 wanted) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (Rgba8 p = corner(); !same(p, wanted); p = corner()) {
      if (std::chrono::steady_clock::now() > deadline || !kiosk.running()) {
        ADD_FAILURE() << "the corner stayed " << int(p.r) << "," << int(p.g) << "," << int(p.b);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      --shots;  // only the last screen of a wait is kept
    }
    return true;
  };
  auto dimmed = [](Rgba8 p) {
    return Rgba8{std::uint8_t(p.r * 2 / 5), std::uint8_t(p.g * 2 / 5), std::uint8_t(p.b * 2 / 5), 255};
  };
  // The exhibit is up once the corner holds one colour that is not the bare screen's (black, or Xvfb's weave).
  Rgba8 shown = corner();
  const auto up_by = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (Rgba8 before{0, 0, 0, 255};
       !same(shown, before) || same(shown, Rgba8{0, 0, 0, 255}) || same(shown, Rgba8{255, 255, 255, 255});) {
    ASSERT_TRUE(kiosk.running()) << kiosk.log();
    ASSERT_LT(std::chrono::steady_clock::now(), up_by) << "the exhibit never showed";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    before = shown;
    shown = corner();
    --shots;
  }
  ASSERT_FALSE(same(shown, Rgba8{24, 16, 14, 255}));  // not the card's own colour
  ASSERT_FALSE(same(shown, dimmed(shown))) << "a background too dark to tell dimmed from not";
  for (const Hostile& h : hostile) {
    SCOPED_TRACE(h.name);
    next_modification_time();
    write_text(exhibit, h.text);
    EXPECT_TRUE(kiosk.shows(h.logged)) << kiosk.log();
    ASSERT_TRUE(kiosk.running()) << kiosk.log();
    EXPECT_TRUE(corner_becomes(dimmed(shown)));
  }
  const std::string log = kiosk.log();
  EXPECT_EQ(log.find('\x1b'), std::string::npos) << "a raw ESC reached the log";
  next_modification_time();
  write_text(exhibit, good);
  EXPECT_TRUE(kiosk.shows("natsume.json: loaded"));
  EXPECT_TRUE(corner_becomes(shown));
  EXPECT_TRUE(kiosk.running());
}

}  // namespace
}  // namespace urushi
