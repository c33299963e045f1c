#include "core/demo/demo_assets.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/base/hash.h"
#include "core/image/colour.h"
#include "core/makie/basis.h"
#include "core/makie/decompose.h"
#include "core/makie/texture.h"

namespace urushi {
namespace {

float smoothstep(float a, float b, float x) {
  float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Seigaiha: overlapping rows of concentric arcs. Returns how much of the point a gold line covers.
float seigaiha(float u, float v) {
  const float scale = 0.125f, rings = 4.0f, line = 0.18f;
  float best_row = -1e9f, r = 0;
  for (int dy = -1; dy <= 2; ++dy) {
    float row = std::floor(v / (0.5f * scale)) + static_cast<float>(dy);
    float offset = std::fmod(row, 2.0f) == 0.0f ? 0.0f : 0.5f * scale;
    float cx = std::round((u - offset) / scale) * scale + offset, cy = row * 0.5f * scale;
    float d = std::hypot(u - cx, v - cy);
    // Scales of lower rows lie on top of the ones behind them.
    if (d < 0.5f * scale && v >= cy && row > best_row - 1e-6f) {
      best_row = row;
      r = d / (0.5f * scale);
    }
  }
  if (best_row < -1e8f) return 0.0f;
  float ring = r * rings;
  float distance_to_line = std::fabs(ring - std::round(ring));
  return 1.0f - smoothstep(line * 0.6f, line, distance_to_line);
}

}  // namespace

namespace {

constexpr glm::vec3 kBlack{0.010f, 0.008f, 0.007f};  // linear reflectance of roiro and shu urushi
constexpr glm::vec3 kRed{0.32f, 0.018f, 0.012f};
constexpr glm::vec3 kGold{0.90f, 0.62f, 0.22f};  // the gold powder's apparent reflectance under the light

// The pattern at texel (x, y): how much red urushi lies under it (the rest is black) and the gold's coverage p.
struct PatternTexel {
  float band, p;
};

PatternTexel pattern(int x, int y, int size) {
  float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(size);
  float v = 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(size);
  float band = smoothstep(0.30f, 0.305f, v) * (1.0f - smoothstep(0.395f, 0.40f, v));
  float waves = v > 0.45f && v < 0.95f ? seigaiha(u, v) : 0.0f;
  // Sprinkled gold: grains whose density fades (bokashi) from the band's edge.
  float density = 0.85f * std::exp(-std::fabs(v - 0.35f) * 18.0f);
  float grain =
      static_cast<float>(hash2(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)) & 0xFFFF) / 65535.0f;
  float sprinkle = grain < density ? 0.6f + 0.4f * grain : 0.0f;
  return {band, std::clamp(std::max(waves * 0.95f, sprinkle * (1.0f - band)), 0.0f, 1.0f)};
}

}  // namespace

ImageRgba8 make_demo_makie_texture(int size) {
  ImageRgba8 image(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const PatternTexel t = pattern(x, y, size);
      const glm::vec3 c = kBlack + (kRed - kBlack) * t.band;
      Rgba8& out = image.at(x, y);
      out.r = linear_to_srgb8(c.r);
      out.g = linear_to_srgb8(c.g);
      out.b = linear_to_srgb8(c.b);
      out.a = static_cast<std::uint8_t>(std::lrint(t.p * 255.0f));
    }
  }
  return image;
}

DemoMakiePhoto make_demo_makie_photo(int size) {
  DemoMakiePhoto photo{ImageRgbaF(size, size), kBlack, kRed, kGold};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const PatternTexel t = pattern(x, y, size);
      // Eq. 1: the gold covers p of the texel, the urushi the rest, black and red in the band's share.
      const glm::vec3 q = (1.0f - t.p) * (kBlack + (kRed - kBlack) * t.band);
      const glm::vec3 radiance = t.p * kGold + q;
      photo.radiance.at(x, y) = {radiance.r, radiance.g, radiance.b, 1.0f};
    }
  }
  return photo;
}

ImageRgbaF make_demo_makie_residual(int size, ThreadPool& pool) {
  const DemoMakiePhoto photo = make_demo_makie_photo(size);
  // Two urushi colours: the basis is completed by their cross product (basis.h); well conditioned.
  const MakieBasis basis = *make_makie_basis(MakieColours{{photo.black, photo.red}, photo.gold});
  return makie_texture_linear(decompose_makie(photo.radiance, basis, pool), glm::vec3(1.0f), pool);
}

ImageRgba8 make_demo_sphere_map(int size, glm::vec3 light) {
  ImageRgba8 image(size, size);
  const glm::vec3 l = glm::normalize(light);
  const glm::vec3 view(0, 0, 1);
  const glm::vec3 diffuse(0.060f, 0.030f, 0.005f), specular(0.95f, 0.62f, 0.20f), ambient(0.05f, 0.035f, 0.012f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      float px = (static_cast<float>(x) + 0.5f) / static_cast<float>(size) * 2.0f - 1.0f;
      float py = 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(size) * 2.0f;
      float r2 = px * px + py * py;
      if (r2 > 0.999f) {  // outside the disc: the rim, radially
        float k = std::sqrt(0.999f / r2);
        px *= k;
        py *= k;
        r2 = 0.999f;
      }
      glm::vec3 n(px, py, std::sqrt(1.0f - r2));
      glm::vec3 h = glm::normalize(l + view);
      float n_dot_l = std::max(0.0f, glm::dot(n, l));
      float lobe = std::pow(std::max(0.0f, glm::dot(n, h)), 60.0f) * 1.6f +
                   std::pow(std::max(0.0f, glm::dot(n, h)), 8.0f) * 0.25f;
      glm::vec3 c = ambient + n_dot_l * (diffuse + specular * lobe);
      Rgba8& out = image.at(x, y);
      out.r = linear_to_srgb8(c.r);
      out.g = linear_to_srgb8(c.g);
      out.b = linear_to_srgb8(c.b);
      out.a = 255;
    }
  }
  return image;
}

}  // namespace urushi
