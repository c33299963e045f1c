// The depth measurement of issue 8, shared by tests/nashiji/depth_test.cpp (which asserts on it) and
// nashiji_measure (which prints its table): nashiji flakes at known depths d under a clear coat, seen by a
// stereo pair looking straight down, each flake's sparkle located to a fraction of a pixel in both eyes and
// triangulated back into the room. The claim it tests is the paper's (§5, Fig. 7): glints under a refracting
// surface carry their depth, so the two eyes see each flake below the surface — at its apparent depth, ≈ d/n —
// not on the surface as a glint texture puts it.
//
// The rig. The panel's slab frame is the room (placement = identity): x, y along the surface, z up. One clear
// layer, no absorption, no varnish; flat gold flakes placed by hand along y, well apart (their disparities are
// along x, so each flake keeps its own band of rows in both eyes). The cyclopean eye is `eye_height_m` above the
// surface looking straight down; the eyes are `interocular_m` apart along x and converge on the surface
// (stereo_views), so surface marks have zero disparity. One directional light tilted in the y–z plane (across
// the baseline, so both eyes see it alike) lights the flakes, which are made rough (GGX α = 0.3) so that both
// eyes, 7° apart, see every flake bright; the top surface's mirror image of the light falls far outside both
// eyes' views.
//
// Measuring. Each flake's sparkle is the luminance above the picture's background (its median) about the
// brightest pixel of the flake's band of rows, weighted by luminance (16 samples per pixel, so the rim pixels
// count by their coverage and the centroid moves smoothly with the flake). The centroids' rays from the two eyes
// (RayCamera, the renderer's own cameras) are triangulated — the midpoint of their common perpendicular — and the depth
// is the surface height minus that point's height. Nothing of the rig's formulas (focal length, baseline, convergence)
// is used, so the triangulation is checked by the shallowest flake, which must come out at ≈ 0.
//
// The expectation. For each eye, the path from the eye to the flake's centre that refracts at the surface
// (Snell: sin θ_air = n sin θ_coat) is found by bisection on the crossing point; the two eyes' air rays are
// triangulated as the measured ones are. For an eye at horizontal distance s from the flake, that point lies at
// d · tan θ_coat / tan θ_air = (d/n) · cos θ_air / cos θ_coat below the surface — the paraxial d/n times a
// factor that is 0.995 at this rig's 7.3° (0.5 % shallower), so the paraxial value is printed beside it.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/nashiji/nashiji_tracer.h"
#include "core/nashiji/stereo.h"
#include "core/raytrace/camera.h"

