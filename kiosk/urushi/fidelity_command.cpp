#include "kiosk/urushi/fidelity_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/image/colour.h"
#include "core/image/png.h"
#include "core/raytrace/makie_tracer.h"
#include "core/render/exhibit_renderer.h"
#include "kiosk/common/budgets.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/urushi/exhibit_view.h"
#include "kiosk/urushi/fidelity.h"
#include "kiosk/urushi/progress.h"

namespace urushi::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: urushi fidelity [--exhibit FILE|builtin] [options] --out DIR\n"
    "\n"
    "Renders an exhibit both ways at one pose and lighting: as the kiosk draws it (sphere maps, per-vertex\n"
    "texgen, Gouraud urushi, no shadows: paper section 4.3) and ray traced per pixel (`urushi trace`), and\n"
    "measures the kiosk against the truth: CIEDE2000 per pixel inside the pieces, on the metal (p > 0.5) and on\n"
    "the lacquer. Writes DIR/kiosk.png, DIR/traced.png, DIR/delta_e.png (the heat map), DIR/fidelity.png (all\n"
    "three side by side, with a colour bar and the numbers) and DIR/fidelity.json; prints the numbers on one line.\n"
    "\n"
    "  --exhibit FILE|builtin  the exhibit (default builtin)\n"
    "  --quality LEVEL       the kiosk's picture at low, medium or high instead of the exhibit's quality.level\n"
    "  --yaw DEG, --pitch DEG, --distance M, --light-yaw DEG, --light-pitch DEG   the pose (default: home)\n"
    "  --lights TEXT, --room-lights TEXT   replace the exhibit's lights, fixed to the camera or to the room\n"
    "                        (see `urushi trace --help`)\n"
    "  --environment FILE|gallery|studio|none   the room's light: an equirectangular OpenEXR (2:1, +y up) or a\n"
    "                        built-in room, in place of the exhibit's (docs/exhibit.md, \"environment\")\n"
    "  --environment-rotation DEG, --environment-intensity X   turn it about +y, scale it\n"
    "  --size WxH            picture size (default 640x360)\n"
    "  --spp N               the tracer's samples per pixel (default 16)\n"
    "  --sphere-map-size N   the kiosk's sphere maps (default 256)\n"
    "  --kiosk-supersample N render the kiosk's frame N x N times larger and average it down (default 1): the\n"
    "                        kiosk without its texture filtering and aliasing\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --memory-budget-mb N  refuse a --size whose buffers need more memory than this (default 4096)\n"
    "  --out DIR             the folder to write into (created if missing)\n";

ImageRgba8 downsample(const ImageRgba8& image, int n) {
  ImageRgba8 out(image.width() / n, image.height() / n);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      glm::vec3 sum(0.0f);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Rgba8 c = image.at(n * x + i, n * y + j);
          sum += glm::vec3(srgb8_to_linear(c.r), srgb8_to_linear(c.g), srgb8_to_linear(c.b));
        }
      sum /= static_cast<float>(n * n);
      out.at(x, y) = {linear_to_srgb8(sum.r), linear_to_srgb8(sum.g), linear_to_srgb8(sum.b), 255};
    }
  return out;
}

nlohmann::json to_json(const DeltaEStats& s) {
  return {{"pixels", s.pixels}, {"mean", s.mean}, {"p99", s.p99}, {"max", s.max}, {"share_over_5", s.share_over}};
}

