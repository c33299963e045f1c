// `urushi-kiosk`: the program a museum installs (issue 5). It shows an exhibit — a lacquer piece that turns by
// itself until a visitor touches it, whose gold shifts colour as the piece or the light moves — in a window
// without a GPU, or writes the frames as PNGs (headless: tests, previews, videos). It never exits on a bad frame
// or a bad exhibit file: it logs one line, shows an error card, and loads the file again once it has changed.
// Only the operator's key chord (set in the exhibit) ends it, or the frame count of a headless run.
//
// The makie exhibit and nashiji are two stages (stage.h) of one frame loop (frame_loop.h); --benchmark and
// --soak run the makie exhibit without a presenter.
#include <cstdio>
#include <string>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/interaction/recording.h"
#include "kiosk/common/args.h"
#include "kiosk/common/exceptions.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/benchmark.h"
#include "kiosk/kiosk/exhibit_stage.h"
#include "kiosk/kiosk/frame_loop.h"
#include "kiosk/kiosk/nashiji_stage.h"
#include "kiosk/kiosk/options.h"
#include "kiosk/kiosk/soak.h"

namespace urushi::kiosk {
namespace {

// --benchmark or --soak on the makie exhibit; a broken file is one line and exit 1.
int run_offline(const KioskOptions& o, const KioskSettings& k, ThreadPool& pool) {
  auto scene = read_exhibit_scene(o.exhibit, pool, o.quality);
  if (!scene) return cli::fail(scene.error());
  if (o.benchmark) return benchmark(o, k, **scene, pool);
  std::vector<InputEvent> visitor;
  if (!o.replay.empty()) {
    auto r = read_recording(o.replay);
    if (!r) return cli::fail(r.error());
    visitor = std::move(*r);
  }
  return soak(o, k, **scene, pool, std::move(visitor));
}

int run(const std::vector<std::string>& argv) {
  if (cli::asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto options = read_options(argv);
  if (!options) return cli::fail(options.error());
  const KioskOptions& o = *options;
  const KioskSettings settings;
  ThreadPool pool(static_cast<unsigned>(o.threads));
  if (o.nashiji) {
    if (o.benchmark || o.soak > 0) return cli::fail(Error{"urushi-kiosk: --nashiji has no --benchmark or --soak yet"});
    return run_frame_loop(o, settings, nashiji_source(o.exhibit, pool, settings, o.stereo));
  }
  if (o.benchmark || o.soak > 0) return run_offline(o, settings, pool);
  // Headless frames follow a clock of their own, so they may not depend on how fast this machine is.
  return run_frame_loop(o, settings,
                        exhibit_source(o.exhibit, pool, settings, {o.quality, !o.fixed_quality && !o.headless}));
}

}  // namespace
}  // namespace urushi::kiosk

int main(int argc, char** argv) {
  return urushi::cli::run_catching("urushi-kiosk", [&] { return urushi::kiosk::run({argv + 1, argv + argc}); });
}
