#include "kiosk/urushi/trace_command.h"

#include <chrono>
#include <cstdio>

#include "core/base/atomic_file.h"
#include "core/brdf/brdf_source.h"
#include "core/image/colour.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/raytrace/makie_tracer.h"
#include "kiosk/common/budgets.h"
#include "kiosk/urushi/exhibit_view.h"
#include "kiosk/urushi/progress.h"
#include "kiosk/urushi/render_options.h"
#include "kiosk/urushi/spheremap_command.h"

namespace urushi::cli {
namespace {

constexpr const char* kUsage =
    "usage: urushi trace [--exhibit FILE|builtin] [options] --out FILE.png|FILE.exr\n"
    "\n"
    "Ray traces makie per pixel (paper sections 4.1 and 6): at each hit the texture's alpha p mixes the metal's\n"
    "BRDF, evaluated for the real light and view directions, with the coloured urushi as Lambert under the\n"
    "Fresnel clear coat, and the coat reflects the lights; shadow rays, point lights at their true distance, a\n"
    "local viewer, stratified supersampling. No sphere map: this is the truth the kiosk approximates\n"
    "(`urushi fidelity` compares the two).\n"
    "\n"
    "An exhibit (the kiosk's scene, pieces, lights, coat, exposure and tone curve):\n"
    "  --exhibit FILE|builtin  the exhibit file, or the built-in one\n"
    "  --yaw DEG             turn of the piece from home; --pitch DEG the camera's pitch; --distance M its\n"
    "                        distance; --light-yaw DEG, --light-pitch DEG the light gesture (default: home)\n"
    "  --lights TEXT         replace the exhibit's lights with these, in the camera's frame: 'directional\n"
    "                        X,Y,Z' or 'point X,Y,Z' (metres), each with optional 'colour R,G,B', 'intensity I',\n"
    "                        'falloff KC,KL,KQ', separated by ';'\n"
    "  --room-lights TEXT    the same, fixed to the room (+y up, the viewer's home side +z)\n"
    "  --environment FILE|gallery|studio|none   the room's light: an equirectangular OpenEXR (2:1, +y up) or a\n"
    "                        built-in room, in place of the exhibit's (docs/exhibit.md, \"environment\")\n"
    "  --environment-rotation DEG, --environment-intensity X   turn it about +y, scale it\n"
    "Or a mesh, with `urushi render`'s scene options:\n"
    "  --mesh FILE|NAME --texture FILE --eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG --yaw DEG --pitch DEG\n"
    "  --background R,G,B\n"
    "  --brdf SPEC           the metal: preset, specular-frame table or MERL file (default gold-metallic-paint)\n"
    "  --lights TEXT         as above, in eye space (default 'directional -0.45,0.6,0.65 intensity 3')\n"
    "Both:\n"
    "  --size WxH            picture size (default: the exhibit's frame size; 1280x720 for a mesh)\n"
    "  --spp N               samples per pixel, 1 to 4096: a jittered grid when N is a square (default 16)\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --memory-budget-mb N  refuse a --size whose buffers need more memory than this (default 4096)\n"
    "  --max-megapixels N    the largest --texture read, in megapixels (default 67)\n"
    "  --out FILE            .png (tone-mapped as the kiosk shows it) or .exr (linear radiance; alpha = coverage)\n";

bool is_exr(const std::string& path) {
  return path.size() >= 4 && (path.ends_with(".exr") || path.ends_with(".EXR"));
}

// The render scene's texture is an sRGB-encoded picture; the tracer wants linear reflectance, as the kiosk's.
Result<Texture> linear_copy(const Texture& srgb) {
  const Texture::Level& level = srgb.level(0);
  if (srgb.format() == Texture::Format::kRgbaF) {
    ImageRgbaF image(level.width, level.height);
    for (int y = 0; y < level.height; ++y)
      for (int x = 0; x < level.width; ++x)
        image.at(x, level.height - 1 - y) = level.texelsf[static_cast<std::size_t>(y) * level.width + x];
    return Texture::from_image(image, false, "texture");
  }
  ImageRgba8 image(level.width, level.height);
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x) {
      const std::uint32_t c = level.texels8[static_cast<std::size_t>(y) * level.width + x];
      image.at(x, level.height - 1 - y) = {static_cast<std::uint8_t>(c), static_cast<std::uint8_t>(c >> 8),
                                           static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 24)};
    }
  return Texture::from_image(to_rgba8(to_linear(image)), false, "texture");
}

struct Job {
  MakieScene scene;
  glm::mat4 view{1.0f}, projection{1.0f};
  int width = 0, height = 0;
  ToneMapper tone;
  // What the scene points into.
  std::unique_ptr<ExhibitScene> exhibit;
  std::unique_ptr<MakiePass> pass;
  Texture residual;
  BrdfPtr brdf;
};

TraceLight to_room(const SphereLight& s, const glm::mat4& eye_to_room) {
  TraceLight t;
  t.irradiance = s.colour * s.intensity;
  t.falloff = s.falloff;
  if (s.kind == SphereLight::Kind::kPoint) {
    t.kind = TraceLight::Kind::kPoint;
    t.position = glm::vec3(eye_to_room * glm::vec4(s.position, 1.0f));
  } else {
    t.direction = glm::normalize(glm::mat3(eye_to_room) * s.direction);
  }
  return t;
}

