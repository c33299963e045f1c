#include "kiosk/kiosk/frame_loop.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/quote.h"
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

// The loop's state between frames: the stage (none while the file is broken), the interaction, the file's
// stamp, the recorded input and what the log has said.
class FrameLoop {
 public:
  FrameLoop(const KioskOptions& o, const KioskSettings& k, const StageSource& source, Presenter& presenter,
            bool headless, std::unique_ptr<Stage> stage, std::string load_error, bool overlay)
      : o_(o),
        k_(k),
        source_(source),
        presenter_(presenter),
        headless_(headless),
        stage_(std::move(stage)),
        load_error_(std::move(load_error)),
        overlay_(overlay),
        size_(presenter.size()),
        stamp_(stamp_of(o.exhibit)) {}

  // Frames until the operator's chord, the window's end or --frames; then the recording, if asked for.
  Status run(const std::vector<InputEvent>& replayed) {
    ReplaySource replay(replayed, 0.0);
    interaction_ = fresh_interaction(0.0);
    const auto start = std::chrono::steady_clock::now();
    double frame_ms = 0;
    for (int frame = 0; o_.frames == 0 || frame < o_.frames; ++frame) {
      const auto frame_start = std::chrono::steady_clock::now();
      const double now = headless_ ? frame / o_.fps : std::chrono::duration<double>(frame_start - start).count();
      try {
        std::vector<InputEvent> events = presenter_.poll(now);
        for (const InputEvent& e : replay.take_until(now)) events.push_back(e);
        if (!o_.record.empty()) recorded_.insert(recorded_.end(), events.begin(), events.end());
        for (const InputEvent& e : events)
          if (e.kind == InputEvent::Kind::kResize) {
            size_ = presenter_.size();
            interaction_->set_zoom_buttons(zoom_buttons(size_, k_.zoom_buttons));
          }
        const InteractionFrame& state = interaction_->update(now, events);
        if (state.quit_requested) break;
        if (state.overlay_toggled) overlay_ = !overlay_;
        // A copy: `state` lives in the interaction, which a reload replaces; a new exhibit starts at its home.
        Pose pose = state.pose;
        if (watch_file(now)) pose = interaction_->pose();
        if (Status shown = show(pose, frame_ms); !shown) {
          // Headless, the frames on disk are the whole output: the first that does not get there (a full disk,
          // a folder gone read-only) ends the run with its name, instead of a count of frames never written.
          if (headless_) return shown;
          log(now, shown.error().message);
        }
        if (stage_ && !headless_)
          if (const std::string line = stage_->adapt(now); !line.empty())
            std::fprintf(stderr, "urushi-kiosk: %s\n", line.c_str());
        if (!stage_ && !headless_) std::this_thread::sleep_for(std::chrono::milliseconds(k_.error_card_pause_ms));
      } catch (const std::exception& e) {  // a bad frame is logged and skipped; the kiosk carries on
        log(now, "frame " + std::to_string(frame) + ": " + e.what());
      }
      frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
    }
    if (!o_.record.empty()) return write_recording(o_.record, recorded_);
    return {};
  }

  // The frames the presenter took: headless, those that reached the disk.
  int frames_presented() const { return presented_; }

 private:
  std::unique_ptr<Interaction> fresh_interaction(double now) const {
    InteractionSettings settings = stage_ ? stage_->interaction_settings() : InteractionSettings{};
    settings.zoom_buttons = zoom_buttons(size_, k_.zoom_buttons);
    return std::make_unique<Interaction>(settings, now);
  }

