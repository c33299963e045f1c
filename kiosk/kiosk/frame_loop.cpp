#include "kiosk/kiosk/frame_loop.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/interaction/interaction.h"
#include "core/interaction/recording.h"
#include "kiosk/common/args.h"
#include "kiosk/kiosk/overlays.h"
#include "platform/present/presenter.h"

namespace urushi::kiosk {
namespace {

namespace fs = std::filesystem;

// The window, or headless frames when asked for or when there is no display (then headless_frames unless
// --frames says otherwise); `headless` tells which it became.
Result<std::unique_ptr<Presenter>> open_presenter(KioskOptions& o, const KioskSettings& k, glm::ivec2 size,
                                                  const StageWindow& window, bool& headless) {
  headless = o.headless;
  if (!headless) {
    auto opened = open_window_presenter({window.title, size, window.fullscreen && !o.windowed, true});
    if (opened) return std::move(*opened);
    std::fprintf(stderr, "urushi-kiosk: %s; writing %s frames to %s instead\n", opened.error().message.c_str(),
                 std::to_string(o.frames > 0 ? o.frames : k.headless_frames).c_str(), o.out.string().c_str());
    headless = true;
  }
  auto h = open_headless_presenter(o.out, size);
  if (!h) return h.error();
  if (o.frames == 0) o.frames = k.headless_frames;
  return std::move(*h);
}

// The recorded visitor to replay, or none.
Result<std::vector<InputEvent>> replayed_input(const KioskOptions& o) {
  if (o.replay.empty()) return std::vector<InputEvent>{};
  return read_recording(o.replay);
}

// The exhibit file's modification time, when there is a file and it can be read.
std::optional<fs::file_time_type> stamp_of(const fs::path& file) {
  std::error_code ec;
  if (file.empty()) return std::nullopt;
  const auto t = fs::last_write_time(file, ec);
  if (ec) return std::nullopt;
  return t;
}

}  // namespace

int run_frame_loop(KioskOptions o, const KioskSettings& k, const StageSource& source) {
  Result<std::unique_ptr<Stage>> loaded = source.load();
  if (!loaded && o.headless) return cli::fail(loaded.error());
  const StageWindow window = loaded ? (*loaded)->window() : source.broken;
  glm::ivec2 size = o.size.value_or(window.frame_size);
  bool headless = false;
  auto opened = open_presenter(o, k, size, window, headless);
  if (!opened) return cli::fail(opened.error());
  std::unique_ptr<Presenter> presenter = std::move(*opened);
  if (!loaded && headless && !source.card_without_display) return cli::fail(loaded.error());
  std::string load_error = loaded ? "" : loaded.error().message;
  if (!loaded) std::fprintf(stderr, "urushi-kiosk: %s\n", load_error.c_str());
  std::unique_ptr<Stage> stage = loaded ? std::move(*loaded) : nullptr;
  size = presenter->size();

  auto replayed = replayed_input(o);
  if (!replayed) return cli::fail(replayed.error());
  ReplaySource replay(*replayed, 0.0);
  std::vector<InputEvent> recorded;

  auto fresh_interaction = [&](double now) {
    InteractionSettings settings = stage ? stage->interaction_settings() : InteractionSettings{};
    settings.zoom_buttons = zoom_buttons(size, k.zoom_buttons);
    return std::make_unique<Interaction>(settings, now);
  };
  const auto start = std::chrono::steady_clock::now();
  auto clock = [&](int frame) {
    return headless ? frame / o.fps : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto interaction = fresh_interaction(0.0);
  std::optional<fs::file_time_type> stamp = stamp_of(o.exhibit);
  double last_check = 0, last_log = -1e9;
  bool overlay = o.overlay || window.frame_time_overlay;
  ImageRgba8 image;
  double frame_ms = 0;
  auto log = [&](double now, const std::string& line) {
    if (now - last_log <= k.log_interval_s) return;
    std::fprintf(stderr, "urushi-kiosk: %s\n", line.c_str());
    last_log = now;
  };

  for (int frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
    const auto frame_start = std::chrono::steady_clock::now();
    const double now = clock(frame);
    try {
      std::vector<InputEvent> events = presenter->poll(now);
      for (const InputEvent& e : replay.take_until(now)) events.push_back(e);
      if (!o.record.empty()) recorded.insert(recorded.end(), events.begin(), events.end());
      for (const InputEvent& e : events)
        if (e.kind == InputEvent::Kind::kResize) {
          size = presenter->size();
          interaction->set_zoom_buttons(zoom_buttons(size, k.zoom_buttons));
        }
      const InteractionFrame& state = interaction->update(now, events);
      if (state.quit_requested) break;
      if (state.overlay_toggled) overlay = !overlay;

      if (!o.exhibit.empty() && now - last_check >= k.reload_check_s) {
        last_check = now;
        const auto t = stamp_of(o.exhibit);
        if (t && (!stamp || *t != *stamp)) {
          stamp = t;
          auto reloaded = source.load();
          if (reloaded) {
            stage = std::move(*reloaded);
            load_error.clear();
            interaction = fresh_interaction(now);
            std::fprintf(stderr, "urushi-kiosk: %s: loaded\n", o.exhibit.string().c_str());
          } else if (reloaded.error().message != load_error) {
            load_error = reloaded.error().message;
            stage.reset();
            std::fprintf(stderr, "urushi-kiosk: %s\n", load_error.c_str());
          }
        }
      }

      if (stage) {
        const std::vector<ZoomButton> buttons = zoom_buttons(size, k.zoom_buttons);
        stage->draw(state.pose, size, {buttons, overlay, frame_ms}, image);
      } else {
        if (image.width() != size.x || image.height() != size.y) image = ImageRgba8(size.x, size.y);
        draw_error_card(image, load_error);
      }
      if (Status s = presenter->present(image); !s) log(now, s.error().message);
      if (!stage && !headless) std::this_thread::sleep_for(std::chrono::milliseconds(k.error_card_pause_ms));
    } catch (const std::exception& e) {  // a bad frame is logged and skipped; the kiosk carries on
      log(now, "frame " + std::to_string(frame) + ": " + e.what());
    }
    frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
  }
  if (!o.record.empty())
    if (Status s = write_recording(o.record, recorded); !s) return cli::fail(s.error());
  if (headless) std::fprintf(stderr, "urushi-kiosk: wrote %d frames to %s\n", o.frames, o.out.string().c_str());
  return 0;
}

}  // namespace urushi::kiosk
