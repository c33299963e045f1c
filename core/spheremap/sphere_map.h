// Sphere maps (paper §3.2): the orthographic image of a unit sphere whose surface has a given BRDF, under the
// current lights, seen along −z in eye space — exactly the layout GL_SPHERE_MAP texgen looks up
// (docs/fixed_function.md §7): the pixel at disc position (x, y) shows the sphere point with normal
// N = (x, y, √(1 − x² − y²)), viewed from V = (0, 0, 1), and its value is the radiance
//   L(V) = Σk f(ωik, V) · Ek · max(0, N·ωik)                                     (§3.2)
// with the BRDF evaluated in the sphere's local frame at N. Lights live in the same eye space, so a map is
// valid for one set of lights relative to the camera; the kiosk recomputes it when they move (§3.3).
//
// Images are linear HDR RGBA (alpha 1), rows top-down as files store them (row 0 holds the upward
// reflections, y = +1). Pixels outside the disc repeat the rim radially, so that bilinear filtering at the rim
// never mixes in black; error measures look inside the disc only.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/brdf/brdf.h"
#include "core/image/image.h"

namespace urushi {

inline constexpr int kMaxSphereMapSize = 8192;

// A light of the sphere map, in eye space (+z towards the viewer). Directional lights shine from `direction`
// with irradiance E = intensity · colour on a surface facing them. Point lights sit at `position` (in sphere
// radii from its centre, so a "distant point light" is one many radii away) and give
// E = intensity · colour / (kc + kl·d + kq·d²) at distance d, from the direction of the light as seen from each
// point of the sphere.
struct SphereLight {
  enum class Kind { kDirectional, kPoint };
  Kind kind = Kind::kDirectional;
  glm::vec3 direction{0, 0, 1};
  glm::vec3 position{0, 0, 10};
  Rgb colour{1.0f};
  float intensity = 1.0f;
  glm::vec3 falloff{0, 0, 1};  // kc, kl, kq
};

// Errors name the light ("light 2: …"): a zero or non-finite direction, a point light inside the sphere,
// zero, negative or non-finite intensity or colour, a falloff that is zero or negative anywhere outside the sphere.
Status validate_lights(std::span<const SphereLight> lights);

// `count` directional lights spread evenly over the sphere of directions (a golden-angle spiral from the viewer's
// side to 53° behind the sphere), of total intensity `intensity`: the many-light scene of the benchmarks, the
// tests and `urushi spheremap --spread`.
std::vector<SphereLight> spread_lights(int count, float intensity = 3.0f);

// The irradiance a light gives at the sphere point `n` (unit sphere, eye space), and the direction towards it.
struct Incidence {
  glm::vec3 direction;
  Rgb irradiance;
};
Incidence incidence(const SphereLight& light, const glm::vec3& n);

// L(V) of §3.2 at the sphere point with normal n (eye space).
Rgb sphere_radiance(const Brdf& brdf, std::span<const SphereLight> lights, const glm::vec3& n);

// A sphere point with the local shading frame in which sphere_radiance evaluates the BRDF (tangent t, bitangent
// b, the view direction wo in that frame): worked out once, it serves every light.
struct SpherePoint {
  glm::vec3 n, t, b, wo;
  explicit SpherePoint(const glm::vec3& normal);
};
// One light's term of L(V) at the point: sphere_radiance's, bit for bit.
Rgb sphere_radiance(const Brdf& brdf, const SphereLight& light, const SpherePoint& point);

// Disc position (x, y) of a pixel centre, for a size×size map with rows top-down.
inline glm::vec2 disc_position(int x, int y, int size) {
  const float s = static_cast<float>(size);
  return {(static_cast<float>(x) + 0.5f) / s * 2.0f - 1.0f, 1.0f - (static_cast<float>(y) + 0.5f) / s * 2.0f};
}

// Copies, into every pixel whose centre lies outside the disc, the value of the disc pixel nearest to where
// its radius crosses the rim. The span form takes a size² map with rows top-down, or bottom-up as a
// Framebuffer and a Texture hold them.
void extend_rim(ImageRgbaF& map);
void extend_rim(std::span<RgbaF> pixels, int size, bool bottom_up);

// Rec. 709 luminance of linear RGB: what the error measures and the picture's exposure are taken on.
inline float luminance(const Rgb& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}
inline float luminance(const RgbaF& p) {
  return luminance(Rgb(p.r, p.g, p.b));
}

// The largest luminance of a map.
float peak_luminance(const ImageRgbaF& map);

// How far a sphere map strays from a reference, inside the disc, on luminance, relative to the reference's
// peak luminance: RMS over the disc, the largest error over the disc, and the largest where the reference
// exceeds a tenth of its peak (the highlights). The maps must be the same size; a black reference gives zeros.
struct SphereMapError {
  double peak = 0.0;
  double rms = 0.0;
  double max = 0.0;
  double max_in_highlight = 0.0;
};
SphereMapError compare_sphere_maps(const ImageRgbaF& reference, const ImageRgbaF& map);

// A sphere map as a picture: radiance × 2^exposure, clamped, sRGB-encoded.
ImageRgba8 sphere_map_picture(const ImageRgbaF& map, float exposure = 0.0f);

}  // namespace urushi