namespace urushi::depth_rig {

struct Rig {
  double coat_m = 1.0e-3;  // one clear layer
  double ior = 1.5;
  float eye_height_m = 0.25f;  // cyclopean eye above the surface
  float interocular_m = 0.064f;
  float field_m = 8.0e-3f;  // the square of surface the pictures span
  int size = 256;           // pixels per side: 31 µm per pixel, a flake ≈ 6 pixels wide
  int spp = 16;
  float flake_half_width_m = 0.1e-3f;
  float flake_spacing_m = 1.2e-3f;  // along y, between neighbouring flakes
  float light_tilt_deg = 20.0f;     // from the normal, in the y–z plane
  float flake_roughness = 0.3f;
};

// The panel is 2 cm square; the pictures look at its centre.
inline constexpr float kPanelSide = 0.02f;
inline glm::vec2 centre() {
  return {kPanelSide / 2, kPanelSide / 2};
}

struct Result {
  double depth_m = 0;       // of the flake's centre below the surface
  double paraxial_m = 0;    // d / n
  double exact_m = 0;       // the refracted paths' triangulation
  double measured_m = 0;    // the sparkles' triangulation
  double disparity_px = 0;  // x_right − x_left of the centroids: > 0 behind the surface (uncrossed)
  double peak = 0;          // the sparkle's brightest luminance (left eye), for checking it was seen
  bool found = false;
};

inline NashijiPanel panel(const Rig& rig) {
  NashijiPanel p;
  p.size_m = {kPanelSide, kPanelSide};
  NashijiLayer layer;
  layer.thickness_m = rig.coat_m;
  layer.density_per_m2 = 0.0;
  layer.absorption_per_m = glm::vec3(0.0f);
  layer.index_of_refraction = rig.ior;
  p.coat.layers = {layer};
  p.coat.varnish.thickness_m = 0.0;
  p.coat.varnish.absorption_per_m = glm::vec3(0.0f);
  p.coat.varnish.index_of_refraction = rig.ior;
  return p;
}

inline std::vector<Flake> flakes(const Rig& rig, const std::vector<double>& depths) {
  std::vector<Flake> out;
  const float top = static_cast<float>(rig.coat_m);
  for (std::size_t k = 0; k < depths.size(); ++k) {
    Flake f;
    const float offset = (static_cast<float>(k) - 0.5f * static_cast<float>(depths.size() - 1)) * rig.flake_spacing_m;
    f.centre = glm::vec3(centre().x, centre().y + offset, top - static_cast<float>(depths[k]));
    f.half_axes = glm::vec3(rig.flake_half_width_m, rig.flake_half_width_m, 2e-6f);
    out.push_back(f);
  }
  return out;
}

inline glm::mat4 cyclopean_view(const Rig& rig) {
  const glm::vec3 target(centre(), static_cast<float>(rig.coat_m));
  return glm::lookAt(target + glm::vec3(0.0f, 0.0f, rig.eye_height_m), target, glm::vec3(0, 1, 0));
}

inline float fov_deg(const Rig& rig) {
  return glm::degrees(2.0f * std::atan(0.5f * rig.field_m / rig.eye_height_m));
}

// The midpoint of the common perpendicular of two lines (origins o, directions d).
inline glm::dvec3 triangulate(glm::dvec3 o1, glm::dvec3 d1, glm::dvec3 o2, glm::dvec3 d2) {
  const glm::dvec3 w = o1 - o2;
  const double a = glm::dot(d1, d1), b = glm::dot(d1, d2), c = glm::dot(d2, d2), d = glm::dot(d1, w),
               e = glm::dot(d2, w);
  const double den = a * c - b * b;
  const double s = (b * e - c * d) / den, t = (a * e - b * d) / den;
  return 0.5 * ((o1 + s * d1) + (o2 + t * d2));
}

// The air ray from `eye` that refracts at the surface z = top into a path reaching `flake`.
inline glm::dvec3 refracted_air_direction(glm::dvec3 eye, glm::dvec3 flake, double top, double n) {
  const glm::dvec2 horizontal(flake.x - eye.x, flake.y - eye.y);
  const double rho = glm::length(horizontal), h = eye.z - top, d = top - flake.z;
  // f(r) = sin θ_air − n sin θ_coat rises from −n·sin at r = 0 to sin θ_air > 0 at r = ρ.
  double lo = 0.0, hi = rho;
  for (int i = 0; i < 200; ++i) {
    const double r = 0.5 * (lo + hi);
    const double f = r / std::hypot(r, h) - n * (rho - r) / std::hypot(rho - r, d);
    (f < 0.0 ? lo : hi) = r;
  }
  const double r = 0.5 * (lo + hi);
  const glm::dvec2 along = rho > 0.0 ? horizontal / rho : glm::dvec2(0.0);
  return glm::normalize(glm::dvec3(r * along.x, r * along.y, -h));
}

inline float luminance(const RgbaF& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// Window-coordinate centroid (x right, y up, as RayCamera takes it) of the sparkle in rows [row0, row1) of the
// top-down picture: the luminance above the background, over a square of ±`radius` pixels about the band's
// brightest pixel. No threshold: the rim pixels count by how much of them the flake covers (16 samples each),
// so the centroid is the covered area's, not that of a set of whole pixels. False if nothing stands out.
inline bool sparkle_centroid(const ImageRgbaF& image, int row0, int row1, int radius, float background, glm::dvec2& out,
                             double& peak) {
  row0 = std::max(0, row0);
  row1 = std::min(image.height(), row1);
  float top = background;
  int px = 0, py = 0;
  for (int y = row0; y < row1; ++y)
    for (int x = 0; x < image.width(); ++x)
      if (const float l = luminance(image.at(x, y)); l > top) {
        top = l;
        px = x;
        py = y;
      }
  peak = top;
  if (!(top > 4.0f * background + 1e-3f)) return false;
  double sum = 0, sx = 0, sy = 0;
  for (int y = std::max(row0, py - radius); y < std::min(row1, py + radius + 1); ++y)
    for (int x = std::max(0, px - radius); x < std::min(image.width(), px + radius + 1); ++x) {
      const double w = std::max(0.0f, luminance(image.at(x, y)) - background);
      sum += w;
      sx += w * (x + 0.5);
      sy += w * (image.height() - y - 0.5);
    }
  out = {sx / sum, sy / sum};
  return sum > 0;
}

inline float median_luminance(const ImageRgbaF& image) {
  std::vector<float> l;
  l.reserve(image.size());
  for (const RgbaF& c : image.pixels()) l.push_back(luminance(c));
  std::nth_element(l.begin(), l.begin() + l.size() / 2, l.end());
  return l[l.size() / 2];
}

inline std::vector<Result> measure(const Rig& rig, const std::vector<double>& depths, ThreadPool& pool) {
  std::vector<Result> results(depths.size());
  const NashijiPanel p = panel(rig);
  const std::vector<Flake> placed = flakes(rig, depths);
  TraceLight light;
  const float tilt = glm::radians(rig.light_tilt_deg);
  light.direction = glm::vec3(0.0f, -std::sin(tilt), std::cos(tilt));
  light.irradiance = Rgb(3.0f);
  NashijiOptions options;
  options.spp = rig.spp;
  options.flake_roughness = rig.flake_roughness;
  auto tracer = NashijiTracer::make_with_flakes(p, placed, {light}, options);
  if (!tracer) return {};
  StereoRig stereo;
  stereo.interocular_m = rig.interocular_m;
  stereo.convergence_m = rig.eye_height_m;
  const float near = 0.05f, far = 1.0f;
  const auto [left, right] = stereo_views(cyclopean_view(rig), fov_deg(rig), 1.0f, near, far, stereo);
  const ImageRgbaF l_image = (*tracer)->render(left.view, left.projection, rig.size, rig.size, pool);
  const ImageRgbaF r_image = (*tracer)->render(right.view, right.projection, rig.size, rig.size, pool);
  const RayCamera l_camera(left.view, left.projection, rig.size, rig.size);
  const RayCamera r_camera(right.view, right.projection, rig.size, rig.size);
  const float l_background = median_luminance(l_image), r_background = median_luminance(r_image);
  const double top = rig.coat_m;
  const float pixels_per_m = static_cast<float>(rig.size) / rig.field_m;
  const int band = static_cast<int>(0.45f * rig.flake_spacing_m * pixels_per_m);
  const int radius = static_cast<int>(std::ceil(rig.flake_half_width_m * pixels_per_m)) + 2;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    Result& r = results[k];
    r.depth_m = depths[k];
    r.paraxial_m = depths[k] / rig.ior;
    const glm::dvec3 f(placed[k].centre);
    const glm::dvec3 el(l_camera.eye()), er(r_camera.eye());
    r.exact_m = top - triangulate(el, refracted_air_direction(el, f, top, rig.ior), er,
                                  refracted_air_direction(er, f, top, rig.ior))
                          .z;
    // The flake's band of rows: its centre's row (top-down) in the pictures, which looking straight down does
    // not depend on the eye.
    const float row = (0.5f - (placed[k].centre.y - centre().y) / rig.field_m) * static_cast<float>(rig.size);
    glm::dvec2 cl, cr;
    double peak_r = 0;
    if (!sparkle_centroid(l_image, static_cast<int>(row) - band, static_cast<int>(row) + band, radius, l_background, cl,
                          r.peak) ||
        !sparkle_centroid(r_image, static_cast<int>(row) - band, static_cast<int>(row) + band, radius, r_background, cr,
                          peak_r))
      continue;
    r.found = true;
    r.disparity_px = cr.x - cl.x;
    const Ray lr = l_camera.primary(static_cast<float>(cl.x), static_cast<float>(cl.y));
    const Ray rr = r_camera.primary(static_cast<float>(cr.x), static_cast<float>(cr.y));
    r.measured_m =
        top -
        triangulate(glm::dvec3(lr.origin), glm::dvec3(lr.direction), glm::dvec3(rr.origin), glm::dvec3(rr.direction)).z;
  }
  return results;
}

}  // namespace urushi::depth_rig
