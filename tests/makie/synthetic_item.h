// A synthetic makie item with known truth, built from Eq. 1: urushi patches that never intermix (each
// sub-texel belongs to one patch; boundary texels mix the patches they straddle by area), a metal coverage p
// that runs from 0 to 1 in gradients and has bare and fully covered areas, and T = p·m + Σ q_l·c_l with
// q_l = (1 − p)·(area share of patch l).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <random>
#include <vector>

#include "core/image/image.h"

namespace urushi::testing {

struct SyntheticItem {
  ImageRgbaF radiance;            // T, alpha 1
  std::vector<float> p;           // true metal fraction per texel
  std::vector<glm::vec3> urushi;  // Σ q_l c_l per texel: the true residual
  std::vector<int> patches;       // how many patches a texel straddles (1 inside, 2+ on boundaries)
};

// Patch of a point (u, v) in [0, 1)²: wavy boundaries, so texels are cut at every angle.
inline int patch_of(double u, double v, int count) {
  if (count == 1) return 0;
  const double s = u + 0.15 * std::sin(9.0 * v) + 0.1 * v;
  if (count == 2) return s < 0.55 ? 0 : 1;
  if (s < 0.4) return 0;
  return v + 0.1 * std::cos(7.0 * u) < 0.5 ? 1 : 2;
}

// Metal coverage: a diagonal gradient band 0 → 1, a fully gilded disc and a bare strip on the left.
inline float true_p(double u, double v) {
  if (u < 0.08) return 0.0f;
  const double dx = u - 0.72, dy = v - 0.7;
  if (dx * dx + dy * dy < 0.02) return 1.0f;
  return static_cast<float>(std::clamp(1.4 * (u + v) / 2.0 - 0.2, 0.0, 1.0) *
                            (0.75 + 0.25 * std::sin(23.0 * u) * std::sin(17.0 * v)));
}

inline SyntheticItem make_item(int width, int height, const std::vector<glm::vec3>& colours, glm::vec3 metal) {
  constexpr int kSub = 4;  // sub-texels per side deciding the patch shares
  SyntheticItem item;
  item.radiance = ImageRgbaF(width, height);
  item.p.resize(static_cast<std::size_t>(width) * height);
  item.urushi.resize(item.p.size());
  item.patches.resize(item.p.size());
  const int count = static_cast<int>(colours.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double share[3] = {0, 0, 0};
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i)
          share[patch_of((x + (i + 0.5) / kSub) / width, (y + (j + 0.5) / kSub) / height, count)] +=
              1.0 / (kSub * kSub);
      const float p = true_p((x + 0.5) / width, (y + 0.5) / height);
      glm::vec3 u(0.0f);
      int straddled = 0;
      for (int l = 0; l < count; ++l) {
        u += static_cast<float>((1.0 - p) * share[l]) * colours[l];
        straddled += share[l] > 0;
      }
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      item.p[k] = p;
      item.urushi[k] = u;
      item.patches[k] = straddled;
      const glm::vec3 t = p * metal + u;
      item.radiance.at(x, y) = {t.x, t.y, t.z, 1.0f};
    }
  return item;
}

// A flat sample of one colour with multiplicative Gaussian noise (sigma `noise`), as a photo of a sample
// board would be.
inline ImageRgbaF noisy_sample(glm::vec3 colour, int side, float noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, noise);
  ImageRgbaF image(side, side);
  for (RgbaF& p : image.pixels())
    p = {colour.x * (1 + gauss(rng)), colour.y * (1 + gauss(rng)), colour.z * (1 + gauss(rng)), 1.0f};
  return image;
}

}  // namespace urushi::testing
