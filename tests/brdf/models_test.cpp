#include "core/brdf/models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include "core/brdf/brdf_source.h"
#include "core/brdf/furnace.h"
#include "core/brdf/merl.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/brdf/table_file.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

glm::vec3 direction(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Lafortune phong_lobe(float n, Rgb ks = Rgb(1.0f)) {
  Lafortune::Params p;
  p.lobes[0] = {ks, -1.0f, 1.0f, n};
  return Lafortune(p);
}

TEST(Furnace, LambertReflectsItsAlbedo) {
  const Lambert lambert(Rgb(0.2f, 0.5f, 0.9f));
  for (float theta : {0.0f, 0.7f, 1.4f}) {
    const Rgb a = directional_albedo(lambert, theta);
    EXPECT_NEAR(a.r, 0.2f, 2e-3f);
    EXPECT_NEAR(a.g, 0.5f, 2e-3f);
    EXPECT_NEAR(a.b, 0.9f, 2e-3f);
  }
}

// The normalisation of models.h: a mirror-symmetric lobe reflects exactly ks at normal incidence, for a broad
// lobe and for gold-metallic-paint2's 2°-wide one (whose scale (n+2)/(2π)/Cmax^n overflows a float unless kept
// in log space).
TEST(Furnace, LafortuneLobeAlbedoAtNormalIncidenceIsKs) {
  for (float n : {1.0f, 12.8f, 1220.0f, 10000.0f}) {
    const Rgb a = directional_albedo(phong_lobe(n, Rgb(0.5f)), 0.0f);
    EXPECT_NEAR(a.r, 0.5f, 5e-3f) << "n = " << n;
  }
  // gold-metallic-paint2's |Cxy| > Cz: normalised by Cmax = |Cxy|, the lobe reaches its full height only towards
  // grazing angles; at normal incidence it is (Cz/Cmax)^n = 0.12 of it.
  Lafortune::Params p;
  p.lobes[0] = {Rgb(0.3f), -0.578f, 0.577f, 1220.0f};
  const float tilted = directional_albedo(Lafortune(p), 0.0f).r;
  EXPECT_NEAR(tilted, 0.3f * std::pow(0.577f / 0.578f, 1220.0f), 2e-3f);
}

TEST(Furnace, HorizonClipsLobesAtGrazingIncidence) {
  const Lafortune lobe = phong_lobe(12.8f);
  const float normal = directional_albedo(lobe, 0.0f).r;
  const float grazing = directional_albedo(lobe, 1.45f).r;
  EXPECT_LT(grazing, 0.6f * normal);
  EXPECT_GT(grazing, 0.0f);
}

TEST(Furnace, EveryPresetConservesEnergy) {
  for (const std::string& name : preset_names()) {
    auto brdf = make_preset(name);
    ASSERT_TRUE(brdf.ok()) << name;
    for (float degrees : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
      const Rgb a = directional_albedo(**brdf, degrees * kPi / 180.0f);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LE(a[c], 1.0f) << name << " at " << degrees << "°";
        EXPECT_GE(a[c], 0.0f) << name;
      }
    }
  }
}

TEST(CookTorrance, DistributionsAreNormalised) {
  for (auto d : {CookTorrance::Distribution::kBeckmann, CookTorrance::Distribution::kGgx}) {
    for (float roughness : {0.05f, 0.241f, 0.6f}) {
      CookTorrance::Params p;
      p.distribution = d;
      p.roughness = roughness;
      const CookTorrance model(p);
      // ∫ D(h) cos θh dωh over the hemisphere, θ graded towards 0 where narrow lobes live.
      double sum = 0.0;
      const int steps = 20000;
      for (int i = 0; i < steps; ++i) {
        const double u = (i + 0.5) / steps, theta = 0.5 * std::numbers::pi * u * u;
        const double dtheta = std::numbers::pi * u / steps;
        sum += model.distribution(static_cast<float>(std::cos(theta))) * std::cos(theta) * std::sin(theta) * dtheta;
      }
      EXPECT_NEAR(sum * 2.0 * std::numbers::pi, 1.0, 3e-3) << "roughness " << roughness;
    }
  }
}

TEST(CookTorrance, SmoothWhiteConductorReflectsAlmostEverything) {
  CookTorrance::Params p;
  p.roughness = 0.1f;
  p.fresnel.f0 = Rgb(1.0f);
  for (auto shadowing : {CookTorrance::Shadowing::kVCavity, CookTorrance::Shadowing::kSmith}) {
    p.shadowing = shadowing;
    const float a = directional_albedo(CookTorrance(p), 0.3f).r;
    EXPECT_GT(a, 0.93f);
    EXPECT_LE(a, 1.0f);
  }
}

