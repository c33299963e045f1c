#include "kiosk/urushi/nashiji_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "core/base/atomic_file.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/coat_file.h"
#include "core/nashiji/exhibit_nashiji.h"
#include "core/nashiji/stereo.h"
#include "core/render/tone_map.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"
#include "kiosk/urushi/exhibit_view.h"
#include "kiosk/urushi/progress.h"

namespace urushi::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: urushi nashiji [options] --out FILE.png|FILE.exr\n"
    "       urushi nashiji --write-coat FILE.json\n"
    "\n"
    "Ray traces the built-in nashiji lid (paper sections 2.2, 2.4, 5): every gold flake explicit in three layers\n"
    "of lacquer under a yellowish varnish, seen through the refracting top surface, around a makie moon. With\n"
    "--stereo the two eyes see each flake at its own depth (Fig. 7). With --coat, a panel of your own: its size,\n"
    "motif, varnish, ground and every layer's flake distributions come from the file.\n"
    "\n"
    "  --piece NAME          a built-in piece: lid (the flat lid, default) or natsume (a lathe-turned tea caddy,\n"
    "                        its coat laid over its UV map)\n"
    "  --exhibit FILE.json   trace the nashiji pieces of an exhibit file (docs/exhibit.md: pieces with a\n"
    "                        \"nashiji\" coat), under its lights and from its home camera; other pieces are not drawn\n"
    "  --coat FILE.json      trace the panel this nashiji description gives (docs/nashiji_file.md) instead of\n"
    "                        the built-in lid, under the same lights and camera\n"
    "  --write-coat FILE     write the built-in lid's description (and its pictures beside it) and exit\n"
    "  --size WxH            one eye's picture (default 640x480)\n"
    "  --spp N               samples per pixel, 1 to 4096 (default 4)\n"
    "  --yaw DEG, --pitch DEG, --distance M   the camera's orbit about the piece (default: the piece's home,\n"
    "                        for the lid 0, 55, 0.22)\n"
    "  --stereo none|pair|cross|anaglyph|all  mono (default), or the pair side by side for parallel viewing,\n"
    "                        for cross-eyed viewing, as a red-cyan anaglyph, or all three (FILE-parallel.png, …)\n"
    "  --interocular M       the eyes' distance (default 0.064); the pair converges at the lid's centre\n"
    "  --exact-flakes        superellipsoid flakes instead of thin platelets\n"
    "  --seed N              the flakes' seed (default 1, or the description's)\n"
    "  --density-scale X     every layer's flake density times X (default 1: about 27,000 flakes on the lid)\n"
    "  --exposure EV         radiance x 2^EV before the ACES curve (default 0)\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --memory-budget-mb N  refuse a --size whose buffers need more memory than this (default 4096)\n"
    "  --out FILE            .png or .exr (linear radiance; with --stereo, the two eyes side by side)\n";

// What `urushi nashiji` was asked for: the scene with its coats read and validated, before any flake is made,
// so that a bad file fails in one line with nothing written.
struct NashijiRun {
  NashijiScene scene;
  NashijiOptions options;
  fs::path out;
  bool exr = false;
  std::string stereo;  // none, pair, cross, anaglyph or all
  int width = 0, height = 0, threads = 0;
  float yaw = 0, pitch = 0, distance = 0, interocular = 0, exposure = 0;
};