Status prepare_mesh_job(const Args& args, Job& job) {
  auto options = read_render_options(args);
  if (!options) return options.error();
  options->spheremap = "none";
  job.pass = std::make_unique<MakiePass>();
  if (Status s = prepare_makie_pass(*options, *job.pass); !s) return s;
  auto residual = linear_copy(job.pass->texture);
  if (!residual) return residual.error();
  job.residual = std::move(*residual);
  auto brdf = load_brdf(args.text("brdf").value_or("gold-metallic-paint"));
  if (!brdf) return args.error("brdf", brdf.error().message);
  job.brdf = *brdf;
  auto lights = parse_lights(args.text("lights").value_or("directional -0.45,0.6,0.65 intensity 3"));
  if (!lights) return args.error("lights", lights.error().message);
  job.view = job.pass->state.model_view;
  job.projection = job.pass->state.projection;
  job.width = job.pass->width;
  job.height = job.pass->height;
  const glm::mat4 eye_to_room = glm::inverse(job.view);
  for (const SphereLight& l : *lights) job.scene.lights.push_back(to_room(l, eye_to_room));
  job.scene.pieces.push_back({&job.pass->mesh, glm::mat4(1.0f), &job.residual, job.brdf.get()});
  const RgbaF bg = options->background;
  job.scene.background = {srgb_to_linear(bg.r), srgb_to_linear(bg.g), srgb_to_linear(bg.b), 1.0f};
  return {};
}

Status prepare_exhibit_job(const Args& args, ThreadPool& pool, Job& job) {
  for (const char* name : {"mesh", "texture", "eye", "target", "up", "fov", "background", "brdf"})
    if (args.text(name)) return args.error(name, "is a mesh option: the exhibit sets it");
  auto scene = load_exhibit_scene(args, pool);
  if (!scene) return scene.error();
  job.exhibit = std::move(*scene);
  auto pose = read_pose(args, *job.exhibit);
  if (!pose) return pose.error();
  const glm::ivec2 frame = job.exhibit->exhibit().kiosk.frame_size;
  auto size = args.size("size", frame, 8192);
  if (!size) return size.error();
  job.width = size->x;
  job.height = size->y;
  const SceneView view = job.exhibit->view(*pose, job.width, job.height);
  job.view = view.view;
  job.projection = view.projection;
  job.scene = job.exhibit->trace_scene(*pose, view);
  job.tone = job.exhibit->look().tone;
  return {};
}

}  // namespace

int run_trace(const std::vector<std::string>& argv) {
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    std::fputs("The kiosk's approximations, one by one (see `urushi fidelity`):\n", stdout);
    std::fputs(kTraceFlagsUsage, stdout);
    return 0;
  }
  std::set<std::string> options = {
      "mesh", "texture",          "size",          "eye", "target", "up", "fov", "background", "brdf", "spp", "threads",
      "out",  "memory-budget-mb", "max-megapixels"};
  options.insert(exhibit_view_option_names().begin(), exhibit_view_option_names().end());
  auto args = Args::parse("urushi trace", argv, options, trace_flag_names());
  if (!args) return fail(args.error());
  const auto out = args->text("out");
  if (!out) return fail(Error{"urushi trace: --out FILE is required"});
  if (!is_exr(*out) && !(out->ends_with(".png") || out->ends_with(".PNG")))
    return fail(args->error("out", "must end in .png or .exr, got '" + *out + "'"));
  // Said before the trace, which may take minutes, rather than after it.
  if (Result<std::filesystem::path> at = output_destination(*out); !at) return fail(at.error());
  auto threads = args->integer("threads", 0, 0, 256);
  if (!threads) return fail(threads.error());
  ThreadPool pool(static_cast<unsigned>(*threads));

  Job job;
  const bool exhibit_mode = args->text("exhibit").has_value();
  if (Status s = exhibit_mode ? prepare_exhibit_job(*args, pool, job) : prepare_mesh_job(*args, job); !s)
    return fail(s.error());
  auto budget = output_budget_option(*args);
  if (!budget) return fail(budget.error());
  if (Status s = check_output_memory("urushi trace", job.width, job.height, kTraceBytesPerPixel, *budget); !s)
    return fail(s.error());
  auto trace_options = read_trace_options(*args);
  if (!trace_options) return fail(trace_options.error());
  const TraceOptions trace = *trace_options;

  const auto start = std::chrono::steady_clock::now();
  auto tracer = MakieTracer::make(std::move(job.scene), pool);
  if (!tracer) return fail(Error{"urushi trace: " + tracer.error().message});
  ImageRgbaF radiance;
  {
    const std::size_t tiles = static_cast<std::size_t>((job.width + kRayTileSize - 1) / kRayTileSize) *
                              static_cast<std::size_t>((job.height + kRayTileSize - 1) / kRayTileSize);
    Progress progress("tracing", tiles);
    radiance = (*tracer)->render(job.view, job.projection, job.width, job.height, trace, pool,
                                 [&](std::size_t, std::size_t) { progress.advance(); });
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Status written =
      is_exr(*out) ? write_exr(*out, radiance, ExrPixelType::Float) : write_png(*out, tone_map(radiance, job.tone));
  if (!written) return fail(written.error());
  std::fprintf(stderr, "urushi trace: wrote %s (%dx%d, %d spp, %zu triangles, %.2f s, %u threads)\n", out->c_str(),
               job.width, job.height, trace.spp, (*tracer)->counts().triangles, seconds, pool.size());
  return 0;
}

}  // namespace urushi::cli
