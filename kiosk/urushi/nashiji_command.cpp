#include "kiosk/urushi/nashiji_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/coat_file.h"
#include "core/nashiji/exhibit_nashiji.h"
#include "core/render/tone_map.h"
#include "kiosk/common/args.h"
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
    "  --out FILE            .png or .exr (linear radiance; with --stereo, the two eyes side by side)\n";

}  // namespace

int run_nashiji(const std::vector<std::string>& argv) {
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto args = Args::parse("urushi nashiji", argv,
                          {"coat", "piece", "exhibit", "write-coat", "size", "spp", "yaw", "pitch", "distance", "stereo", "interocular", "seed", "density-scale",
                           "exposure", "threads", "out"},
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
  const auto out = args->text("out");
  if (!out) return fail(Error{"urushi nashiji: --out FILE is required"});
  const bool exr = out->ends_with(".exr") || out->ends_with(".EXR");
  if (!exr && !out->ends_with(".png") && !out->ends_with(".PNG"))
    return fail(args->error("out", "must end in .png or .exr, got '" + *out + "'"));
  const int sources = (args->text("coat") ? 1 : 0) + (args->text("piece") ? 1 : 0) + (args->text("exhibit") ? 1 : 0);
  if (sources > 1) return fail(Error{"urushi nashiji: give one of --coat, --piece and --exhibit"});
  // The scene is read, and its coats validated, before any flake is made: a bad file fails in one line with
  // nothing written.
  NashijiScene scene = builtin_nashiji_scene();
  float home_yaw = 0.0f;
  if (const auto piece = args->text("piece")) {
    auto named = builtin_nashiji_piece(*piece);
    if (!named) return fail(args->error("piece", named.error().message));
    scene = std::move(named).value();
  }
  if (const auto exhibit = args->text("exhibit")) {
    auto read = read_nashiji_exhibit(*exhibit);
    if (!read) return fail(read.error());
    scene = std::move(read->scene);
    home_yaw = read->home_yaw_deg;
  }
  auto size = args->size("size", {640, 480}, 8192);
  auto spp = args->integer("spp", 4, 1, kMaxSamplesPerPixel);
  auto yaw = args->number("yaw", home_yaw, -180.0f, 180.0f);
  auto pitch = args->number("pitch", scene.pitch_deg, 5.0f, 89.0f);
  auto distance = args->number("distance", scene.distance, 0.02f, 10.0f);
  auto iod = args->number("interocular", 0.064f, 0.0f, 1.0f);
  auto seed = args->integer("seed", 1, 0, 1 << 30);
  auto exposure = args->number("exposure", 0.0f, -20.0f, 20.0f);
  auto density = args->number("density-scale", 1.0f, 0.0f, 1000.0f);
  if (!density) return fail(density.error());
  auto threads = args->integer("threads", 0, 0, 256);
  for (const Error* e : {size.ok() ? nullptr : &size.error(), spp.ok() ? nullptr : &spp.error(),
                         yaw.ok() ? nullptr : &yaw.error(), pitch.ok() ? nullptr : &pitch.error(),
                         distance.ok() ? nullptr : &distance.error(), iod.ok() ? nullptr : &iod.error(),
                         seed.ok() ? nullptr : &seed.error(), exposure.ok() ? nullptr : &exposure.error(),
                         threads.ok() ? nullptr : &threads.error()})
    if (e) return fail(*e);
  const std::string stereo = args->text("stereo").value_or("none");
  if (stereo != "none" && stereo != "pair" && stereo != "cross" && stereo != "anaglyph" && stereo != "all")
    return fail(args->error("stereo", "expects none, pair, cross, anaglyph or all, got '" + stereo + "'"));

  if (const auto coat = args->text("coat")) {
    auto description = read_nashiji(*coat);
    if (!description) return fail(description.error());
    auto panel = nashiji_panel(*description);
    if (!panel) return fail(Error{*coat + ": panel.motif_brdf: " + panel.error().message});
    scene.panel = std::move(panel).value();
  }
  // --seed overrides a coat read from a file only when given; the built-in pieces take it (default 1) always.
  const bool from_file = args->text("coat") || args->text("exhibit");
  if (!from_file || args->text("seed")) {
    scene.panel.coat.seed = static_cast<std::uint64_t>(*seed);
    for (NashijiSurface& s : scene.surfaces) s.coat.seed = static_cast<std::uint64_t>(*seed);
  }
  for (NashijiLayer& layer : scene.panel.coat.layers) layer.density_per_m2 *= *density;
  for (NashijiSurface& s : scene.surfaces)
    for (NashijiLayer& layer : s.coat.layers) layer.density_per_m2 *= *density;
  NashijiOptions options;
  options.spp = *spp;
  options.exact_flakes = args->flag("exact-flakes");
  ThreadPool pool(static_cast<unsigned>(*threads));
  const auto start = std::chrono::steady_clock::now();
  auto tracer = make_nashiji_tracer(scene, options, pool);
  if (!tracer) return fail(Error{"urushi nashiji: " + tracer.error().message});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const int w = size->x, h = size->y;
  const glm::mat4 view = nashiji_view(scene, *yaw, *pitch, *distance);
  const float near = std::max(0.005f, *distance * 0.2f), far = *distance * 4.0f + 1.0f;
  const ToneMapper tone(*exposure, ToneCurve::kAces);
  const bool pair = stereo != "none";
  const std::size_t tiles_per_eye = static_cast<std::size_t>((w + kRayTileSize - 1) / kRayTileSize) *
                                    static_cast<std::size_t>((h + kRayTileSize - 1) / kRayTileSize);
  Progress progress("tracing", tiles_per_eye * (pair ? 2 : 1));
  auto advance = [&](std::size_t, std::size_t) { progress.advance(); };
  const auto trace_start = std::chrono::steady_clock::now();
  std::vector<ImageRgbaF> eyes;
  if (!pair) {
    const glm::mat4 projection = glm::perspective(glm::radians(scene.fov_deg), float(w) / float(h), near, far);
    eyes.push_back((*tracer)->render(view, projection, w, h, pool, advance));
  } else {
    StereoRig rig;
    rig.interocular_m = *iod;
    rig.convergence_m = *distance;
    const auto [left, right] = stereo_views(view, scene.fov_deg, float(w) / float(h), near, far, rig);
    eyes.push_back((*tracer)->render(left.view, left.projection, w, h, pool, advance));
    eyes.push_back((*tracer)->render(right.view, right.projection, w, h, pool, advance));
  }
  const double trace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - trace_start).count();

  std::vector<std::pair<fs::path, ImageRgba8>> pictures;
  const fs::path base(*out);
  auto named = [&](const std::string& suffix) {
    return base.parent_path() / (base.stem().string() + "-" + suffix + base.extension().string());
  };
  if (exr) {
    ImageRgbaF both(w * static_cast<int>(eyes.size()), h);
    for (std::size_t e = 0; e < eyes.size(); ++e)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) both.at(static_cast<int>(e) * w + x, y) = eyes[e].at(x, y);
    if (Status s = write_exr(base, both, ExrPixelType::Float); !s) return fail(s.error());
  } else {
    const ImageRgba8 left = tone_map(eyes[0], tone);
    if (!pair) {
      pictures.push_back({base, left});
    } else {
      const ImageRgba8 right = tone_map(eyes[1], tone);
      if (stereo == "pair") pictures.push_back({base, side_by_side(left, right, false)});
      if (stereo == "cross") pictures.push_back({base, side_by_side(left, right, true)});
      if (stereo == "anaglyph") pictures.push_back({base, anaglyph(left, right)});
      if (stereo == "all") {
        pictures.push_back({named("parallel"), side_by_side(left, right, false)});
        pictures.push_back({named("cross"), side_by_side(left, right, true)});
        pictures.push_back({named("anaglyph"), anaglyph(left, right)});
      }
    }
  }
  for (const auto& [path, picture] : pictures)
    if (Status s = write_png(path, picture); !s) return fail(s.error());
  std::fprintf(stderr, "urushi nashiji: wrote %s (%dx%d%s, %d spp, %zu flakes in %.1f MB, flakes %.2f s, traced %.2f s, %u threads)\n",
               stereo == "all" ? named("*").string().c_str() : out->c_str(), w, h, pair ? " per eye" : "", *spp,
               (*tracer)->flake_count(), (*tracer)->memory_bytes() / 1e6, build_s, trace_s, pool.size());
  return 0;
}

}  // namespace urushi::cli