Result<NashijiRun> read_nashiji_run(const Args& args) {
  NashijiRun r;
  const auto out = args.text("out");
  if (!out) return Error{"urushi nashiji: --out FILE is required"};
  r.out = *out;
  r.exr = out->ends_with(".exr") || out->ends_with(".EXR");
  if (!r.exr && !out->ends_with(".png") && !out->ends_with(".PNG"))
    return args.error("out", "must end in .png or .exr, got '" + *out + "'");
  const int sources = (args.text("coat") ? 1 : 0) + (args.text("piece") ? 1 : 0) + (args.text("exhibit") ? 1 : 0);
  if (sources > 1) return Error{"urushi nashiji: give one of --coat, --piece and --exhibit"};
  NashijiScene& scene = r.scene;
  scene = builtin_nashiji_scene();
  float home_yaw = 0.0f;
  if (const auto piece = args.text("piece")) {
    auto named = builtin_nashiji_piece(*piece);
    if (!named) return args.error("piece", named.error().message);
    scene = std::move(named).value();
  }
  if (const auto exhibit = args.text("exhibit")) {
    auto read = read_nashiji_exhibit(*exhibit);
    if (!read) return read.error();
    scene = std::move(read->scene);
    home_yaw = read->home_yaw_deg;
  }
  auto size = args.size("size", {640, 480}, 8192);
  auto spp = args.integer("spp", 4, 1, kMaxSamplesPerPixel);
  auto yaw = args.number("yaw", home_yaw, -180.0f, 180.0f);
  auto pitch = args.number("pitch", scene.pitch_deg, 5.0f, 89.0f);
  auto distance = args.number("distance", scene.distance, 0.02f, 10.0f);
  auto iod = args.number("interocular", 0.064f, 0.0f, 1.0f);
  auto seed = args.integer("seed", 1, 0, 1 << 30);
  auto exposure = args.number("exposure", 0.0f, -20.0f, 20.0f);
  auto density = args.number("density-scale", 1.0f, 0.0f, 1000.0f);
  if (!density) return density.error();
  auto threads = args.integer("threads", 0, 0, 256);
  for (const Error* e :
       {size.ok() ? nullptr : &size.error(), spp.ok() ? nullptr : &spp.error(), yaw.ok() ? nullptr : &yaw.error(),
        pitch.ok() ? nullptr : &pitch.error(), distance.ok() ? nullptr : &distance.error(),
        iod.ok() ? nullptr : &iod.error(), seed.ok() ? nullptr : &seed.error(),
        exposure.ok() ? nullptr : &exposure.error(), threads.ok() ? nullptr : &threads.error()})
    if (e) return *e;
  r.stereo = args.text("stereo").value_or("none");
  const std::string& stereo = r.stereo;
  if (stereo != "none" && stereo != "pair" && stereo != "cross" && stereo != "anaglyph" && stereo != "all")
    return args.error("stereo", "expects none, pair, cross, anaglyph or all, got '" + stereo + "'");
  auto budget = output_budget_option(args);
  if (!budget) return budget.error();
  const long long bytes = stereo == "none" ? kNashijiBytesPerPixel : kNashijiStereoBytesPerPixel;
  if (Status s = check_output_memory("urushi nashiji", size->x, size->y, bytes, *budget); !s) return s.error();

  if (const auto coat = args.text("coat")) {
    auto description = read_nashiji(*coat);
    if (!description) return description.error();
    auto panel = nashiji_panel(*description);
    if (!panel) return Error{*coat + ": panel.motif_brdf: " + panel.error().message};
    scene.panel = std::move(panel).value();
  }
  // --seed overrides a coat read from a file only when given; the built-in pieces take it (default 1) always.
  const bool from_file = args.text("coat") || args.text("exhibit");
  if (!from_file || args.text("seed")) {
    scene.panel.coat.seed = static_cast<std::uint64_t>(*seed);
    for (NashijiSurface& s : scene.surfaces) s.coat.seed = static_cast<std::uint64_t>(*seed);
  }
  for (NashijiLayer& layer : scene.panel.coat.layers) layer.density_per_m2 *= *density;
  for (NashijiSurface& s : scene.surfaces)
    for (NashijiLayer& layer : s.coat.layers) layer.density_per_m2 *= *density;
  r.options.spp = *spp;
  r.options.exact_flakes = args.flag("exact-flakes");
  r.width = size->x;
  r.height = size->y;
  r.threads = *threads;
  r.yaw = *yaw;
  r.pitch = *pitch;
  r.distance = *distance;
  r.interocular = *iod;
  r.exposure = *exposure;
  return r;
}

// Linear radiance of one eye, or of the left and the right eye for a stereo pair, with a progress bar by tiles.
std::vector<ImageRgbaF> trace_eyes(const NashijiRun& r, const NashijiTracer& tracer, ThreadPool& pool) {
  const int w = r.width, h = r.height;
  const glm::mat4 view = nashiji_view(r.scene, r.yaw, r.pitch, r.distance);
  const float near = std::max(0.005f, r.distance * 0.2f), far = r.distance * 4.0f + 1.0f;
  const bool pair = r.stereo != "none";
  const std::size_t tiles_per_eye = static_cast<std::size_t>((w + kRayTileSize - 1) / kRayTileSize) *
                                    static_cast<std::size_t>((h + kRayTileSize - 1) / kRayTileSize);
  Progress progress("tracing", tiles_per_eye * (pair ? 2 : 1));
  auto advance = [&](std::size_t, std::size_t) { progress.advance(); };
  std::vector<ImageRgbaF> eyes;
  if (!pair) {
    const glm::mat4 projection = glm::perspective(glm::radians(r.scene.fov_deg), float(w) / float(h), near, far);
    eyes.push_back(tracer.render(view, projection, w, h, pool, advance));
  } else {
    StereoRig rig;
    rig.interocular_m = r.interocular;
    rig.convergence_m = r.distance;
    const auto [left, right] = stereo_views(view, r.scene.fov_deg, float(w) / float(h), near, far, rig);
    eyes.push_back(tracer.render(left.view, left.projection, w, h, pool, advance));
    eyes.push_back(tracer.render(right.view, right.projection, w, h, pool, advance));
  }
  return eyes;
}

