#include "kiosk/urushi/spheremap_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "core/brdf/brdf_source.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/spheremap/fast_spheremap.h"
#include "core/spheremap/reference.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"

namespace urushi::cli {
namespace {

constexpr const char* kUsage =
    "usage: urushi spheremap [options] --out FILE.exr|FILE.png\n"
    "\n"
    "The sphere map of a BRDF under lights (paper section 3.2): the orthographic picture of a sphere with that\n"
    "finish, as GL_SPHERE_MAP texgen looks it up. Per pixel by default (the reference); with --fast by the\n"
    "paper's fast re-calculation (section 3.3): an adaptive mesh per light, shaded at its vertices only,\n"
    "Gouraud-interpolated by the rasterizer and added up light by light.\n"
    "\n"
    "  --brdf SPEC           preset name, specular-frame table file or MERL file (default gold-metallic-paint)\n"
    "  --lights TEXT         lights separated by ';', each 'directional X,Y,Z' or 'point X,Y,Z' followed by\n"
    "                        optional 'colour R,G,B', 'intensity I' and (point) 'falloff KC,KL,KQ'; eye space,\n"
    "                        +z towards the viewer (default: 'directional 0.4,0.5,0.8 intensity 3')\n"
    "  --spread N            instead of --lights: N directional lights spread over the sphere, intensity 3/N each\n"
    "  --size N              map size in pixels (default 256)\n"
    "  --fast                the fast path of section 3.3\n"
    "  --path auto|shared|per-light   the fast path's meshes: one disc mesh for every light's smooth part plus a\n"
    "                        small mesh round each highlight (shared), or every light's whole mesh (per-light);\n"
    "                        auto shares from two lights on, for BRDFs whose lobe ends (default auto)\n"
    "  --rings N, --edge D, --min-segments N   the fast path's mesh: rings of constant angle to the highlight,\n"
    "                        target spacing along a ring (disc units) and the fewest vertices on one\n"
    "  --mesh-overlay FILE   with --fast: a PNG of the map with each light's mesh drawn over it\n"
    "  --compare             with --fast: also render the reference and print the fast path's error\n"
    "  --exposure EV         PNG output: radiance x 2^EV before sRGB encoding (default: the peak maps to white)\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --memory-budget-mb N  refuse a --size whose buffers need more memory than this (default 4096)\n"
    "  --frames N            render N timed maps and print median_ms=... (after --warmup K untimed ones)\n"
    "  --out FILE            .exr (linear float radiance) or .png\n";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(b)) == a;
         });
}

Result<glm::vec3> parse_triple(const std::string& text, const std::string& where) {
  glm::vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !in.eof() || !std::isfinite(v.x) ||
      !std::isfinite(v.y) || !std::isfinite(v.z))
    return error_at(where, "expected three numbers X,Y,Z, got '" + text + "'");
  return v;
}

}  // namespace

