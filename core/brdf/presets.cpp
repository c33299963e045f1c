#include "core/brdf/presets.h"

#include <memory>

#include "core/brdf/models.h"

namespace urushi {
namespace {

// One-lobe Lafortune fits of Ngan et al. 2005 (their supplemental table of all MERL materials): kd, ks, Cxy, Cz, n.
struct LafortuneFit {
  const char* name;
  Rgb kd, ks;
  float cxy, cz, n;
};

constexpr LafortuneFit kLafortuneFits[] = {
    {"gold-metallic-paint", {0.0601f, 0.0298f, 0.00487f}, {0.475f, 0.27f, 0.0681f}, -0.596f, 0.537f, 12.8f},
    // The stress case: a lobe about 2° wide.
    {"gold-metallic-paint2", {0.0971f, 0.0591f, 0.0212f}, {0.257f, 0.165f, 0.0656f}, -0.578f, 0.577f, 1220.0f},
    {"gold-metallic-paint3", {0.066f, 0.0474f, 0.0238f}, {0.233f, 0.173f, 0.0978f}, -0.583f, 0.566f, 27.4f},
    {"silver-metallic-paint", {0.0552f, 0.05f, 0.0359f}, {0.434f, 0.363f, 0.243f}, -0.587f, 0.559f, 21.4f},
    {"red-metallic-paint", {0.0651f, 0.00888f, 0.0051f}, {0.0899f, 0.0165f, 0.00654f}, -0.577f, 0.577f, 3070.0f},
    {"gold-paint", {0.173f, 0.0838f, 0.0202f}, {0.209f, 0.147f, 0.0657f}, -0.595f, 0.541f, 14.3f},
    {"silver-paint", {0.184f, 0.132f, 0.0795f}, {0.251f, 0.221f, 0.156f}, -0.594f, 0.542f, 13.7f},
};

// Cook–Torrance fits of Ngan et al. 2005: kd, ks, F0 (Schlick), Beckmann m.
struct CookTorranceFit {
  const char* name;
  Rgb kd, ks;
  float f0, m;
};

constexpr CookTorranceFit kCookTorranceFits[] = {
    {"gold-metallic-paint-ct", {0.0657f, 0.0312f, 0.00247f}, {0.231f, 0.135f, 0.0387f}, 0.663f, 0.241f},
};

// Coloured urushi grounds (paper §2.3, §4.1): Lambert albedo under a coat of index 1.5. The albedos are those of
// the built-in demo's lacquers — deep black (roiro) and vermilion (shu) — not measurements.
struct UrushiPreset {
  const char* name;
  Rgb albedo;
};

constexpr UrushiPreset kUrushi[] = {
    {"black-urushi", {0.012f, 0.011f, 0.010f}},
    {"red-urushi", {0.42f, 0.045f, 0.025f}},
};

}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& f : kLafortuneFits) names.emplace_back(f.name);
  for (const auto& f : kCookTorranceFits) names.emplace_back(f.name);
  for (const auto& u : kUrushi) names.emplace_back(u.name);
  return names;
}

Result<BrdfPtr> make_preset(const std::string& name) {
  for (const auto& f : kLafortuneFits) {
    if (name != f.name) continue;
    Lafortune::Params p;
    p.kd = f.kd;
    p.lobes[0] = {f.ks, f.cxy, f.cz, f.n};
    p.lobe_count = 1;
    return BrdfPtr(std::make_shared<Lafortune>(p, "lafortune " + name));
  }
  for (const auto& f : kCookTorranceFits) {
    if (name != f.name) continue;
    CookTorrance::Params p;
    p.kd = f.kd;
    p.ks = f.ks;  // in the normalisation of models.h, which these fits follow (see there)
    p.roughness = f.m;
    p.distribution = CookTorrance::Distribution::kBeckmann;
    p.shadowing = CookTorrance::Shadowing::kVCavity;
    p.fresnel.kind = CookTorrance::Fresnel::Kind::kSchlick;
    p.fresnel.f0 = Rgb(f.f0);
    return BrdfPtr(std::make_shared<CookTorrance>(p, "cook-torrance " + name));
  }
  for (const auto& u : kUrushi) {
    if (name == u.name) return BrdfPtr(std::make_shared<CoatedUrushi>(u.albedo));
  }
  std::string list;
  for (const auto& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
  return Error{"unknown BRDF '" + name + "' (not a file; presets: " + list + ")"};
}

}  // namespace urushi
