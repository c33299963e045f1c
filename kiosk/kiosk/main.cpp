// `urushi-kiosk`: the program a museum installs (issue 5). It shows an exhibit — a lacquer piece that turns by
// itself until a visitor touches it, whose gold shifts colour as the piece or the light moves — in a window
// without a GPU, or writes the frames as PNGs (headless: tests, previews, videos). It never exits on a bad frame
// or a bad exhibit file: it logs one line, shows an error card, and loads the file again once it has changed.
// Only the operator's key chord (set in the exhibit) ends it, or the frame count of a headless run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/parse.h"
#include "core/image/text.h"
#include "core/interaction/interaction.h"
#include "core/interaction/recording.h"
#include "core/nashiji/exhibit_nashiji.h"
#include "core/render/exhibit_scene.h"
#include "kiosk/common/args.h"
#include "kiosk/kiosk/nashiji_stage.h"
#include "platform/present/presenter.h"

namespace urushi::kiosk {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: urushi-kiosk [EXHIBIT.json] [options]\n"
    "\n"
    "Shows an exhibit (the built-in one without a file: a makie box and cup on a tray) full screen, turning by\n"
    "itself until touched. docs/kiosk.md describes the gestures, the attract mode and the operator's key chord.\n"
    "\n"
    "  --windowed            a window of the exhibit's frame size instead of full screen\n"
    "  --headless            no window: write each frame as DIR/frame_NNNNNN.png (also the fallback when there\n"
    "                        is no display)\n"
    "  --out DIR             where headless frames go (default out/kiosk)\n"
    "  --frames N            stop after N frames (headless default 300; a window runs until the operator quits)\n"
    "  --fps F               the headless clock: each frame is 1/F s later (default 30)\n"
    "  --size WxH            frame size (default: the exhibit's)\n"
    "  --overlay             show the frame-time overlay from the start (the F key toggles it)\n"
    "  --record FILE         write the visitor's input to FILE (urushi-input 1) when the kiosk stops\n"
    "  --replay FILE         feed a recorded input file to the kiosk, on its own clock\n"
    "  --benchmark           no output: time N frames (--frames, default 300) with the lights still and N with a\n"
    "                        light moving every frame, and print the medians\n"
    "  --soak N              no output: N frames on a fast clock (10 frames a second of kiosk time) with the\n"
    "                        --replay input looped, and the resident memory at the start and the end\n"
    "  --nashiji             show the built-in nashiji lid instead (ray traced, its flakes explicit): a fast pass\n"
    "                        while it moves, refined when it stands still; with an exhibit file, its pieces\n"
    "                        that carry a nashiji coat (the others are not drawn)\n"
    "  --stereo side-by-side with --nashiji: the two eyes side by side, each squeezed to half the width, for 3D\n"
    "                        displays\n"
    "  --threads N           rendering threads, 0 = one per core (default 0)\n";

struct Options {
  fs::path exhibit;
  bool windowed = false, headless = false, overlay = false, benchmark = false, nashiji = false, stereo = false;
  int soak = 0;
  fs::path out = "out/kiosk";
  int frames = 0;
  double fps = 30;
  std::optional<glm::ivec2> size;
  fs::path record, replay;
  int threads = 0;
};

Result<Options> read_options(const std::vector<std::string>& argv) {
  std::vector<std::string> rest;
  Options o;
  for (const std::string& a : argv) {
    if (!a.starts_with("--") && o.exhibit.empty() && (rest.empty() || !rest.back().starts_with("--") ||
                                                      rest.back() == "--windowed" || rest.back() == "--headless" ||
                                                      rest.back() == "--overlay" || rest.back() == "--benchmark" ||
                                                      rest.back() == "--nashiji")) {
      o.exhibit = a;
      continue;
    }
    rest.push_back(a);
  }
  auto args = cli::Args::parse("urushi-kiosk", rest,
                               {"out", "frames", "fps", "size", "record", "replay", "threads", "soak", "stereo"},
                               {"windowed", "headless", "overlay", "benchmark", "nashiji"});
  if (!args) return args.error();
  o.windowed = args->flag("windowed");
  o.headless = args->flag("headless");
  o.overlay = args->flag("overlay");
  o.benchmark = args->flag("benchmark");
  o.nashiji = args->flag("nashiji");
  if (auto stereo = args->text("stereo")) {
    if (*stereo != "side-by-side") return args->error("stereo", "expects side-by-side, got '" + *stereo + "'");
    if (!o.nashiji) return args->error("stereo", "needs --nashiji (the makie exhibit is drawn for one eye)");
    o.stereo = true;
  }
  if (auto out = args->text("out")) o.out = *out;
  auto frames = args->integer("frames", 0, 0, 100000000);
  if (!frames) return frames.error();
  o.frames = *frames;
  auto fps = args->number("fps", 30.0f, 1.0f, 1000.0f);
  if (!fps) return fps.error();
  o.fps = *fps;
  if (args->text("size")) {
    auto size = args->size("size", {1280, 720}, 7680);
    if (!size) return size.error();
    o.size = *size;
  }
  if (auto r = args->text("record")) o.record = *r;
  if (auto r = args->text("replay")) o.replay = *r;
  auto soak = args->integer("soak", 0, 0, 100000000);
  if (!soak) return soak.error();
  o.soak = *soak;
  auto threads = args->integer("threads", 0, 0, 256);
  if (!threads) return threads.error();
  o.threads = *threads;
  return o;
}

Result<std::unique_ptr<ExhibitScene>> load_scene(const fs::path& file, ThreadPool& pool) {
  Result<Exhibit> exhibit = file.empty() ? Result<Exhibit>(builtin_exhibit()) : read_exhibit(file);
  if (!exhibit) return exhibit.error();
  auto loaded = load_exhibit(*exhibit);
  if (!loaded) return loaded.error();
  return ExhibitScene::make(std::move(*loaded), pool);
}

// The card shown instead of the exhibit while its file is broken: what is wrong, and that it will be read again.
void draw_error_card(ImageRgba8& frame, const std::string& message) {
  fill_rect(frame, 0, 0, frame.width(), frame.height(), Rgba8{24, 16, 14, 255});
  const int scale = std::max(1, frame.width() / 640);
  const int margin = 24 * scale, width = frame.width() - 2 * margin;
  int y = margin;
  draw_text(frame, margin, y, "This exhibit cannot be shown", Rgba8{235, 200, 120, 255}, 2 * scale);
  y += text_height(2 * scale) + 12 * scale;
  // Wrap the message at the card's width.
  const int per_line = std::max(8, width / text_width("M", scale));
  for (std::size_t at = 0; at < message.size(); at += static_cast<std::size_t>(per_line)) {
    draw_text(frame, margin, y, message.substr(at, static_cast<std::size_t>(per_line)), Rgba8{230, 230, 230, 255},
              scale);
    y += text_height(scale) + 4 * scale;
  }
  y += 12 * scale;
  draw_text(frame, margin, y, "The kiosk reads the file again as soon as it changes.", Rgba8{160, 160, 160, 255},
            scale);
}

std::vector<ZoomButton> zoom_buttons(glm::ivec2 size) {
  const float side = static_cast<float>(std::max(24, size.y / 12)), gap = side / 3;
  const float x = static_cast<float>(size.x) - side - gap, y = static_cast<float>(size.y) / 2;
  return {{x, y - side - gap / 2, side, side, true}, {x, y + gap / 2, side, side, false}};
}

void draw_overlays(ImageRgba8& frame, const Exhibit& e, const std::vector<ZoomButton>& buttons, bool frame_times,
                   const RenderTimes& times, double frame_ms) {
  const int scale = std::max(1, frame.height() / 360), title_scale = std::max(1, frame.height() / 180);
  const Rgba8 ink{225, 220, 210, 255}, dim{150, 145, 135, 255};
  for (const ZoomButton& b : buttons) {
    const double r = b.width / 2, cx = b.x + r, cy = b.y + r;
    fill_circle(frame, cx, cy, r, Rgba8{60, 56, 50, 255});
    draw_line(frame, cx - r / 2, cy, cx + r / 2, cy, ink, 2.0 * scale);
    if (b.zoom_in) draw_line(frame, cx, cy - r / 2, cx, cy + r / 2, ink, 2.0 * scale);
  }
  int y = frame.height() - 12 * scale;
  std::vector<std::string> lines;
  for (std::size_t at = 0; at <= e.caption.size();) {
    const std::size_t end = std::min(e.caption.find('\n', at), e.caption.size());
    if (end > at) lines.push_back(e.caption.substr(at, end - at));
    at = end + 1;
  }
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    y -= text_height(scale) + 3 * scale;
    draw_text(frame, 12 * scale, y, *it, dim, scale);
  }
  if (!e.title.empty()) {
    y -= text_height(title_scale) + 6 * scale;
    draw_text(frame, 12 * scale, y, e.title, ink, title_scale);
  }
  if (frame_times) {
    char line[160];
    std::snprintf(line, sizeof line, "%.1f ms  (sphere maps %.1f, raster %.1f, tone %.1f)", frame_ms,
                  times.sphere_maps_ms, times.raster_ms, times.tone_ms);
    fill_rect(frame, 0, 0, text_width(line, scale) + 16 * scale, text_height(scale) + 12 * scale,
              Rgba8{0, 0, 0, 255});
    draw_text(frame, 8 * scale, 6 * scale, line, Rgba8{120, 255, 140, 255}, scale);
  }
}

