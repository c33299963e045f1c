#include "kiosk/kiosk/options.h"

#include "core/base/quote.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"

namespace urushi::kiosk {

const char* const kUsage =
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
    "  --threads N           rendering threads, 0 = one per core (default 0)\n"
    "  --quality LEVEL       low, medium or high instead of the exhibit's quality.level (docs/exhibit.md)\n"
    "  --fixed-quality       draw at the exhibit's quality whatever it costs: no stepping down to hold the frame\n"
    "                        rate (headless runs and --benchmark never step)\n"
    "  --memory-budget-mb N  refuse a --size whose frame buffers need more memory than this (default 4096)\n";

Result<KioskOptions> read_options(const std::vector<std::string>& argv) {
  std::vector<std::string> rest;
  KioskOptions o;
  for (const std::string& a : argv) {
    if (!a.starts_with("--") && o.exhibit.empty() &&
        (rest.empty() || !rest.back().starts_with("--") || rest.back() == "--windowed" || rest.back() == "--headless" ||
         rest.back() == "--overlay" || rest.back() == "--benchmark" || rest.back() == "--nashiji" ||
         rest.back() == "--fixed-quality")) {
      o.exhibit = a;
      continue;
    }
    rest.push_back(a);
  }
  auto args = cli::Args::parse(
      "urushi-kiosk", rest,
      {"out", "frames", "fps", "size", "record", "replay", "threads", "soak", "stereo", "memory-budget-mb", "quality"},
      {"windowed", "headless", "overlay", "benchmark", "nashiji", "fixed-quality"});
  if (!args) return args.error();
  o.windowed = args->flag("windowed");
  o.headless = args->flag("headless");
  o.overlay = args->flag("overlay");
  o.benchmark = args->flag("benchmark");
  o.nashiji = args->flag("nashiji");
  o.fixed_quality = args->flag("fixed-quality");
  if (auto level = args->text("quality")) {
    o.quality = quality_level_named(*level);
    if (!o.quality) return args->error("quality", "expects low, medium or high, got " + quote_token(*level));
  }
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
    auto budget = cli::output_budget_option(*args);
    if (!budget) return budget.error();
    const long long bytes = o.nashiji ? cli::kNashijiStereoBytesPerPixel
                                      : cli::kKioskBytesPerPixel + cli::kKioskMaxSamples * cli::kKioskBytesPerSample;
    if (Status s = cli::check_output_memory("urushi-kiosk", size->x, size->y, bytes, *budget); !s) return s.error();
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

}  // namespace urushi::kiosk
