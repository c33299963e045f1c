#include "kiosk/urushi/spheremap_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/base/thread_pool.h"
#include "core/brdf/brdf_source.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/spheremap/fast_spheremap.h"
#include "core/spheremap/reference.h"
#include "kiosk/common/args.h"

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
    "  --frames N            render N timed maps and print median_ms=... (after --warmup K untimed ones)\n"
    "  --out FILE            .exr (linear float radiance) or .png\n";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(b)) == a; });
}

Result<glm::vec3> parse_triple(const std::string& text, const std::string& where) {
  glm::vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !in.eof() ||
      !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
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
    if (kind == "directional") light.kind = SphereLight::Kind::kDirectional;
    else if (kind == "point") light.kind = SphereLight::Kind::kPoint;
    else return error_at(where, "expected 'directional' or 'point', got '" + kind + "'");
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

int run_spheremap(const std::vector<std::string>& argv) {
  const std::string command = "urushi spheremap";
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto args = Args::parse(command, argv,
                          {"brdf", "lights", "spread", "size", "rings", "edge", "min-segments", "path", "mesh-overlay",
                           "exposure", "threads", "frames", "warmup", "out"},
                          {"fast", "compare"});
  if (!args) return fail(args.error());
  const bool fast = args->flag("fast");
  const std::string out = args->text("out").value_or("");
  const std::string overlay = args->text("mesh-overlay").value_or("");
  auto size = args->integer("size", 256, 1, kMaxSphereMapSize);
  auto threads = args->integer("threads", 0, 0, 256);
  auto frames = args->integer("frames", 0, 0, 100000);
  auto warmup = args->integer("warmup", 0, 0, 100000);
  auto spread = args->integer("spread", 0, 0, 1000);
  auto rings = args->integer("rings", SphereMapMeshOptions{}.rings, 1, 1000);
  auto min_segments = args->integer("min-segments", SphereMapMeshOptions{}.min_segments, 3, 10000);
  auto edge = args->number("edge", SphereMapMeshOptions{}.edge, 1e-3f, 2.0f);
  for (const Error* e : {size.ok() ? nullptr : &size.error(), threads.ok() ? nullptr : &threads.error(),
                         frames.ok() ? nullptr : &frames.error(), warmup.ok() ? nullptr : &warmup.error(),
                         spread.ok() ? nullptr : &spread.error(), rings.ok() ? nullptr : &rings.error(),
                         min_segments.ok() ? nullptr : &min_segments.error(), edge.ok() ? nullptr : &edge.error()})
    if (e) return fail(*e);
  if (out.empty() && *frames == 0 && !args->flag("compare")) return fail(Error{command + ": --out FILE is required"});
  if (!out.empty() && !ends_with(out, ".exr") && !ends_with(out, ".png"))
    return fail(args->error("out", "'" + out + "' must end in .exr or .png"));
  if (!overlay.empty() && !fast) return fail(args->error("mesh-overlay", "needs --fast (the mesh is the fast path's)"));
  if (args->flag("compare") && !fast) return fail(args->error("compare", "needs --fast"));

  auto brdf = load_brdf(args->text("brdf").value_or("gold-metallic-paint"));
  if (!brdf) return fail(error_at(command + ": --brdf", brdf.error().message));
  std::vector<SphereLight> lights;
  if (*spread > 0) {
    if (args->text("lights")) return fail(args->error("spread", "give either --lights or --spread"));
    lights = spread_lights(*spread);
  } else {
    auto parsed = parse_lights(args->text("lights").value_or("directional 0.4,0.5,0.8 intensity 3"));
    if (!parsed) return fail(error_at(command + ": --lights", parsed.error().message));
    lights = std::move(*parsed);
  }

  ThreadPool pool(static_cast<unsigned>(*threads));
  SphereMapMeshOptions options;
  options.rings = *rings;
  options.edge = *edge;
  options.min_segments = *min_segments;
  if (auto path = args->text("path")) {
    if (*path == "auto") options.path = SphereMapMeshOptions::Path::kAuto;
    else if (*path == "shared") options.path = SphereMapMeshOptions::Path::kShared;
    else if (*path == "per-light") options.path = SphereMapMeshOptions::Path::kPerLight;
    else return fail(args->error("path", "expects auto, shared or per-light, got '" + *path + "'"));
  }
  FastSphereMap fast_map(pool, options);
  Framebuffer target(*size, *size, Framebuffer::Format::kRgbaF);
  ImageRgbaF map;
  auto render = [&] {
    if (fast) fast_map.render(**brdf, lights, target);
    else map = render_reference_sphere_map(**brdf, lights, *size, pool);
  };
  // A first render measures the BRDF's lobe and grows every buffer; --compare's one timed render comes after it.
  const int warmups = *warmup > 0 || *frames > 0 || !args->flag("compare") ? *warmup : 1;
  for (int i = 0; i < warmups; ++i) render();
  std::vector<double> times;
  for (int i = 0; i < std::max(1, *frames); ++i) {
    const auto start = std::chrono::steady_clock::now();
    render();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  const double median = times.size() % 2 ? times[times.size() / 2]
                                         : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  if (*frames > 0) std::printf("median_ms=%.3f\n", median);
  if (fast) map = FastSphereMap::image(target);

  if (args->flag("compare")) {
    const auto start = std::chrono::steady_clock::now();
    const ImageRgbaF reference = render_reference_sphere_map(**brdf, lights, *size, pool);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const SphereMapError e = compare_sphere_maps(reference, map);
    std::size_t vertices = 0, triangles = 0;
    for (const LightMesh& m : fast_map.meshes()) {
      vertices += m.positions.size();
      triangles += m.triangles.size();
    }
    std::printf("fast_ms=%.3f reference_ms=%.3f rms=%.5f max=%.5f max_in_highlight=%.5f vertices=%zu triangles=%zu\n",
                median, ms, e.rms, e.max, e.max_in_highlight, vertices, triangles);
  }

  auto exposure = args->number("exposure", -std::log2(std::max(peak_luminance(map), 1e-20f)), -64.0f, 64.0f);
  if (!exposure) return fail(exposure.error());
  if (!overlay.empty()) {
    if (Status s = write_png(overlay, draw_mesh_overlay(sphere_map_picture(map, *exposure), fast_map.meshes())); !s)
      return fail(s.error());
  }
  if (!out.empty()) {
    Status s = ends_with(out, ".exr") ? write_exr(out, map) : write_png(out, sphere_map_picture(map, *exposure));
    if (!s) return fail(s.error());
    std::fprintf(stderr, "%s: wrote %s (%dx%d, %zu lights, %s, %.2f ms, %u threads)\n", command.c_str(), out.c_str(),
                 *size, *size, lights.size(), fast ? "fast" : "reference", median, pool.size());
  }
  return 0;
}

}  // namespace urushi::cli