  // A changed exhibit file is read again (at most once per reload_check_s); a broken one keeps the error card
  // up, and each new problem is logged once. Whether a stage was loaded, with a fresh interaction.
  bool watch_file(double now) {
    if (o_.exhibit.empty() || now - last_check_ < k_.reload_check_s) return false;
    last_check_ = now;
    const auto t = stamp_of(o_.exhibit);
    if (!t || (stamp_ && *t == *stamp_)) return false;
    stamp_ = t;
    auto reloaded = source_.load();
    if (reloaded) {
      stage_ = std::move(*reloaded);
      load_error_.clear();
      behind_card_ = ImageRgba8();
      interaction_ = fresh_interaction(now);
      std::fprintf(stderr, "urushi-kiosk: %s: loaded\n", o_.exhibit.string().c_str());
      return true;
    }
    if (reloaded.error().message != load_error_) {
      if (stage_) behind_card_ = image_;  // the exhibit's last picture, kept behind the card
      load_error_ = reloaded.error().message;
      stage_.reset();
      std::fprintf(stderr, "urushi-kiosk: %s\n", printable_message(load_error_).c_str());
    }
    return false;
  }

  // The stage's frame, or the error card (over the exhibit's last picture when there is one of this size),
  // presented.
  Status show(const Pose& pose, double frame_ms) {
    if (stage_) {
      const std::vector<ZoomButton> buttons = zoom_buttons(size_, k_.zoom_buttons);
      stage_->draw(pose, size_, {buttons, overlay_, frame_ms}, image_);
    } else {
      const bool over_exhibit = behind_card_.width() == size_.x && behind_card_.height() == size_.y;
      if (over_exhibit)
        image_ = behind_card_;
      else if (image_.width() != size_.x || image_.height() != size_.y)
        image_ = ImageRgba8(size_.x, size_.y);
      draw_error_card(image_, load_error_, over_exhibit);
    }
    if (Status s = presenter_.present(image_); !s) return s;
    ++presented_;
    return {};
  }

  void log(double now, const std::string& line) {
    if (now - last_log_ <= k_.log_interval_s) return;
    std::fprintf(stderr, "urushi-kiosk: %s\n", printable_message(line).c_str());
    last_log_ = now;
  }

  const KioskOptions& o_;
  const KioskSettings& k_;
  const StageSource& source_;
  Presenter& presenter_;
  const bool headless_;
  std::unique_ptr<Stage> stage_;
  std::string load_error_;
  bool overlay_;
  glm::ivec2 size_;
  std::optional<fs::file_time_type> stamp_;
  std::unique_ptr<Interaction> interaction_;
  std::vector<InputEvent> recorded_;
  ImageRgba8 image_;
  ImageRgba8 behind_card_;
  double last_check_ = 0, last_log_ = -1e9;
  int presented_ = 0;
};

}  // namespace

int run_frame_loop(KioskOptions o, const KioskSettings& k, const StageSource& source) {
  Result<std::unique_ptr<Stage>> loaded = source.load();
  if (!loaded && o.headless) return cli::fail(loaded.error());
  // The other files first, so that a bad one leaves no output folder behind. The recording is written after
  // the last frame: a destination it could never replace is said before the first.
  auto replayed = replayed_input(o);
  if (!replayed) return cli::fail(replayed.error());
  if (!o.record.empty())
    if (Result<fs::path> at = output_destination(o.record); !at) return cli::fail(at.error());
  const StageWindow window = loaded ? (*loaded)->window() : source.broken;
  bool headless = false;
  auto opened = open_presenter(o, k, o.size.value_or(window.frame_size), window, headless);
  if (!opened) return cli::fail(opened.error());
  std::unique_ptr<Presenter> presenter = std::move(*opened);
  if (!loaded && headless && !source.card_without_display) return cli::fail(loaded.error());
  std::string load_error = loaded ? "" : loaded.error().message;
  if (!loaded) std::fprintf(stderr, "urushi-kiosk: %s\n", printable_message(load_error).c_str());

  FrameLoop loop(o, k, source, *presenter, headless, loaded ? std::move(*loaded) : nullptr, load_error,
                 o.overlay || window.frame_time_overlay);
  if (Status s = loop.run(*replayed); !s) return cli::fail(s.error());
  if (headless)
    std::fprintf(stderr, "urushi-kiosk: wrote %d frames to %s\n", loop.frames_presented(), o.out.string().c_str());
  return 0;
}

}  // namespace urushi::kiosk