// Resident memory in MB (Linux: /proc/self/statm's second field, in pages).
double resident_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  long pages = 0, resident = 0;
  const int read = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return read == 2 ? static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0) : 0.0;
}

// --soak: the kiosk's loop without a presenter, for a long run's memory and errors: the recorded visitor (or no
// input) replayed again and again, so the state machine cycles attract → interactive → spin → return.
int soak(const Options& o, ExhibitScene& scene, ThreadPool& pool, std::vector<InputEvent> visitor) {
  const glm::ivec2 size = o.size.value_or(glm::ivec2(320, 180));
  constexpr double kStep = 0.1;  // kiosk seconds per frame: a 90 s idle timeout is 900 frames
  InteractionSettings settings = scene.interaction_settings();
  settings.zoom_buttons = zoom_buttons(size);
  Interaction interaction(settings, 0.0);
  ExhibitRenderer renderer(pool, 256, scene.coat());
  const RenderLook look = scene.look();
  ReplaySource replay(visitor, 0.0);
  ImageRgba8 image;
  double start_mb = 0;
  int cycles = 0, errors = 0;
  for (int frame = 0; frame < o.soak; ++frame) {
    const double now = frame * kStep;
    if (replay.finished() && interaction.state() == InteractionState::kAttract) replay.restart(now + 5.0);
    const InteractionFrame& state = interaction.update(now, replay.take_until(now));
    for (const StateChange& c : state.changes) cycles += c.to == InteractionState::kAttract;
    try {
      const SceneView v = scene.view(state.pose, size.x, size.y);
      renderer.render(scene.pieces(state.pose), scene.lights(state.pose, v), v.view, v.projection, look, size.x,
                      size.y, image);
    } catch (const std::exception& e) {
      ++errors;
      std::fprintf(stderr, "urushi-kiosk: soak frame %d: %s\n", frame, e.what());
    }
    if (frame == 100) start_mb = resident_mb();  // after the first frames have allocated what they keep
  }
  std::printf("soak: %d frames of %dx%d, %d returns to attract, %d errors, resident memory %.1f MB after 100 "
              "frames, %.1f MB at the end\n",
              o.soak, size.x, size.y, cycles, errors, start_mb, resident_mb());
  return errors == 0 ? 0 : 1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// --benchmark: the sustained frame time of the exhibit, with the lights still (the turntable turns the piece,
// the sphere maps keep) and with the light gesture moving the lights every frame (maps remade every frame).
int benchmark(const Options& o, ExhibitScene& scene, ThreadPool& pool) {
  const glm::ivec2 size = o.size.value_or(scene.exhibit().kiosk.frame_size);
  const int frames = o.frames > 0 ? o.frames : 300;
  ExhibitRenderer renderer(pool, 256, scene.coat());
  const RenderLook look = scene.look();
  ImageRgba8 image;
  Pose pose = scene.interaction_settings().home;
  for (int moving = 0; moving < 2; ++moving) {
    std::vector<double> ms, maps, raster, tone;
    for (int i = 0; i < frames + 10; ++i) {
      pose.yaw = 5.6 * i / 60.0;
      if (moving) pose.light_yaw = 30.0 * std::sin(i * 0.05);
      const auto start = std::chrono::steady_clock::now();
      const SceneView v = scene.view(pose, size.x, size.y);
      const auto pieces = scene.pieces(pose);
      renderer.render(pieces, scene.lights(pose, v), v.view, v.projection, look, size.x, size.y, image);
      if (i >= 10) {  // after a warm-up
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        maps.push_back(renderer.last_times().sphere_maps_ms);
        raster.push_back(renderer.last_times().raster_ms);
        tone.push_back(renderer.last_times().tone_ms);
      }
    }
    std::printf(
        "%s: %dx%d, %d frames, median %.2f ms (%.1f fps), sphere maps %.2f ms, raster %.2f ms, tone %.2f ms, "
        "%u threads\n",
        moving ? "light moving" : "lights still", size.x, size.y, frames, median(ms), 1000.0 / median(ms),
        median(maps), median(raster), median(tone), pool.size());
  }
  return 0;
}

// The window, or headless frames when asked for or when there is no display (then 300 frames unless --frames
// says otherwise); `headless` tells which it became.
Result<std::unique_ptr<Presenter>> open_presenter(Options& o, glm::ivec2 size, const std::string& title,
                                                  bool fullscreen, bool& headless) {
  headless = o.headless;
  if (!headless) {
    auto window = open_window_presenter({title, size, fullscreen && !o.windowed, true});
    if (window) return std::move(*window);
    std::fprintf(stderr, "urushi-kiosk: %s; writing %s frames to %s instead\n", window.error().message.c_str(),
                 o.frames > 0 ? std::to_string(o.frames).c_str() : "300", o.out.string().c_str());
    headless = true;
  }
  auto h = open_headless_presenter(o.out, size);
  if (!h) return h.error();
  if (o.frames == 0) o.frames = 300;
  return std::move(*h);
}

// The recorded visitor to replay, or none.
Result<std::vector<InputEvent>> replayed_input(const Options& o) {
  if (o.replay.empty()) return std::vector<InputEvent>{};
  return read_recording(o.replay);
}

// --nashiji: the built-in nashiji lid, or an exhibit's nashiji pieces, progressively ray traced
// (nashiji_stage.h), with the same interaction. A bad exhibit or coat is one line and a non-zero exit when
// headless; in the window, as for a makie exhibit, the error card stays up until the file, fixed, loads.
int run_nashiji(const Options& options, ThreadPool& pool) {
  Options o = options;
  glm::ivec2 default_size(1280, 720);
  auto load = [&]() -> Result<std::unique_ptr<NashijiStage>> {
    if (o.exhibit.empty()) return NashijiStage::make(pool);
    auto exhibit = read_nashiji_exhibit(o.exhibit);
    if (!exhibit) return exhibit.error();
    default_size = exhibit->exhibit.kiosk.frame_size;
    return NashijiStage::make(pool, std::move(exhibit->scene), exhibit->home_yaw_deg);
  };
  Result<std::unique_ptr<NashijiStage>> stage = load();
  if (!stage && o.headless) return cli::fail(stage.error());
  glm::ivec2 size = o.size.value_or(default_size);
  bool headless = false;
  auto opened = open_presenter(o, size, "urushi: nashiji", true, headless);
  if (!opened) return cli::fail(opened.error());
  std::unique_ptr<Presenter> presenter = std::move(*opened);
  if (!stage && headless) return cli::fail(stage.error());  // no display after all
  if (!stage) {
    std::string message = stage.error().message;
    std::fprintf(stderr, "urushi-kiosk: %s\n", message.c_str());
    InteractionSettings settings;
    settings.zoom_buttons = zoom_buttons(presenter->size());
    Interaction waiting(settings, 0.0);
    std::error_code ec;
    std::optional<fs::file_time_type> stamp;
    if (const auto t = fs::last_write_time(o.exhibit, ec); !ec) stamp = t;
    ImageRgba8 card;
    const auto since = std::chrono::steady_clock::now();
    double last_check = 0.0;
    for (int frame = 0; !stage && (o.frames == 0 || frame < o.frames); ++frame) {
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
      if (waiting.update(now, presenter->poll(now)).quit_requested) return 0;
      if (now - last_check >= 1.0) {
        last_check = now;
        const auto t = fs::last_write_time(o.exhibit, ec);
        if (!ec && (!stamp || t != *stamp)) {
          stamp = t;
          stage = load();
          if (stage) {
            std::fprintf(stderr, "urushi-kiosk: %s: loaded\n", o.exhibit.string().c_str());
            break;
          }
          if (stage.error().message != message) {
            message = stage.error().message;
            std::fprintf(stderr, "urushi-kiosk: %s\n", message.c_str());
          }
        }
      }
      const glm::ivec2 shown = presenter->size();
      if (card.width() != shown.x || card.height() != shown.y) card = ImageRgba8(shown.x, shown.y);
      draw_error_card(card, message);
      (void)presenter->present(card);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a card, not an animation
    }
    if (!stage) return 0;  // --frames ran out with the card up, as for a makie exhibit
  }
  size = presenter->size();
  auto replayed = replayed_input(o);
  if (!replayed) return cli::fail(replayed.error());
  ReplaySource replay(*replayed, 0.0);
  InteractionSettings settings = (*stage)->interaction_settings();
  settings.zoom_buttons = zoom_buttons(size);
  Interaction interaction(settings, 0.0);
  const auto start = std::chrono::steady_clock::now();
  ImageRgba8 image;
  double last_log = -1e9;
  // About half a full frame's rays per refining frame at one sample: a refining frame costs about what a fast
  // pass does, so the kiosk answers a touch within a frame or two.
  const long samples_per_frame = static_cast<long>(size.x) * size.y / 2;
  for (int frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
    const double now =
        headless ? frame / o.fps : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    try {
      std::vector<InputEvent> events = presenter->poll(now);
      for (const InputEvent& e : replay.take_until(now)) events.push_back(e);
      for (const InputEvent& e : events)
        if (e.kind == InputEvent::Kind::kResize) size = presenter->size();
      const InteractionFrame& state = interaction.update(now, events);
      if (state.quit_requested) break;
      (*stage)->frame(state.pose, size, o.stereo, samples_per_frame, image);
      if (Status s = presenter->present(image); !s && now - last_log > 1.0) {
        std::fprintf(stderr, "urushi-kiosk: %s\n", s.error().message.c_str());
        last_log = now;
      }
    } catch (const std::exception& e) {
      if (now - last_log > 1.0) {
        std::fprintf(stderr, "urushi-kiosk: frame %d: %s\n", frame, e.what());
        last_log = now;
      }
    }
  }
  if (headless) std::fprintf(stderr, "urushi-kiosk: wrote %d frames to %s\n", o.frames, o.out.string().c_str());
  return 0;
}

int run(const std::vector<std::string>& argv) {
  if (cli::asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto options = read_options(argv);
  if (!options) return cli::fail(options.error());
  Options o = *options;
  ThreadPool pool(static_cast<unsigned>(o.threads));
  if (o.nashiji) {
    if (o.benchmark || o.soak > 0) return cli::fail(Error{"urushi-kiosk: --nashiji has no --benchmark or --soak yet"});
    return run_nashiji(o, pool);
  }

  auto scene = load_scene(o.exhibit, pool);
  if (!scene && (o.headless || o.benchmark || o.soak > 0)) return cli::fail(scene.error());
  if (o.benchmark) return benchmark(o, **scene, pool);
  if (o.soak > 0) {
    std::vector<InputEvent> visitor;
    if (!o.replay.empty()) {
      auto r = read_recording(o.replay);
      if (!r) return cli::fail(r.error());
      visitor = std::move(*r);
    }
    return soak(o, **scene, pool, std::move(visitor));
  }
  std::string load_error = scene ? "" : scene.error().message;
  if (!scene) std::fprintf(stderr, "urushi-kiosk: %s\n", load_error.c_str());
  const Exhibit fallback = builtin_exhibit();
  const Exhibit& shown = scene ? (*scene)->exhibit() : fallback;

  glm::ivec2 size = o.size.value_or(shown.kiosk.frame_size);
  bool headless = false;
  auto opened = open_presenter(o, size, shown.title.empty() ? "urushi" : shown.title, shown.kiosk.fullscreen, headless);
  if (!opened) return cli::fail(opened.error());
  std::unique_ptr<Presenter> presenter = std::move(*opened);
  size = presenter->size();

  auto replayed = replayed_input(o);
  if (!replayed) return cli::fail(replayed.error());
  ReplaySource replay(*replayed, 0.0);
  std::vector<InputEvent> recorded;

  auto fresh_interaction = [&](const ExhibitScene* s, double now) {
    InteractionSettings settings = s ? s->interaction_settings() : InteractionSettings{};
    settings.zoom_buttons = zoom_buttons(size);
    if (!check_settings(settings)) settings = InteractionSettings{};
    return std::make_unique<Interaction>(settings, now);
  };
  const auto start = std::chrono::steady_clock::now();
  auto clock = [&](int frame) {
    return headless ? frame / o.fps : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::unique_ptr<ExhibitScene> current = scene ? std::move(*scene) : nullptr;
  auto interaction = fresh_interaction(current.get(), 0.0);
  auto renderer = std::make_unique<ExhibitRenderer>(pool, 256, current ? current->coat() : ClearCoat{});
  std::optional<fs::file_time_type> stamp;
  if (!o.exhibit.empty() && fs::exists(o.exhibit)) stamp = fs::last_write_time(o.exhibit);
  double last_check = 0, last_log = -1e9;
  bool overlay = o.overlay || shown.kiosk.frame_time_overlay;
  ImageRgba8 image;
  double frame_ms = 0;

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
          interaction->set_zoom_buttons(zoom_buttons(size));
        }
      const InteractionFrame& state = interaction->update(now, events);
      if (state.quit_requested) break;
      if (state.overlay_toggled) overlay = !overlay;

      // A changed exhibit file is read again (once a second at most); a broken one keeps the error card up.
      if (!o.exhibit.empty() && now - last_check >= 1.0) {
        last_check = now;
        std::error_code ec;
        const auto t = fs::last_write_time(o.exhibit, ec);
        if (!ec && (!stamp || t != *stamp)) {
          stamp = t;
          auto reloaded = load_scene(o.exhibit, pool);
          if (reloaded) {
            current = std::move(*reloaded);
            load_error.clear();
            interaction = fresh_interaction(current.get(), now);
            renderer = std::make_unique<ExhibitRenderer>(pool, 256, current->coat());
            std::fprintf(stderr, "urushi-kiosk: %s: loaded\n", o.exhibit.string().c_str());
          } else if (reloaded.error().message != load_error) {
            load_error = reloaded.error().message;
            current.reset();
            std::fprintf(stderr, "urushi-kiosk: %s\n", load_error.c_str());
          }
        }
      }

      if (current) {
        const Pose& pose = state.pose;
        const SceneView v = current->view(pose, size.x, size.y);
        const auto pieces = current->pieces(pose);
        renderer->render(pieces, current->lights(pose, v), v.view, v.projection, current->look(), size.x, size.y,
                         image);
        draw_overlays(image, current->exhibit(), zoom_buttons(size), overlay, renderer->last_times(), frame_ms);
      } else {
        if (image.width() != size.x || image.height() != size.y) image = ImageRgba8(size.x, size.y);
        draw_error_card(image, load_error);
      }
      if (Status s = presenter->present(image); !s && now - last_log > 1.0) {
        std::fprintf(stderr, "urushi-kiosk: %s\n", s.error().message.c_str());
        last_log = now;
      }
    } catch (const std::exception& e) {  // a bad frame is logged and skipped; the kiosk carries on
      if (now - last_log > 1.0) {
        std::fprintf(stderr, "urushi-kiosk: frame %d: %s\n", frame, e.what());
        last_log = now;
      }
    }
    frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
  }
  if (!o.record.empty())
    if (Status s = write_recording(o.record, recorded); !s) return cli::fail(s.error());
  if (headless) std::fprintf(stderr, "urushi-kiosk: wrote %d frames to %s\n", o.frames, o.out.string().c_str());
  return 0;
}

}  // namespace
}  // namespace urushi::kiosk

int main(int argc, char** argv) {
  return urushi::kiosk::run(std::vector<std::string>(argv + 1, argv + argc));
}
