// urushi-bench-llvmpipe: the speed comparison the project reports. The makie bowl exactly as `urushi render`
// draws it (prepare_makie_pass's defaults: 50k triangles, no culling, 1024² makie texture or --texture-size, 256²
// sphere map), at 1280×720 and 1920×1080 with each filter, through urushi with 1 and 2 threads and through
// llvmpipe with LP_NUM_THREADS = 0, 1 and 2.
//
// Timings on shared machines drift by tens of per cent within minutes, so the engines are interleaved: every
// round renders a few frames with each engine in turn (the order rotating from round to round), and each
// engine's median frame time is taken over all its rounds. A urushi frame is clear + draw; an llvmpipe frame
// is glClear + draw + glFinish, in a worker process per thread count (llvmpipe_worker.h). Both are warmed up
// first (llvmpipe JIT-compiles its shaders on the first draw). CPU time per wall time shows how many cores an
// engine really kept busy.
//
// LP_NUM_THREADS on Mesa 22.3: 0 rasterizes in the calling thread (one thread in all); n > 0 starts n
// rasterizer threads while the calling thread does vertex processing and binning and then waits in glFinish.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/render/makie_pass.h"
#include "kiosk/common/args.h"
#include "tools/llvmpipe/llvmpipe_worker.h"

namespace urushi::bench {
namespace {

constexpr const char* kUsage =
    "usage: urushi-bench-llvmpipe [options]\n"
    "\n"
    "Times the makie bowl of `urushi render` through urushi and through llvmpipe, alternating between them.\n"
    "  --texture-size N    the built-in makie texture's size (default 1024; e.g. 2048)\n"
    "  --anisotropy N      the makie texture's GL_TEXTURE_MAX_ANISOTROPY_EXT: 1, 2, 4, 8 or 16 (default 1)\n"
    "  --sizes LIST        picture sizes (default 1280x720,1920x1080)\n"
    "  --filters LIST      of nearest, bilinear, trilinear (default all three)\n"
    "  --threads LIST      urushi thread counts (default 1,2)\n"
    "  --lp-threads LIST   llvmpipe LP_NUM_THREADS values (default 0,1,2)\n"
    "  --samples LIST      samples per pixel, of 1 and 4 (default 1); a 4-sample frame includes its resolve\n"
    "  --rounds N          alternation rounds (default 10)\n"
    "  --frames N          frames per engine per round (default 5)\n"
    "  --warmup N          untimed frames per engine and configuration (default 3)\n"
    "  --default-malloc    leave glibc's allocator as it is (by default both renderers keep freed memory\n"
    "                      mapped, see llvmpipe_worker.h)\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "urushi-bench-llvmpipe: %s\n", message.c_str());
  return 1;
}

double now_ms(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    if (comma > start) parts.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return parts;
}

struct Options {
  int texture_size = 1024;
  int anisotropy = 1;
  std::vector<std::pair<int, int>> sizes{{1280, 720}, {1920, 1080}};
  std::vector<Filter> filters{Filter::kNearest, Filter::kLinear, Filter::kLinearMipmapLinear};
  std::vector<int> threads{1, 2};
  std::vector<int> lp_threads{0, 1, 2};
  std::vector<int> samples{1};
  int rounds = 10, frames = 5, warmup = 3;
  bool tune_malloc = true;
};

Result<std::vector<int>> read_counts(const cli::Args& args, const std::string& name, std::vector<int> fallback,
                                     int min) {
  auto text = args.text(name);
  if (!text) return fallback;
  std::vector<int> counts;
  for (const std::string& part : split(*text)) {
    char* end = nullptr;
    long v = std::strtol(part.c_str(), &end, 10);
    if (*end != '\0' || v < min || v > 64) return args.error(name, "expects a list of counts, got '" + *text + "'");
    counts.push_back(static_cast<int>(v));
  }
  if (counts.empty()) return args.error(name, "is empty");
  return counts;
}

Result<Options> read_options(const std::vector<std::string>& argv) {
  auto args = cli::Args::parse("urushi-bench-llvmpipe", argv,
                               {"texture-size", "sizes", "filters", "anisotropy", "threads", "lp-threads", "samples",
                                "rounds", "frames", "warmup"},
                               {"help", "default-malloc"});
  if (!args) return args.error();
  if (args->flag("help")) return Error{""};
  Options o;
  o.tune_malloc = !args->flag("default-malloc");
  auto texture = args->integer("texture-size", o.texture_size, 16, 8192);
  auto rounds = args->integer("rounds", o.rounds, 1, 1000);
  auto frames = args->integer("frames", o.frames, 1, 1000);
  auto warmup = args->integer("warmup", o.warmup, 1, 1000);
  if (!texture) return texture.error();
  if (!rounds) return rounds.error();
  if (!frames) return frames.error();
  if (!warmup) return warmup.error();
  o.texture_size = *texture;
  o.rounds = *rounds;
  o.frames = *frames;
  o.warmup = *warmup;
  if (auto text = args->text("sizes")) {
    o.sizes.clear();
    for (const std::string& part : split(*text)) {
      int w = 0, h = 0;
      if (std::sscanf(part.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192)
        return args->error("sizes", "expects WxH,WxH..., got '" + *text + "'");
      o.sizes.emplace_back(w, h);
    }
  }
  if (auto text = args->text("filters")) {
    o.filters.clear();
    for (const std::string& part : split(*text)) {
      if (part == "nearest")
        o.filters.push_back(Filter::kNearest);
      else if (part == "bilinear")
        o.filters.push_back(Filter::kLinear);
      else if (part == "trilinear")
        o.filters.push_back(Filter::kLinearMipmapLinear);
      else
        return args->error("filters", "expects nearest, bilinear or trilinear, got '" + part + "'");
    }
  }
  auto threads = read_counts(*args, "threads", o.threads, 1);
  auto lp = read_counts(*args, "lp-threads", o.lp_threads, 0);
  if (!threads) return threads.error();
  if (!lp) return lp.error();
  o.threads = *threads;
  o.lp_threads = *lp;
  if (auto n = args->text("anisotropy")) {
    if (*n != "1" && *n != "2" && *n != "4" && *n != "8" && *n != "16")
      return args->error("anisotropy", "expects 1, 2, 4, 8 or 16, got '" + *n + "'");
    o.anisotropy = std::stoi(*n);
  }
  auto samples = read_counts(*args, "samples", o.samples, 1);
  if (!samples) return samples.error();
  for (int n : *samples)
    if (!Framebuffer::is_sample_count(n)) return args->error("samples", "expects a list of 1 and 4");
  o.samples = *samples;
  return o;
}

const char* filter_name(Filter f) {
  return f == Filter::kNearest ? "nearest" : (f == Filter::kLinear ? "bilinear" : "trilinear");
}

// urushi at one thread count.
struct UrushiEngine {
  explicit UrushiEngine(int n) : threads(n), pool(static_cast<unsigned>(n)), rasterizer(pool) {}
  int threads;
  ThreadPool pool;
  Rasterizer rasterizer;
  std::vector<double> ms;
  double cpu_ms = 0, wall_ms = 0;
};

struct LlvmpipeEngine {
  explicit LlvmpipeEngine(llvmpipe::Worker w) : worker(std::move(w)) {}
  llvmpipe::Worker worker;
  llvmpipe::WorkerStatus status;
  std::vector<double> ms;
  double cpu_ms = 0, wall_ms = 0;
};

void set_filter(MakiePass& scene, Filter filter) {
  for (TextureUnit& unit : scene.state.units)
    if (unit.texture) unit.filter = filter;
}

int run(const std::vector<std::string>& argv) {
  auto options = read_options(argv);
  if (!options) {
    if (options.error().message.empty()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::fprintf(stderr, "%s\n%s", options.error().message.c_str(), kUsage);
    return 2;
  }
  const Options& o = *options;
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) return fail("cannot find my own executable: " + ec.message());

  // Workers first, before this process starts any thread.
  std::vector<LlvmpipeEngine> llvmpipes;
  llvmpipes.reserve(o.lp_threads.size());
  for (int n : o.lp_threads) {
    auto w = llvmpipe::Worker::start(self, n, o.tune_malloc);
    if (!w) return fail(w.error().message);
    llvmpipes.emplace_back(std::move(*w));
  }
  if (o.tune_malloc) llvmpipe::tune_malloc_for_frames();
  std::vector<std::unique_ptr<UrushiEngine>> urushis;
  for (int n : o.threads) urushis.push_back(std::make_unique<UrushiEngine>(n));

  std::printf(
      "urushi-bench-llvmpipe: makie bowl (prepare_makie_pass defaults, %d^2 texture, anisotropy %d), %u hardware "
      "threads, %d rounds x %d frames per engine, %s malloc\n\n",
      o.texture_size, o.anisotropy, std::thread::hardware_concurrency(), o.rounds, o.frames,
      o.tune_malloc ? "tuned" : "default");
  std::string table =
      "| size | filter | samples | urushi threads | urushi ms | urushi CPU/wall | llvmpipe LP_NUM_THREADS | "
      "llvmpipe ms | llvmpipe CPU/wall | speed-up (llvmpipe ms / urushi ms) |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string thread_check, warnings;

  for (const auto& [width, height] : o.sizes) {
    MakiePassOptions ro;
    ro.width = width;
    ro.height = height;
    ro.texture_size = o.texture_size;
    auto scene = std::make_unique<MakiePass>();
    if (Status s = prepare_makie_pass(ro, *scene); !s) return fail(s.error().message);
    for (const int samples : o.samples)
      for (Filter filter : o.filters) {
        set_filter(*scene, filter);
        scene->samples = samples;
        scene->state.units[0].max_anisotropy = o.anisotropy;
        Framebuffer framebuffer = make_target(*scene), resolved;
        llvmpipe::BenchConfig config{width,          height,  static_cast<std::int32_t>(filter),
                                     o.texture_size, samples, o.anisotropy};
        for (LlvmpipeEngine& e : llvmpipes) {
          auto status = e.worker.configure(config, o.warmup);
          if (!status) return fail(status.error().message);
          e.status = *status;
          e.ms.clear();
          e.cpu_ms = e.wall_ms = 0;
        }
        for (auto& e : urushis) {
          for (int i = 0; i < o.warmup; ++i) {
            draw_makie_pass(e->rasterizer, *scene, framebuffer);
            if (samples > 1) e->rasterizer.resolve(framebuffer, resolved);
          }
          e->ms.clear();
          e->cpu_ms = e->wall_ms = 0;
        }

        const std::size_t engines = urushis.size() + llvmpipes.size();
        for (int round = 0; round < o.rounds; ++round) {
          for (std::size_t k = 0; k < engines; ++k) {
            std::size_t which = (k + static_cast<std::size_t>(round)) % engines;
            if (which < urushis.size()) {
              UrushiEngine& e = *urushis[which];
              const double cpu0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
              for (int f = 0; f < o.frames; ++f) {
                const double t0 = now_ms(CLOCK_MONOTONIC);
                draw_makie_pass(e.rasterizer, *scene, framebuffer);
                if (samples > 1) e.rasterizer.resolve(framebuffer, resolved);
                const double t = now_ms(CLOCK_MONOTONIC) - t0;
                e.ms.push_back(t);
                e.wall_ms += t;
              }
              e.cpu_ms += now_ms(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
            } else {
              LlvmpipeEngine& e = llvmpipes[which - urushis.size()];
              auto times = e.worker.frames(o.frames);
              if (!times) return fail(times.error().message);
              for (double t : times->ms) e.wall_ms += t;
              e.ms.insert(e.ms.end(), times->ms.begin(), times->ms.end());
              e.cpu_ms += times->cpu_ms;
            }
          }
        }

        for (const auto& u : urushis) {
          // urushi keeps its threads busy; far fewer busy cores than threads means something else held the CPU.
          const double busy = u->cpu_ms / u->wall_ms;
          if (busy < 0.75 * u->threads) {
            char line[200];
            std::snprintf(line, sizeof line,
                          "- %dx%d %s: urushi with %d threads kept only %.2f cores busy; other load "
                          "on the machine? Rerun for this row.\n",
                          width, height, filter_name(filter), u->threads, busy);
            warnings += line;
          }
          for (const LlvmpipeEngine& l : llvmpipes) {
            const int n = l.worker.lp_threads();
            if (!(n == u->threads || (n == 0 && u->threads == 1))) continue;
            const double um = median(u->ms), lm = median(l.ms);
            char line[400];
            std::snprintf(line, sizeof line, "| %dx%d | %s | %d | %d | %.2f | %.2f | %d | %.2f | %.2f | %.2f |\n",
                          width, height, filter_name(filter), samples, u->threads, um, u->cpu_ms / u->wall_ms, n, lm,
                          l.cpu_ms / l.wall_ms, lm / um);
            table += line;
            std::fputs(line, stderr);  // progress; the table goes to stdout at the end
          }
        }
      }
  }
  for (const LlvmpipeEngine& l : llvmpipes) {
    char line[400];
    std::snprintf(line, sizeof line, "- LP_NUM_THREADS=%d: %d threads in the worker process; %s\n",
                  l.worker.lp_threads(), l.status.process_threads, l.status.renderer.c_str());
    thread_check += line;
  }
  std::printf("\n%s\n%s", table.c_str(), thread_check.c_str());
  if (!warnings.empty()) std::printf("\nWarnings:\n%s", warnings.c_str());
  return 0;
}

}  // namespace
}  // namespace urushi::bench

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--worker")
    return urushi::llvmpipe::run_worker(std::string(argv[2]) == "tuned-malloc");
  return urushi::bench::run(std::vector<std::string>(argv + 1, argv + argc));
}