// OUT-parallel.png etc. for --stereo all.
fs::path named_picture(const fs::path& base, const std::string& suffix) {
  return base.parent_path() / (base.stem().string() + "-" + suffix + base.extension().string());
}

// The files write_pictures makes.
std::vector<fs::path> output_paths(const NashijiRun& r) {
  if (r.exr || r.stereo != "all") return {r.out};
  return {named_picture(r.out, "parallel"), named_picture(r.out, "cross"), named_picture(r.out, "anaglyph")};
}

// The eyes as the output asks: one EXR of linear radiance (the eyes side by side), or tone-mapped PNGs — one
// eye, a parallel or cross-eyed pair, an anaglyph, or all three.
Status write_pictures(const NashijiRun& r, const std::vector<ImageRgbaF>& eyes) {
  const int w = r.width, h = r.height;
  if (r.exr) {
    ImageRgbaF both(w * static_cast<int>(eyes.size()), h);
    for (std::size_t e = 0; e < eyes.size(); ++e)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) both.at(static_cast<int>(e) * w + x, y) = eyes[e].at(x, y);
    return write_exr(r.out, both, ExrPixelType::Float);
  }
  const ToneMapper tone(r.exposure, ToneCurve::kAces);
  std::vector<std::pair<fs::path, ImageRgba8>> pictures;
  const ImageRgba8 left = tone_map(eyes[0], tone);
  if (eyes.size() == 1) {
    pictures.push_back({r.out, left});
  } else {
    const ImageRgba8 right = tone_map(eyes[1], tone);
    if (r.stereo == "pair") pictures.push_back({r.out, side_by_side(left, right, false)});
    if (r.stereo == "cross") pictures.push_back({r.out, side_by_side(left, right, true)});
    if (r.stereo == "anaglyph") pictures.push_back({r.out, anaglyph(left, right)});
    if (r.stereo == "all") {
      pictures.push_back({named_picture(r.out, "parallel"), side_by_side(left, right, false)});
      pictures.push_back({named_picture(r.out, "cross"), side_by_side(left, right, true)});
      pictures.push_back({named_picture(r.out, "anaglyph"), anaglyph(left, right)});
    }
  }
  // A stereo set appears whole or not at all.
  AtomicFileSet files;
  for (const auto& [path, picture] : pictures)
    if (Status s = files.write(path, [&](const fs::path& at) { return write_png(at, picture); }); !s) return s;
  return files.commit();
}

}  // namespace

int run_nashiji(const std::vector<std::string>& argv) {
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto args =
      Args::parse("urushi nashiji", argv,
                  {"coat", "piece", "exhibit", "write-coat", "size", "spp", "yaw", "pitch", "distance", "stereo",
                   "interocular", "seed", "density-scale", "exposure", "threads", "out", "memory-budget-mb"},
                  {"exact-flakes"});
  if (!args) return fail(args.error());
  if (const auto file = args->text("write-coat")) {
    // A starting point for a user's own coat: everything the built-in lid sets, defaults included.
    if (args->text("coat") || args->text("out"))
      return fail(args->error("write-coat", "writes the built-in description and exits: give it alone"));
    if (Status s = write_nashiji(builtin_nashiji_description(), *file); !s) return fail(s.error());
    std::fprintf(stderr, "urushi nashiji: wrote %s\n", file->c_str());
    return 0;
  }
  auto run = read_nashiji_run(*args);
  if (!run) return fail(run.error());
  const NashijiRun& r = *run;
  // Said before the trace, which may take minutes, rather than after it.
  for (const fs::path& path : output_paths(r))
    if (Result<fs::path> at = output_destination(path); !at) return fail(at.error());

  ThreadPool pool(static_cast<unsigned>(r.threads));
  const auto start = std::chrono::steady_clock::now();
  auto tracer = make_nashiji_tracer(r.scene, r.options, pool);
  if (!tracer) return fail(Error{"urushi nashiji: " + tracer.error().message});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto trace_start = std::chrono::steady_clock::now();
  const std::vector<ImageRgbaF> eyes = trace_eyes(r, **tracer, pool);
  const double trace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - trace_start).count();
  if (Status s = write_pictures(r, eyes); !s) return fail(s.error());

  const std::string written = r.stereo == "all" ? named_picture(r.out, "*").string() : r.out.string();
  std::fprintf(stderr,
               "urushi nashiji: wrote %s (%dx%d%s, %d spp, %zu flakes in %.1f MB, flakes %.2f s, traced %.2f s, "
               "%u threads)\n",
               written.c_str(), r.width, r.height, eyes.size() > 1 ? " per eye" : "", r.options.spp,
               (*tracer)->flake_count(), (*tracer)->memory_bytes() / 1e6, build_s, trace_s, pool.size());
  return 0;
}

}  // namespace urushi::cli
