// nashiji_measure: issue 8's measurements of the nashiji tracer, printed as Markdown tables.
//
//  1. Depth: flakes at known depths under a 1 mm clear coat, triangulated from a stereo pair's sparkles against
//     the apparent depth refraction gives (depth_rig.h says how; tests/nashiji/depth_test.cpp asserts on it).
//  3. Platelet against exact flakes: the built-in lid at the kiosk's 640×480, the same flakes traced as thin
//     platelets and as superellipsoids, tone-mapped as `urushi nashiji` does (ACES, exposure 0), compared by
//     CIEDE2000 per pixel; the pixels are sorted by what their centre's refracted ray meets in each field (the
//     same flake in both, a flake in one only — the outline, where the superellipsoid's rounded rim and the
//     platelet's outline part — another flake, or the ground in both), at the home pose and at a grazing one.
//
// usage: nashiji_measure [--threads N] [--only depth|exact] [--out DIR]
//   (DIR: the renders of 3 and their ΔE maps as PNGs)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include "core/image/colour_difference.h"
#include "core/image/png.h"
#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/distribution.h"
#include "core/render/tone_map.h"
#include "tools/nashiji/depth_rig.h"

namespace urushi {
namespace {

void depth_table(ThreadPool& pool) {
  std::printf("## 1. Apparent depth of flakes, measured by stereo triangulation\n\n");
  const depth_rig::Rig rig;
  std::printf(
      "Rig: one clear layer of %.1f mm, n = %.2f, no absorption; eyes %.0f mm apart, %.0f mm above the\n"
      "surface, looking straight down, converged on the surface; %d×%d pixels over %.0f mm (%.1f µm per\n"
      "pixel), %d spp; flat gold flakes of %.2f mm half-width, GGX α = %.1f; light %.0f° from the normal\n"
      "across the baseline. Expected = the refracted paths from both eyes to the flake's centre, triangulated\n"
      "(d/n · cos θ_air / cos θ_coat for a flake between the eyes); paraxial = d/n.\n\n",
      rig.coat_m * 1e3, rig.ior, rig.interocular_m * 1e3, rig.eye_height_m * 1e3, rig.size, rig.size, rig.field_m * 1e3,
      rig.field_m / rig.size * 1e6, rig.spp, rig.flake_half_width_m * 1e3, rig.flake_roughness, rig.light_tilt_deg);
  for (const double ior : {1.5, 1.0}) {
    depth_rig::Rig r = rig;
    r.ior = ior;
    const std::vector<double> depths = {0.01e-3, 0.1e-3, 0.3e-3, 0.6e-3, 0.9e-3};
    const auto results = depth_rig::measure(r, depths, pool);
    std::printf("n = %.1f%s\n\n", ior, ior == 1.0 ? " (control: no refraction, apparent = true depth)" : "");
    std::printf("| d (mm) | d/n (mm) | expected (mm) | measured (mm) | measured − expected (µm) | disparity (px) |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|\n");
    for (const depth_rig::Result& x : results) {
      if (!x.found) {
        std::printf("| %.2f | %.4f | %.4f | not seen | | |\n", x.depth_m * 1e3, x.paraxial_m * 1e3, x.exact_m * 1e3);
        continue;
      }
      std::printf("| %.2f | %.4f | %.4f | %.4f | %+.1f | %.3f |\n", x.depth_m * 1e3, x.paraxial_m * 1e3,
                  x.exact_m * 1e3, x.measured_m * 1e3, (x.measured_m - x.exact_m) * 1e6, x.disparity_px);
    }
    std::printf("\n");
  }
}

ImageRgba8 tone_map(const ImageRgbaF& radiance, const ToneMapper& tone) {  // as `urushi nashiji` does
  ImageRgba8 out(radiance.width(), radiance.height());
  const auto in = radiance.pixels();
  const auto px = out.pixels();
  for (std::size_t i = 0; i < in.size(); ++i) px[i] = {tone.code(in[i].r), tone.code(in[i].g), tone.code(in[i].b), 255};
  return out;
}

// What the pixel centre's ray meets inside the coat in each field (as NashijiTracer::shade refracts it).
// The same flake is split by the angle between the two fields' normals there: the platelet's is the flake's,
// the superellipsoid's turns over towards its rim (e1 = 0.2 rounds the profile's edge).
enum Class { kSameFlake, kSameFlakeRim, kOneOnly, kOtherFlake, kGround, kOff, kClasses };
const char* kClassNames[kClasses] = {"same flake, normals within 1°",
                                     "same flake, normals > 1° apart (rim)",
                                     "a flake in one only (outline)",
                                     "different flakes",
                                     "ground in both",
                                     "off the lid"};

std::vector<Class> classify(const NashijiScene& scene, const std::vector<Flake>& flakes, const glm::mat4& view,
                            const glm::mat4& projection, int w, int h) {
  std::vector<FlakeShape> shapes;
  for (const NashijiLayer& layer : scene.panel.coat.layers) shapes.push_back(layer.shape);
  const FlakeField platelet(flakes, shapes, false), exact(flakes, shapes, true);
  const glm::mat4 to_slab = glm::inverse(scene.panel.placement);
  const float top = static_cast<float>(coat_thickness_m(scene.panel.coat));
  const float n = static_cast<float>(scene.panel.coat.varnish.index_of_refraction);
  const RayCamera camera(view, projection, w, h);
  std::vector<Class> out(static_cast<std::size_t>(w) * h, kOff);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray room = camera.primary(x + 0.5f, y + 0.5f);
      const glm::vec3 o = glm::vec3(to_slab * glm::vec4(room.origin, 1.0f));
      const glm::vec3 d = glm::normalize(glm::mat3(to_slab) * room.direction);
      if (!(d.z < 0.0f)) continue;
      const glm::vec3 p = o + ((top - o.z) / d.z) * d;
      if (p.x < 0 || p.y < 0 || p.x > scene.panel.size_m.x || p.y > scene.panel.size_m.y) continue;
      const glm::vec3 in = glm::refract(d, glm::vec3(0, 0, 1), 1.0f / n);
      const float length = top / -in.z;
      FlakeFieldHit a, b;
      const bool ha = platelet.intersect(p, in, 0.0f, length, a), hb = exact.intersect(p, in, 0.0f, length, b);
      const bool rim = glm::dot(a.normal, b.normal) < std::cos(glm::radians(1.0f));
      const Class c = ha && hb   ? (a.flake == b.flake ? (rim ? kSameFlakeRim : kSameFlake) : kOtherFlake)
                      : ha != hb ? kOneOnly
                                 : kGround;
      out[static_cast<std::size_t>(h - 1 - y) * w + x] = c;  // top-down, as the pictures
    }
  return out;
}

void exact_table(ThreadPool& pool, const std::filesystem::path& out_dir) {
  std::printf("## 3. Platelet against exact (superellipsoid) flakes at 640×480\n\n");
  const NashijiScene scene = builtin_nashiji_scene();
  auto generated = flakes_of_rectangle(scene.panel.coat, scene.panel.size_m, kDefaultFlakeBudget, &pool);
  if (!generated) {
    std::fprintf(stderr, "nashiji_measure: %s\n", generated.error().message.c_str());
    return;
  }
  const std::vector<Flake>& flakes = generated->flakes;
  const int w = 640, h = 480;
  const ToneMapper tone(0.0f, ToneCurve::kAces);
  std::printf(
      "The built-in lid, %zu flakes, ACES tone curve at exposure 0 as `urushi nashiji`; ΔE00 per pixel.\n"
      "Shares are of the lid's pixels; seconds are one render on the pool. Classes by what the pixel centre's\n"
      "refracted ray meets in the platelet and the exact field.\n\n",
      flakes.size());
  std::printf(
      "| pose | spp | lid pixels | platelet s | exact s | mean ΔE | p99 ΔE | max ΔE | ΔE > 1 | ΔE > 2.3 | ΔE > 5 |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  struct Pose {
    const char* name;
    float pitch;
  };
  std::vector<std::string> where;
  for (const Pose pose : {Pose{"home (pitch 55°)", scene.pitch_deg}, Pose{"grazing (pitch 15°)", 15.0f}}) {
    const glm::mat4 view = nashiji_view(scene, 0.0f, pose.pitch, scene.distance);
    const glm::mat4 projection =
        glm::perspective(glm::radians(scene.fov_deg), float(w) / h, std::max(0.005f, scene.distance * 0.2f),
                         scene.distance * 4.0f + 1.0f);
    for (const int spp : {1, 4}) {
      ImageRgba8 pictures[2];
      double seconds[2];
      std::vector<bool> on_lid;  // ΔE is summarised over the lid's pixels: the room around is the same in both
      for (int e = 0; e < 2; ++e) {
        NashijiOptions options;
        options.spp = spp;
        options.exact_flakes = e == 1;
        auto tracer = NashijiTracer::make_with_flakes(scene.panel, flakes, scene.lights, options);
        if (!tracer) {
          std::fprintf(stderr, "nashiji_measure: %s\n", tracer.error().message.c_str());
          return;
        }
        const auto start = std::chrono::steady_clock::now();
        const ImageRgbaF radiance = (*tracer)->render(view, projection, w, h, pool);
        seconds[e] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        pictures[e] = tone_map(radiance, tone);
        if (e == 0) {
          on_lid.clear();
          for (const RgbaF& c : radiance.pixels()) on_lid.push_back(c.a > 0.0f);
        }
      }
      const std::vector<float> de = ciede2000_map(pictures[0], pictures[1]);
      std::vector<float> sorted;
      for (std::size_t i = 0; i < de.size(); ++i)
        if (on_lid[i]) sorted.push_back(de[i]);
      std::sort(sorted.begin(), sorted.end());
      double mean = 0;
      std::size_t over[3] = {0, 0, 0};
      for (float v : sorted) {
        mean += v;
        over[0] += v > 1.0f;
        over[1] += v > 2.3f;
        over[2] += v > 5.0f;
      }
      const double count = static_cast<double>(sorted.size());
      std::printf("| %s | %d | %zu | %.2f | %.2f | %.3f | %.2f | %.1f | %.2f %% | %.2f %% | %.2f %% |\n", pose.name,
                  spp, sorted.size(), seconds[0], seconds[1], mean / count,
                  sorted[static_cast<std::size_t>(0.99 * count)], sorted.back(), 100.0 * over[0] / count,
                  100.0 * over[1] / count, 100.0 * over[2] / count);
      if (spp == 1) {
        // Where the differences are: the classes at spp 1 (one sample, at the centre the class is of).
        const std::vector<Class> classes = classify(scene, flakes, view, projection, w, h);
        std::size_t in_class[kClasses] = {}, differ[kClasses] = {};
        std::size_t total_differ = 0;
        for (std::size_t i = 0; i < de.size(); ++i) {
          ++in_class[classes[i]];
          if (de[i] > 2.3f) {
            ++differ[classes[i]];
            ++total_differ;
          }
        }
        std::string text = std::string("\n") + pose.name + ", spp 1 — pixels with ΔE > 2.3 by class:\n\n" +
                           "| class | pixels | of which ΔE > 2.3 | share of all ΔE > 2.3 |\n|---|---:|---:|---:|\n";
        for (int c = 0; c < kClasses; ++c) {
          char line[256];
          std::snprintf(line, sizeof line, "| %s | %zu | %zu (%.1f %%) | %.1f %% |\n", kClassNames[c], in_class[c],
                        differ[c], in_class[c] ? 100.0 * differ[c] / in_class[c] : 0.0,
                        total_differ ? 100.0 * differ[c] / total_differ : 0.0);
          text += line;
        }
        where.push_back(text);
        if (!out_dir.empty()) {
          const std::string stem = pose.pitch == scene.pitch_deg ? "home" : "grazing";
          ImageRgba8 map(w, h);
          for (std::size_t i = 0; i < de.size(); ++i) {
            const auto v = static_cast<std::uint8_t>(std::min(255.0f, de[i] * 25.5f));  // 10 ΔE = white
            map.pixels()[i] = {v, v, v, 255};
          }
          (void)write_png(out_dir / (stem + "-platelet.png"), pictures[0]);
          (void)write_png(out_dir / (stem + "-exact.png"), pictures[1]);
          (void)write_png(out_dir / (stem + "-de2000.png"), map);
        }
      }
    }
  }
  for (const std::string& s : where) std::printf("%s", s.c_str());
  std::printf("\n");
}

}  // namespace
}  // namespace urushi

int main(int argc, char** argv) {
  unsigned threads = 0;
  std::filesystem::path out_dir;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out_dir = argv[++i];
      std::filesystem::create_directories(out_dir);
    } else {
      std::fprintf(stderr, "usage: nashiji_measure [--threads N] [--only depth|exact] [--out DIR]\n");
      return 2;
    }
  }
  urushi::ThreadPool pool(threads);
  if (only.empty() || only == "depth") urushi::depth_table(pool);
  if (only.empty() || only == "exact") urushi::exact_table(pool, out_dir);
  return 0;
}