Result<std::vector<SphereLight>> parse_light_list(const std::string& text) {
  std::vector<SphereLight> lights;
  std::stringstream all(text);
  std::string one;
  while (std::getline(all, one, ';')) {
    std::istringstream words(one);
    std::string kind;
    if (!(words >> kind)) continue;
    const std::string where = "light " + std::to_string(lights.size() + 1);
    SphereLight light;
    if (kind == "directional")
      light.kind = SphereLight::Kind::kDirectional;
    else if (kind == "point")
      light.kind = SphereLight::Kind::kPoint;
    else
      return error_at(where, "expected 'directional' or 'point', got '" + kind + "'");
    std::string where_to;
    if (!(words >> where_to)) return error_at(where, "missing X,Y,Z after '" + kind + "'");
    auto v = parse_triple(where_to, where);
    if (!v) return v.error();
    (light.kind == SphereLight::Kind::kDirectional ? light.direction : light.position) = *v;
    std::string key, value;
    while (words >> key) {
      if (!(words >> value)) return error_at(where, "missing a value after '" + key + "'");
      if (key == "colour" || key == "color" || (key == "falloff" && light.kind == SphereLight::Kind::kPoint)) {
        auto t = parse_triple(value, where + " " + key);
        if (!t) return t.error();
        (key == "falloff" ? light.falloff : light.colour) = *t;
      } else if (key == "intensity") {
        char* end = nullptr;
        light.intensity = std::strtof(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0') return error_at(where, "intensity '" + value + "' is not a number");
      } else {
        return error_at(where, "unknown setting '" + key + "' (colour, intensity, falloff for point lights)");
      }
    }
    lights.push_back(light);
  }
  if (lights.empty()) return Error{"no lights given"};
  return lights;
}

Result<std::vector<SphereLight>> parse_lights(const std::string& text) {
  auto lights = parse_light_list(text);
  if (!lights) return lights.error();
  if (Status s = validate_lights(*lights); !s) return s.error();
  return lights;
}

namespace {

// What `urushi spheremap` was asked for, checked, with the BRDF loaded and the lights read.
struct SpheremapOptions {
  bool fast = false, compare = false;
  std::string out, overlay;
  int size = 256, threads = 0, frames = 0, warmup = 0;
  BrdfPtr brdf;
  std::vector<SphereLight> lights;
  SphereMapMeshOptions mesh;
};

Result<SpheremapOptions> read_spheremap_options(const std::string& command, const Args& args) {
  SpheremapOptions o;
  o.fast = args.flag("fast");
  o.compare = args.flag("compare");
  o.out = args.text("out").value_or("");
  o.overlay = args.text("mesh-overlay").value_or("");
  auto size = args.integer("size", 256, 1, kMaxSphereMapSize);
  auto threads = args.integer("threads", 0, 0, 256);
  auto frames = args.integer("frames", 0, 0, 100000);
  auto warmup = args.integer("warmup", 0, 0, 100000);
  auto spread = args.integer("spread", 0, 0, 1000);
  auto rings = args.integer("rings", SphereMapMeshOptions{}.rings, 1, 1000);
  auto min_segments = args.integer("min-segments", SphereMapMeshOptions{}.min_segments, 3, 10000);
  auto edge = args.number("edge", SphereMapMeshOptions{}.edge, 1e-3f, 2.0f);
  for (const Error* e : {size.ok() ? nullptr : &size.error(), threads.ok() ? nullptr : &threads.error(),
                         frames.ok() ? nullptr : &frames.error(), warmup.ok() ? nullptr : &warmup.error(),
                         spread.ok() ? nullptr : &spread.error(), rings.ok() ? nullptr : &rings.error(),
                         min_segments.ok() ? nullptr : &min_segments.error(), edge.ok() ? nullptr : &edge.error()})
    if (e) return *e;
  o.size = *size;
  o.threads = *threads;
  o.frames = *frames;
  o.warmup = *warmup;
  if (o.out.empty() && o.frames == 0 && !o.compare) return Error{command + ": --out FILE is required"};
  if (!o.out.empty() && !ends_with(o.out, ".exr") && !ends_with(o.out, ".png"))
    return args.error("out", "'" + o.out + "' must end in .exr or .png");
  if (!o.overlay.empty() && !o.fast) return args.error("mesh-overlay", "needs --fast (the mesh is the fast path's)");
  if (o.compare && !o.fast) return args.error("compare", "needs --fast");

  auto brdf = load_brdf(args.text("brdf").value_or("gold-metallic-paint"));
  if (!brdf) return error_at(command + ": --brdf", brdf.error().message);
  o.brdf = *brdf;
  if (*spread > 0) {
    if (args.text("lights")) return args.error("spread", "give either --lights or --spread");
    o.lights = spread_lights(*spread);
  } else {
    auto parsed = parse_lights(args.text("lights").value_or("directional 0.4,0.5,0.8 intensity 3"));
    if (!parsed) return error_at(command + ": --lights", parsed.error().message);
    o.lights = std::move(*parsed);
  }
  o.mesh.rings = *rings;
  o.mesh.edge = *edge;
  o.mesh.min_segments = *min_segments;
  if (auto path = args.text("path")) {
    if (*path == "auto")
      o.mesh.path = SphereMapMeshOptions::Path::kAuto;
    else if (*path == "shared")
      o.mesh.path = SphereMapMeshOptions::Path::kShared;
    else if (*path == "per-light")
      o.mesh.path = SphereMapMeshOptions::Path::kPerLight;
    else
      return args.error("path", "expects auto, shared or per-light, got '" + *path + "'");
  }
  return o;
}

// The map, by the fast path or per pixel, after the warm-up renders and timed --frames times (at least once);
// the median time in ms, printed as median_ms=... with --frames.
double render_timed(const SpheremapOptions& o, FastSphereMap& fast_map, ImageRgbaF& map, ThreadPool& pool) {
  Framebuffer target(o.size, o.size, Framebuffer::Format::kRgbaF);
  auto render = [&] {
    if (o.fast)
      fast_map.render(*o.brdf, o.lights, target);
    else
      map = render_reference_sphere_map(*o.brdf, o.lights, o.size, pool);
  };
  // A first render measures the BRDF's lobe and grows every buffer; --compare's one timed render comes after it.
  const int warmups = o.warmup > 0 || o.frames > 0 || !o.compare ? o.warmup : 1;
  for (int i = 0; i < warmups; ++i) render();
  std::vector<double> times;
  for (int i = 0; i < std::max(1, o.frames); ++i) {
    const auto start = std::chrono::steady_clock::now();
    render();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  const double median =
      times.size() % 2 ? times[times.size() / 2] : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  if (o.frames > 0) std::printf("median_ms=%.3f\n", median);
  if (o.fast) map = FastSphereMap::image(target);
  return median;
}

// --compare: the per-pixel reference's time and the fast map's error against it, and the meshes' size.
void print_comparison(const SpheremapOptions& o, const FastSphereMap& fast_map, const ImageRgbaF& map, double fast_ms,
                      ThreadPool& pool) {
  const auto start = std::chrono::steady_clock::now();
  const ImageRgbaF reference = render_reference_sphere_map(*o.brdf, o.lights, o.size, pool);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const SphereMapError e = compare_sphere_maps(reference, map);
  std::size_t vertices = 0, triangles = 0;
  for (const LightMesh& m : fast_map.meshes()) {
    vertices += m.positions.size();
    triangles += m.triangles.size();
  }
  std::printf("fast_ms=%.3f reference_ms=%.3f rms=%.5f max=%.5f max_in_highlight=%.5f vertices=%zu triangles=%zu\n",
              fast_ms, ms, e.rms, e.max, e.max_in_highlight, vertices, triangles);
}

}  // namespace

int run_spheremap(const std::vector<std::string>& argv) {
  const std::string command = "urushi spheremap";
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto args = Args::parse(command, argv,
                          {"brdf", "lights", "spread", "size", "rings", "edge", "min-segments", "path", "mesh-overlay",
                           "exposure", "threads", "frames", "warmup", "out", "memory-budget-mb"},
                          {"fast", "compare"});
  if (!args) return fail(args.error());
  auto options = read_spheremap_options(command, *args);
  if (!options) return fail(options.error());
  const SpheremapOptions& o = *options;
  auto budget = output_budget_option(*args);
  if (!budget) return fail(budget.error());
  if (Status s = check_output_memory(command, o.size, o.size, kSphereMapBytesPerPixel, *budget); !s)
    return fail(s.error());

  ThreadPool pool(static_cast<unsigned>(o.threads));
  FastSphereMap fast_map(pool, o.mesh);
  ImageRgbaF map;
  const double median = render_timed(o, fast_map, map, pool);
  if (o.compare) print_comparison(o, fast_map, map, median, pool);

  auto exposure = args->number("exposure", -std::log2(std::max(peak_luminance(map), 1e-20f)), -64.0f, 64.0f);
  if (!exposure) return fail(exposure.error());
  AtomicFileSet files;  // the map and its mesh overlay: all or nothing
  if (!o.overlay.empty()) {
    const ImageRgba8 overlay = draw_mesh_overlay(sphere_map_picture(map, *exposure), fast_map.meshes());
    if (Status s = files.write(o.overlay, [&](const std::filesystem::path& at) { return write_png(at, overlay); }); !s)
      return fail(s.error());
  }
  if (!o.out.empty()) {
    Status s = files.write(o.out, [&](const std::filesystem::path& at) {
      return ends_with(o.out, ".exr") ? write_exr(at, map) : write_png(at, sphere_map_picture(map, *exposure));
    });
    if (!s) return fail(s.error());
  }
  if (Status s = files.commit(); !s) return fail(s.error());
  if (!o.out.empty())
    std::fprintf(stderr, "%s: wrote %s (%dx%d, %zu lights, %s, %.2f ms, %u threads)\n", command.c_str(), o.out.c_str(),
                 o.size, o.size, o.lights.size(), o.fast ? "fast" : "reference", median, pool.size());
  return 0;
}

}  // namespace urushi::cli
