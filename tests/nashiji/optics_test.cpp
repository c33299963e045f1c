// The coat's optics (core/nashiji/optics.h) are core/brdf's models: a flake's mirror is Cook–Torrance's Beckmann
// lobe with Smith shadowing and the alloy's Schlick Fresnel, about the flake's normal; the varnish's gloss times
// cos θ_l is the clear coat's BRDF (clear_coat.h) times cos θ_l. The two differ from the general BRDFs only in
// rounding (h by glm::normalize, the products grouped for directional lights' shared G1), so they agree to the
// ulps below, over directions drawn with a fixed seed.
#include "core/nashiji/optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <random>

#include "core/brdf/clear_coat.h"
#include "core/brdf/models.h"

namespace urushi {
namespace {

// The varnish: a handful of roundings, none compounding, some 16 ulps. A flake: Beckmann's exponent
// −tan²θh / m² turns the ulp or two by which the two roundings of h differ into ~2/m² ulps of D, some 300 at
// the flakes' m = 0.08 (measured: 3.7e-5 at most).
constexpr float kVarnishRelative = 2e-6f;
constexpr float kFlakeRelative = 1e-4f;

glm::vec3 upper_direction(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float z = 0.02f + 0.98f * unit(rng), phi = 6.2831853f * unit(rng);
  const float s = std::sqrt(1.0f - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

void expect_close(const Rgb& got, const Rgb& want, float relative, const char* what) {
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], want[c], relative * std::max(std::abs(want[c]), 1e-20f)) << what << ", channel " << c;
}

TEST(NashijiOptics, AFlakeIsCookTorrancesBeckmannLobeAboutItsNormal) {
  std::mt19937 rng(19);
  for (Alloy alloy : {Alloy::kGold, Alloy::kSilver, Alloy::kElectrum}) {
    for (float roughness : {0.08f, 0.3f}) {
      CookTorrance::Params p;
      p.kd = Rgb(0.0f);
      p.roughness = roughness;
      p.distribution = CookTorrance::Distribution::kBeckmann;
      p.shadowing = CookTorrance::Shadowing::kSmith;
      p.fresnel.f0 = alloy_f0(alloy);
      const CookTorrance lobe(p);
      int lit = 0;
      for (int i = 0; i < 2000; ++i) {
        glm::vec3 l = upper_direction(rng), v = upper_direction(rng);
        // Half of the pairs near the mirror direction, where the lobe is not ~0.
        if (i % 2 == 0) v = glm::normalize(mirror(l) + 0.1f * (upper_direction(rng) - glm::vec3(0, 0, 1)));
        if (v.z <= 0.0f) continue;
        const Rgb want = lobe.eval(l, v);
        lit += want.g > 1e-3f;
        expect_close(flake_brdf(glm::vec3(0, 0, 1), l, v, alloy_f0(alloy), roughness), want, kFlakeRelative, "flake");
      }
      EXPECT_GT(lit, 500) << "the pairs reach the lobe";
    }
  }
}

TEST(NashijiOptics, TheVarnishGlossIsTheClearCoatsBrdf) {
  std::mt19937 rng(5);
  ClearCoat coat;
  coat.ior = 1.52f;
  const VarnishGloss gloss(coat);
  const BrdfPtr brdf = make_clear_coat_brdf(coat);
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 l = upper_direction(rng);
    glm::vec3 v = upper_direction(rng);
    if (i % 2 == 0) v = glm::normalize(mirror(l) + 0.05f * (upper_direction(rng) - glm::vec3(0, 0, 1)));
    if (v.z <= 0.0f) continue;
    const float got = gloss.reflected(l, v, gloss.g1(l.z), gloss.g1(v.z));
    expect_close(Rgb(got), brdf->eval(l, v) * l.z, kVarnishRelative, "varnish");
  }
}

}  // namespace
}  // namespace urushi
