#include "core/spheremap/sphere_map.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "core/image/colour.h"

namespace urushi {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// An orthonormal tangent frame at n; which one does not matter for an isotropic BRDF.
void tangent_frame(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const glm::vec3 helper = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  t = glm::normalize(glm::cross(helper, n));
  b = glm::cross(n, t);
}

}  // namespace

Status validate_lights(std::span<const SphereLight> lights) {
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const SphereLight& l = lights[i];
    const std::string where = "light " + std::to_string(i + 1);
    if (!(std::isfinite(l.intensity) && l.intensity > 0.0f))
      return error_at(where, "intensity must be a positive number");
    if (!finite(l.colour) || l.colour.r < 0.0f || l.colour.g < 0.0f || l.colour.b < 0.0f ||
        l.colour.r + l.colour.g + l.colour.b <= 0.0f)
      return error_at(where, "colour must be non-negative and not black");
    if (l.kind == SphereLight::Kind::kDirectional) {
      if (!finite(l.direction) || glm::length(l.direction) < 1e-6f) return error_at(where, "direction is zero");
    } else {
      if (!finite(l.position)) return error_at(where, "position is not finite");
      if (glm::length(l.position) <= 1.0f) return error_at(where, "point light inside the unit sphere");
      if (!finite(l.falloff) || l.falloff.x < 0.0f || l.falloff.y < 0.0f || l.falloff.z < 0.0f ||
          l.falloff.x + l.falloff.y + l.falloff.z <= 0.0f)
        return error_at(where, "falloff kc, kl, kq must be non-negative and not all zero");
    }
  }
  return {};
}

std::vector<SphereLight> spread_lights(int count, float intensity) {
  std::vector<SphereLight> lights(static_cast<std::size_t>(std::max(0, count)));
  for (int i = 0; i < count; ++i) {
    const float z = 1.0f - 1.6f * (static_cast<float>(i) + 0.5f) / static_cast<float>(count);  // down to −0.6
    const float r = std::sqrt(1.0f - z * z), a = 2.39996323f * static_cast<float>(i);          // golden angle
    lights[static_cast<std::size_t>(i)].direction = {r * std::cos(a), r * std::sin(a), z};
    lights[static_cast<std::size_t>(i)].intensity = intensity / static_cast<float>(count);
  }
  return lights;
}

Incidence incidence(const SphereLight& light, const glm::vec3& n) {
  if (light.kind == SphereLight::Kind::kDirectional)
    return {glm::normalize(light.direction), light.colour * light.intensity};
  const glm::vec3 to_light = light.position - n;
  const float d = glm::length(to_light);
  const float attenuation = light.falloff.x + light.falloff.y * d + light.falloff.z * d * d;
  return {to_light / d, light.colour * (light.intensity / attenuation)};
}

SpherePoint::SpherePoint(const glm::vec3& normal) : n(normal) {
  tangent_frame(n, t, b);
  const glm::vec3 view(0, 0, 1);
  wo = glm::vec3(glm::dot(view, t), glm::dot(view, b), glm::dot(view, n));
}

Rgb sphere_radiance(const Brdf& brdf, const SphereLight& light, const SpherePoint& p) {
  const Incidence in = incidence(light, p.n);
  const float cosine = glm::dot(p.n, in.direction);
  if (cosine <= 0.0f) return Rgb(0.0f);
  const glm::vec3 wi(glm::dot(in.direction, p.t), glm::dot(in.direction, p.b), cosine);
  return brdf.eval(wi, p.wo) * in.irradiance * cosine;
}

Rgb sphere_radiance(const Brdf& brdf, std::span<const SphereLight> lights, const glm::vec3& n) {
  const SpherePoint point(n);
  Rgb sum(0.0f);
  for (const SphereLight& light : lights) sum += sphere_radiance(brdf, light, point);
  return sum;
}

namespace {

// For each pixel of a size² map whose centre lies outside the disc, the disc pixel it copies (row-major
// offsets, rows top-down or, as a Framebuffer and a Texture hold them, bottom-up). The walk in along the radius
// takes up to size/2 steps a pixel, thousands of operations for a corner one, and depends on the size alone:
// done once per size and row order, not once per map (the kiosk remakes two maps a frame while a light moves).
using RimSources = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

RimSources make_rim_sources(int size, bool bottom_up) {
  RimSources sources;
  const float half = 0.5f * static_cast<float>(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::vec2 p = disc_position(x, y, size);
      const float r = glm::length(p);
      if (r < 1.0f) continue;
      // Walk in along the radius to the last pixel whose centre is inside the disc.
      glm::vec2 q = p / r;
      int sx = x, sy = y;
      for (float k = 1.0f; k > 0.0f; k -= 0.5f / half) {
        sx = std::clamp(static_cast<int>(std::floor((q.x * k + 1.0f) * half)), 0, size - 1);
        sy = std::clamp(static_cast<int>(std::floor((1.0f - q.y * k) * half)), 0, size - 1);
        if (glm::length(disc_position(sx, sy, size)) < 1.0f) break;
      }
      auto offset = [&](int px, int py) {
        return static_cast<std::uint32_t>((bottom_up ? size - 1 - py : py) * size + px);
      };
      sources.emplace_back(offset(x, y), offset(sx, sy));
    }
  }
  return sources;
}

std::shared_ptr<const RimSources> rim_sources(int size, bool bottom_up) {
  static std::mutex mutex;
  static std::map<std::pair<int, bool>, std::shared_ptr<const RimSources>> cache;  // a handful in a process
  std::lock_guard lock(mutex);
  std::shared_ptr<const RimSources>& entry = cache[{size, bottom_up}];
  if (!entry) entry = std::make_shared<const RimSources>(make_rim_sources(size, bottom_up));
  return entry;
}

}  // namespace

void extend_rim(std::span<RgbaF> pixels, int size, bool bottom_up) {
  const auto sources = rim_sources(size, bottom_up);
  // The sources lie inside the disc, which no pair writes: the order of the copies does not matter.
  for (const auto& [to, from] : *sources) pixels[to] = pixels[from];
}

void extend_rim(ImageRgbaF& map) {
  extend_rim(map.pixels(), map.width(), false);
}

float peak_luminance(const ImageRgbaF& map) {
  float peak = 0.0f;
  for (const RgbaF& p : map.pixels()) peak = std::max(peak, luminance(p));
  return peak;
}

SphereMapError compare_sphere_maps(const ImageRgbaF& reference, const ImageRgbaF& map) {
  assert(map.width() == reference.width() && map.height() == reference.height());
  SphereMapError e;
  const int size = reference.width();
  e.peak = peak_luminance(reference);
  if (e.peak <= 0.0) return e;
  double sum = 0.0;
  std::size_t count = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (glm::length(disc_position(x, y, size)) >= 1.0f) continue;
      const double ref = luminance(reference.at(x, y));
      const double d = std::abs(luminance(map.at(x, y)) - ref) / e.peak;
      sum += d * d;
      ++count;
      e.max = std::max(e.max, d);
      if (ref > 0.1 * e.peak) e.max_in_highlight = std::max(e.max_in_highlight, d);
    }
  }
  e.rms = count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
  return e;
}

ImageRgba8 sphere_map_picture(const ImageRgbaF& map, float exposure) {
  const float scale = std::exp2(exposure);
  ImageRgba8 picture(map.width(), map.height());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const RgbaF& p = map.pixels()[i];
    picture.pixels()[i] = {linear_to_srgb8(p.r * scale), linear_to_srgb8(p.g * scale), linear_to_srgb8(p.b * scale),
                           255};
  }
  return picture;
}

}  // namespace urushi