TEST(Fresnel, DielectricAndConductorLimits) {
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(0.0f, 1.5f), 1.0f, 1e-6f);
  EXPECT_LT(fresnel_dielectric(0.5f, 1.5f), fresnel_dielectric(0.2f, 1.5f));
  // A conductor with k = 0 is a dielectric; at normal incidence ((n−1)² + k²)/((n+1)² + k²).
  for (float c : {1.0f, 0.7f, 0.3f, 0.05f})
    EXPECT_NEAR(fresnel_conductor(c, Rgb(1.5f), Rgb(0.0f)).r, fresnel_dielectric(c, 1.5f), 1e-5f) << c;
  const Rgb gold = fresnel_conductor(1.0f, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f));
  EXPECT_NEAR(gold.r, (0.857f * 0.857f + 3.983f * 3.983f) / (1.143f * 1.143f + 3.983f * 3.983f), 1e-5f);
  EXPECT_GT(gold.r, gold.b);  // gold is yellow
  EXPECT_NEAR(fresnel_schlick(1.0f, Rgb(0.3f)).r, 0.3f, 1e-7f);
  EXPECT_NEAR(fresnel_schlick(0.0f, Rgb(0.3f)).r, 1.0f, 1e-7f);
}

TEST(CoatedUrushi, CoatTakesItsShareTwice) {
  const CoatedUrushi urushi(Rgb(0.4f, 0.05f, 0.02f));
  const glm::vec3 n(0, 0, 1);
  EXPECT_NEAR(urushi.eval(n, n).r, 0.4f / kPi * 0.96f * 0.96f, 1e-6f);
  EXPECT_NEAR(urushi.coat_reflectance(1.0f), 0.04f, 1e-6f);
  // What the coat reflects at grazing angles the pigment never sees.
  EXPECT_LT(urushi.eval(direction(1.5f, 0.0f), n).r, 0.5f * urushi.eval(n, n).r);
  const Rgb a = directional_albedo(urushi, 0.0f);
  EXPECT_LT(a.r, 0.4f * 0.96f);
  EXPECT_GT(a.r, 0.4f * 0.8f);
}

// How far eval(wi, wo) and eval(wo, wi) may differ, relative to the value, from float rounding alone. A Lafortune
// lobe is exp(s + n log d) with d = Cxy (xi xo + yi yo) + (Cz zi) zo: swapping the directions rounds the last
// product in the other order, so d moves by up to 3 ulps (2 products, 1 sum: 3ε of d where the lobe is lit and
// both terms are positive), which n multiplies; logf's ulp and the rounding of n log d add 3ε n |log d| with
// |log d| ≤ |log Cmax| < 0.6 for every preset, so 5 n ε bounds both. gold-metallic-paint2 (n = 1220) reaches
// 1.2e-4 at one of these samples, on x86-64 and ARM64 alike, against 7.3e-4 allowed.
float reciprocity_tolerance(const Brdf& brdf) {
  float n = 0.0f;
  if (const auto* lafortune = dynamic_cast<const Lafortune*>(&brdf))
    for (int l = 0; l < lafortune->params().lobe_count; ++l) n = std::max(n, lafortune->params().lobes[l].n);
  return std::max(1e-4f, 5.0f * n * std::numeric_limits<float>::epsilon());
}

TEST(Brdf, EveryModelIsReciprocalAndZeroBelowTheHorizon) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> theta(0.0f, 0.5f * kPi - 1e-3f), phi(0.0f, 2.0f * kPi);
  // One draw per statement: the order of a call's arguments is unspecified, and GCC takes them right to left on
  // x86-64 and left to right on ARM64, which would test other directions on each.
  auto draw = [&] {
    const float t = theta(rng);
    return direction(t, phi(rng));
  };
  for (const std::string& name : preset_names()) {
    const BrdfPtr brdf = *make_preset(name);
    const float tolerance = reciprocity_tolerance(*brdf);
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 wi = draw(), wo = draw();
      const Rgb a = brdf->eval(wi, wo), b = brdf->eval(wo, wi);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a[c], b[c], tolerance * std::max(1.0f, a[c])) << name;
        EXPECT_TRUE(std::isfinite(a[c]) && a[c] >= 0.0f) << name;
      }
      const glm::vec3 below(wo.x, wo.y, -wo.z);
      EXPECT_EQ(brdf->eval(wi, below), Rgb(0.0f)) << name;
    }
  }
}

