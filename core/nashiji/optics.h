// The optics of a nashiji coat's materials (paper §2.2, §2.4, §5), for the coat slab (coat_slab.h) to shade
// with. Three surfaces meet a ray: the top of the varnish, a smooth dielectric whose exact Fresnel splits the
// light into what it reflects and what refracts into the coat, and whose slight gloss (core/brdf's clear coat:
// GGX with Smith shadowing and Schlick's Fresnel) reflects the lights; the flakes, beaten gold, silver or
// electrum, each a nearly mirror-flat metal face (Beckmann about its normal, with the alloy's Schlick Fresnel);
// and the urushi ground below, Lambertian, which the slab shades itself. The formulas are core/brdf's
// (models.h: fresnel_dielectric, beckmann_distribution and beckmann_smith_g1, fresnel_schlick, the GGX terms),
// the same functions its BRDFs evaluate; what is nashiji's own is here: the alloys' F0, and the flake's mirror
// and the varnish's gloss assembled from them — inline, as they are evaluated for every light at every sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <numbers>

#include "core/brdf/brdf.h"
#include "core/brdf/clear_coat.h"
#include "core/brdf/models.h"
#include "core/nashiji/flake.h"

namespace urushi {

// Normal-incidence reflectance of the three metals, linear RGB (gold and silver from their complex indices at
// the sRGB primaries' wavelengths, as PBR tables give them; electrum between them with the green kept high:
// the "faint bluish green tinge" of §2.2).
inline Rgb alloy_f0(Alloy alloy) {
  switch (alloy) {
    case Alloy::kGold:
      return {1.00f, 0.77f, 0.34f};
    case Alloy::kSilver:
      return {0.96f, 0.93f, 0.88f};
    case Alloy::kElectrum:
      return {0.86f, 0.86f, 0.60f};
  }
  return Rgb(1.0f);
}

// The top surface splits the light by core/brdf's fresnel_dielectric (models.h): exact, not Schlick, because the
// top's reflection is what the depth cue is seen through.

// The metal flake's glossy mirror, n the flake's normal, both directions inside the coat and facing n:
// Cook–Torrance with core/brdf's Beckmann distribution, its Smith shadowing and the alloy's Schlick Fresnel
// (models.h). Beckmann, not GGX: a beaten flake is a mirror with a little waviness and no long tail — away from
// its mirror direction it is dark, which is what makes nashiji sparkle instead of glow (GGX of the same width
// still reflects 1/1000 of its peak 30° off it, a visible gold haze over every flake).
inline Rgb flake_brdf(const glm::vec3& n, const glm::vec3& l, const glm::vec3& v, const Rgb& f0, float roughness) {
  const float nl = glm::dot(n, l), nv = glm::dot(n, v);
  if (nl <= 0.0f || nv <= 0.0f) return Rgb(0.0f);
  const glm::vec3 h = glm::normalize(l + v);
  const float d = beckmann_distribution(roughness, glm::dot(n, h));
  if (d <= 0.0f) return Rgb(0.0f);
  const float g1_l = beckmann_smith_g1(roughness, nl), g1_v = beckmann_smith_g1(roughness, nv);
  return fresnel_schlick(glm::dot(h, v), f0) * (d * g1_l * g1_v / (4.0f * nl * nv));
}

// The varnish's glossy reflection of a light: core/brdf/clear_coat.h's BRDF — GGX with Smith shadowing and
// Schlick's Fresnel — from the GGX and Schlick terms the general Cook–Torrance uses (models.h), without its
// virtual call and switches: it is evaluated for every light at every sample.
struct VarnishGloss {
  float alpha = 0.0f, f0 = 0.0f, strength = 0.0f;

  explicit VarnishGloss(const ClearCoat& coat)
      : alpha(coat.roughness), f0(clear_coat_f0(coat.ior)), strength(coat.strength) {}
  float g1(float cos_theta) const { return ggx_smith_g1(alpha, cos_theta); }
  // f_r(l, v)·cos θ_l for l and v above the surface, with G1(l) and G1(v) given (a directional light's and the
  // view's are shared by many evaluations): F(l·h) D(h) G1(l) G1(v) / (4 cos θ_v).
  float reflected(const glm::vec3& l, const glm::vec3& v, float g1_l, float g1_v) const {
    const glm::vec3 sum = l + v;
    const float length = glm::length(sum);
    if (length <= 1e-7f) return 0.0f;
    // D is ill-conditioned at its peak: h is rounded as the general BRDF rounds it, so that the two agree.
    const glm::vec3 h = sum / length;
    const float fresnel = f0 + (1.0f - f0) * schlick_weight(glm::dot(l, h));  // fresnel_schlick in one channel
    return strength * fresnel * ggx_distribution(alpha, h.z) * g1_l * g1_v / (4.0f * v.z);
  }
};

}  // namespace urushi