// The kiosk's frame as the kiosk draws it; with `supersample` n > 1 the same frame n² times larger, averaged
// down in linear light: the kiosk without its texture filtering and aliasing, to tell those apart from the
// approximations of the model.
Result<ImageRgba8> kiosk_frame(const ExhibitScene& scene, const Pose& pose, const SceneView& view, glm::ivec2 size,
                               int map_size, int supersample, ThreadPool& pool) {
  const int w = size.x, h = size.y;
  const RenderLook look = scene.look(pose, view);
  ExhibitRenderer renderer(pool, map_size, scene.coat());
  const std::vector<RenderPiece> pieces = scene.pieces(pose);
  const std::vector<SphereLight> lights = scene.lights(pose, view);
  if (Status s = validate_lights(lights); !s) return Error{"urushi fidelity: " + s.error().message};
  ImageRgba8 frame;
  const int n = supersample;
  if (n == 1) {
    renderer.render(pieces, lights, view.view, view.projection, look, w, h, frame);
    return frame;
  }
  ImageRgba8 large;
  const SceneView large_view = scene.view(pose, n * w, n * h);
  renderer.render(pieces, scene.lights(pose, large_view), large_view.view, large_view.projection, look, n * w, n * h,
                  large);
  return downsample(large, n);
}

// The tracer's picture of the same view, tone-mapped as the kiosk's screen shows it, and the surface each pixel
// centre sees (metal or lacquer, for the measure).
struct TracedTruth {
  ImageRgba8 picture;
  ImageRgbaF surface;
  double seconds = 0;
};

Result<TracedTruth> trace_truth(const ExhibitScene& scene, const Pose& pose, const SceneView& view, glm::ivec2 size,
                                const TraceOptions& trace, ThreadPool& pool) {
  const int w = size.x, h = size.y;
  const auto start = std::chrono::steady_clock::now();
  auto tracer = MakieTracer::make(scene.trace_scene(pose, view), pool);
  if (!tracer) return Error{"urushi fidelity: " + tracer.error().message};
  ImageRgbaF radiance;
  {
    const std::size_t tiles = static_cast<std::size_t>((w + kRayTileSize - 1) / kRayTileSize) *
                              static_cast<std::size_t>((h + kRayTileSize - 1) / kRayTileSize);
    Progress progress("tracing", tiles);
    radiance = (*tracer)->render(view.view, view.projection, w, h, trace, pool,
                                 [&](std::size_t, std::size_t) { progress.advance(); });
  }
  TracedTruth t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.picture = tone_map(radiance, scene.look().tone);
  t.surface = (*tracer)->surface_at_pixel_centres(view.view, view.projection, w, h, pool);
  return t;
}

// What was measured and how, for fidelity.json (urushi-fidelity 1).
nlohmann::json fidelity_json(const Args& args, const Pose& pose, glm::ivec2 size, const TraceOptions& trace,
                             int map_size, int supersample, const FidelityReport& report, double trace_s) {
  nlohmann::json doc;
  doc["format"] = "urushi-fidelity 1";
  doc["exhibit"] = args.text("exhibit").value_or("builtin");
  doc["pose"] = {{"yaw", pose.yaw},
                 {"pitch", pose.pitch},
                 {"distance", pose.distance},
                 {"light_yaw", pose.light_yaw},
                 {"light_pitch", pose.light_pitch}};
  if (auto lights = args.text("lights")) doc["lights"] = *lights;
  if (auto lights = args.text("room-lights")) doc["room_lights"] = *lights;
  doc["size"] = {size.x, size.y};
  doc["spp"] = trace.spp;
  doc["tracer"] = {{"shadows", trace.shadows},
                   {"coat_transmission", trace.coat_transmission},
                   {"distant_lights", trace.distant_lights},
                   {"sphere_map_shading", trace.sphere_map_shading}};
  doc["sphere_map_size"] = map_size;
  doc["kiosk_supersample"] = supersample;
  doc["delta_e"] = {
      {"metal", to_json(report.metal)}, {"lacquer", to_json(report.lacquer)}, {"all", to_json(report.all)}};
  doc["trace_seconds"] = trace_s;
  return doc;
}

}  // namespace