// Isotropy: turning both directions about the normal changes nothing.
TEST(Brdf, PresetsAreIsotropic) {
  for (const std::string& name : preset_names()) {
    const BrdfPtr brdf = *make_preset(name);
    const Rgb a = brdf->eval(direction(0.5f, 0.1f), direction(0.6f, 3.0f));
    const Rgb b = brdf->eval(direction(0.5f, 1.3f), direction(0.6f, 4.2f));
    EXPECT_NEAR(a.r, b.r, 1e-4f * std::max(1.0f, a.r)) << name;
  }
}

TEST(Presets, MetallicPaintsPeakNearTheMirrorDirection) {
  for (const char* name : {"gold-metallic-paint", "gold-metallic-paint2", "gold-metallic-paint3",
                           "silver-metallic-paint", "red-metallic-paint", "gold-metallic-paint-ct"}) {
    const BrdfPtr brdf = *make_preset(name);
    const glm::vec3 wi = direction(0.5f, 0.0f);
    const float peak = brdf->eval(wi, mirror(wi)).r;
    EXPECT_GT(peak, 5.0f * brdf->eval(wi, wi).r) << name;  // backscatter, 1 rad from the mirror direction
    EXPECT_GT(peak, 5.0f * brdf->eval(wi, direction(0.5f, 0.5f * kPi)).r) << name;  // 0.69 rad
  }
  // Gold reflects red more than blue: the flip-flop colour of makie.
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const Rgb g = gold->eval(direction(0.3f, 0.0f), direction(0.3f, kPi));
  EXPECT_GT(g.r, 3.0f * g.b);
}

// Two fits of the same measured paint (Ngan et al. 2005) must agree roughly where the data are strongest:
// near the peak at moderate incidence. This pins the Cook–Torrance convention conversion of presets.cpp.
TEST(Presets, CookTorranceAndLafortuneFitsOfOnePaintAgree) {
  const BrdfPtr lafortune = *make_preset("gold-metallic-paint");
  const BrdfPtr ct = *make_preset("gold-metallic-paint-ct");
  for (float theta : {0.2f, 0.5f, 0.8f}) {
    const glm::vec3 wi = direction(theta, 0.0f);
    const float a = lafortune->eval(wi, mirror(wi)).r, b = ct->eval(wi, mirror(wi)).r;
    EXPECT_GT(b, 0.5f * a) << theta;
    EXPECT_LT(b, 2.0f * a) << theta;
  }
}

TEST(Presets, UnknownNameListsThePresets) {
  auto brdf = make_preset("gold-metalic-paint");
  ASSERT_FALSE(brdf.ok());
  EXPECT_NE(brdf.error().message.find("gold-metallic-paint2"), std::string::npos);
  EXPECT_EQ(brdf.error().message.find('\n'), std::string::npos);
}

// load_brdf, as the command line and exhibit files name BRDFs: a preset, a table file, a MERL file — each read
// back to the BRDF it was made from — and a file that is neither.
TEST(BrdfSource, ReadsPresetsTablesAndMerlFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "brdf" / "source";
  fs::create_directories(dir);
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const glm::vec3 wi = direction(0.4f, 0.0f), wo = direction(0.45f, kPi - 0.1f);

  auto preset = load_brdf("gold-metallic-paint");
  ASSERT_TRUE(preset.ok());
  EXPECT_EQ((*preset)->eval(wi, wo), gold->eval(wi, wo));

  auto table = tabulate(*gold, 500);
  ASSERT_TRUE(table.ok());
  ASSERT_TRUE(write_table(dir / "gold.table", *table).ok());
  auto from_table = load_brdf((dir / "gold.table").string());
  ASSERT_TRUE(from_table.ok()) << from_table.error().message;
  EXPECT_NEAR((*from_table)->eval(wi, wo).r, gold->eval(wi, wo).r, 0.03f * gold->eval(wi, wo).r);

  const auto merl = tabulate_merl(*gold, "gold");
  ASSERT_TRUE(write_merl((dir / "gold.binary").string(), *merl).ok());
  auto from_merl = load_brdf((dir / "gold.binary").string());
  ASSERT_TRUE(from_merl.ok()) << from_merl.error().message;
  EXPECT_NEAR((*from_merl)->eval(wi, wo).r, gold->eval(wi, wo).r, 0.05f * gold->eval(wi, wo).r);
  fs::remove(dir / "gold.binary");  // 35 MB

  std::ofstream(dir / "notes.csv") << "theta,phi,value\n";
  auto neither = load_brdf((dir / "notes.csv").string());
  ASSERT_FALSE(neither.ok());
  EXPECT_NE(neither.error().message.find("not a BRDF file"), std::string::npos) << neither.error().message;
  EXPECT_FALSE(load_brdf((dir / "missing.binary").string()).ok());
}

}  // namespace
}  // namespace urushi