int run_fidelity(const std::vector<std::string>& argv) {
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    std::fputs(
        "Give the tracer the kiosk's approximations, one by one: what is left of the difference is what the\n"
        "others cost.\n",
        stdout);
    std::fputs(kTraceFlagsUsage, stdout);
    return 0;
  }
  std::set<std::string> options = {"size",    "spp", "sphere-map-size",  "kiosk-supersample",
                                   "threads", "out", "memory-budget-mb", "quality"};
  options.insert(exhibit_view_option_names().begin(), exhibit_view_option_names().end());
  auto args = Args::parse("urushi fidelity", argv, options, trace_flag_names());
  if (!args) return fail(args.error());
  const auto out = args->text("out");
  if (!out) return fail(Error{"urushi fidelity: --out DIR is required"});
  // Said before the trace, which may take minutes, rather than after it.
  for (const char* name : {"kiosk.png", "traced.png", "delta_e.png", "fidelity.png", "fidelity.json"})
    if (Result<fs::path> at = output_destination(fs::path(*out) / name); !at) return fail(at.error());
  auto size = args->size("size", {640, 360}, 8192);
  if (!size) return fail(size.error());
  auto map_size = args->integer("sphere-map-size", KioskSettings{}.sphere_map_size, 32, 4096);
  if (!map_size) return fail(map_size.error());
  auto supersample = args->integer("kiosk-supersample", 1, 1, 4);
  if (!supersample) return fail(supersample.error());
  auto threads = args->integer("threads", 0, 0, 256);
  if (!threads) return fail(threads.error());
  auto budget = output_budget_option(*args);
  if (!budget) return fail(budget.error());
  if (Status s = check_output_memory("urushi fidelity", size->x, size->y, kFidelityBytesPerPixel, *budget, *supersample,
                                     kFidelitySupersampleBytes);
      !s)
    return fail(s.error());
  ThreadPool pool(static_cast<unsigned>(*threads));
  auto scene = load_exhibit_scene(*args, pool);
  if (!scene) return fail(scene.error());
  auto pose = read_pose(*args, **scene);
  if (!pose) return fail(pose.error());
  const SceneView view = (*scene)->view(*pose, size->x, size->y);

  auto kiosk = kiosk_frame(**scene, *pose, view, *size, *map_size, *supersample, pool);
  if (!kiosk) return fail(kiosk.error());
  auto trace = read_trace_options(*args);
  if (!trace) return fail(trace.error());
  auto traced = trace_truth(**scene, *pose, view, *size, *trace, pool);
  if (!traced) return fail(traced.error());
  const FidelityReport report = measure_fidelity(*kiosk, traced->picture, traced->surface);

  const fs::path dir(*out);
  std::error_code ec;
  const bool created = fs::create_directories(dir, ec);
  if (ec) return fail(error_at(dir.string(), "cannot create the folder: " + ec.message()));
  const std::string title = "ray traced, " + std::to_string(trace->spp) + " spp" + approximations_named(*trace);
  const std::string json =
      fidelity_json(*args, *pose, *size, *trace, *map_size, *supersample, report, traced->seconds).dump(2) + "\n";
  // The five files appear together or not at all, and a folder made for them goes when they do not come.
  auto write_all = [&]() -> Status {
    AtomicFileSet files;
    for (const auto& [name, picture] : {std::pair<const char*, ImageRgba8>{"kiosk.png", *kiosk},
                                        {"traced.png", traced->picture},
                                        {"delta_e.png", delta_e_heat_map(report, size->x, size->y)},
                                        {"fidelity.png", fidelity_picture(*kiosk, traced->picture, report, title)}})
      if (Status s = files.write(dir / name, [&](const fs::path& at) { return write_png(at, picture); }); !s) return s;
    const auto bytes = std::as_bytes(std::span(json.data(), json.size()));
    if (Status s =
            files.write(dir / "fidelity.json", [&](const fs::path& at) { return write_file_atomically(at, bytes); });
        !s)
      return s;
    return files.commit();
  };
  if (Status s = write_all(); !s) {
    if (created) fs::remove(dir, ec);
    return fail(s.error());
  }
  std::printf("%s\n", summary_line(report).c_str());
  std::fprintf(stderr,
               "urushi fidelity: wrote %s/{kiosk,traced,delta_e,fidelity}.png and fidelity.json (traced in %.2f s)\n",
               dir.string().c_str(), traced->seconds);
  return 0;
}

}  // namespace urushi::cli
