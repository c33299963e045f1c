// Analytic BRDFs: the coloured urushi (Lambert under a clear coat, paper §2.3, §4.1) and the models that
// published fits to measured metallic paints use (presets.h). Conventions of brdf.h. Normalisations are stated
// with each model and checked by the white-furnace test (directional albedo, furnace.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/brdf/brdf.h"

namespace urushi {

// f = ρ/π.
class Lambert final : public Brdf {
 public:
  explicit Lambert(Rgb albedo) : albedo_(albedo) {}
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override { return "lambert"; }

 private:
  Rgb albedo_;
};

// Fresnel reflectance of a smooth dielectric boundary (unpolarised, exact), light arriving from outside at
// cos θ onto a medium of relative index eta. Inline, with the Schlick and microfacet terms below, for the
// nashiji coat (core/nashiji/optics.h), which evaluates them for every light at every sample.
inline float fresnel_dielectric(float cos_theta, float eta) {
  const float c = std::clamp(cos_theta, 0.0f, 1.0f);
  const float sin2_t = (1.0f - c * c) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;  // total internal reflection (eta < 1)
  const float ct = std::sqrt(1.0f - sin2_t);
  const float rs = (c - eta * ct) / (c + eta * ct);
  const float rp = (eta * c - ct) / (eta * c + ct);
  return 0.5f * (rs * rs + rp * rp);
}

// Fresnel reflectance of a smooth conductor of complex index eta + i·k per channel (unpolarised, exact).
Rgb fresnel_conductor(float cos_theta, const Rgb& eta, const Rgb& k);

// Schlick's weight (1 − cos θ)⁵, cos θ clamped to [0, 1]: F = f0 + (1 − f0)·w, for callers with a scalar f0.
inline float schlick_weight(float cos_theta) {
  const float m = 1.0f - std::clamp(cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}
// Schlick's approximation F0 + (1 − F0)(1 − cos θ)^5.
inline Rgb fresnel_schlick(float cos_theta, const Rgb& f0) {
  return f0 + (Rgb(1.0f) - f0) * schlick_weight(cos_theta);
}

// Coloured urushi: a Lambertian pigmented layer under a smooth, clear coat of index eta (≈ 1.5 for cured
// urushi). Light refracts in, scatters diffusely and refracts out, each crossing weighted by the coat's
// transmittance 1 − F:
//   f = (1 − F(θi)) (1 − F(θo)) · ρ/π,
// internal reflections under the coat neglected (they add ≈ 10 % to ρ, which a measured ρ includes anyway).
// The coat's mirror reflection F(θ) is a Dirac lobe that no finite f can hold: eval() leaves it out, and
// renderers add it with coat_reflectance() (the kiosk's second sphere map, §2.3 "Fresnel reflections").
class CoatedUrushi final : public Brdf {
 public:
  explicit CoatedUrushi(Rgb albedo, float eta = 1.5f) : albedo_(albedo), eta_(eta) {}
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override { return "coated-urushi"; }
  float coat_reflectance(float cos_theta) const { return fresnel_dielectric(cos_theta, eta_); }
  Rgb albedo() const { return albedo_; }
  float eta() const { return eta_; }

 private:
  Rgb albedo_;
  float eta_;
};

// GGX (Trowbridge–Reitz) with roughness α: D(h) = α² / (π (cos²θh (α² − 1) + 1)²), normalised as below, and
// Smith's masking G1 = 2 / (1 + √(1 + α² tan²θ)) (Walter et al. 2007, eqs. 33 and 34); 0 below the horizon.
// Inline, for tracers that evaluate a fixed GGX lobe at every pixel (the nashiji varnish) without CookTorrance's
// virtual call; CookTorrance's GGX is these, so the two give the same bits.
inline float ggx_distribution(float alpha, float cos_theta_h) {
  if (cos_theta_h <= 0.0f) return 0.0f;
  const float c2 = cos_theta_h * cos_theta_h, r2 = alpha * alpha;
  const float d = c2 * (r2 - 1.0f) + 1.0f;
  return r2 * std::numbers::inv_pi_v<float> / (d * d);
}
inline float ggx_smith_g1(float alpha, float cos_theta) {
  if (cos_theta <= 0.0f) return 0.0f;
  const float tan_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta)) / cos_theta;
  if (tan_theta == 0.0f) return 1.0f;
  const float a2t2 = alpha * alpha * tan_theta * tan_theta;
  return 2.0f / (1.0f + std::sqrt(1.0f + a2t2));
}

// Beckmann's distribution of RMS slope m, D(h) = exp(−tan²θh / m²) / (π m² cos⁴θh), normalised as below, and
// Smith's masking G1 for it in Walter et al.'s rational approximation (2007, eq. 27); 0 below the horizon.
// CookTorrance's Beckmann is these.
inline float beckmann_distribution(float m, float cos_theta_h) {
  if (cos_theta_h <= 0.0f) return 0.0f;
  const float c2 = cos_theta_h * cos_theta_h, r2 = m * m;
  const float tan2 = (1.0f - c2) / c2;
  return std::exp(-tan2 / r2) * std::numbers::inv_pi_v<float> / (r2 * c2 * c2);
}
inline float beckmann_smith_g1(float m, float cos_theta) {
  if (cos_theta <= 0.0f) return 0.0f;
  const float tan_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta)) / cos_theta;
  if (tan_theta == 0.0f) return 1.0f;
  const float a = 1.0f / (m * tan_theta);
  if (a >= 1.6f) return 1.0f;
  return (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
}

// A microfacet BRDF, Cook & Torrance 1982 in today's normalisation:
//   f = kd/π + ks · F(ωi·h) · D(h) · G(ωi, ωo) / (4 cos θi cos θo),
// D normalised so that ∫ D(h) (n·h) dh = 1: Beckmann D = exp(−tan²θh / m²) / (π m² cos⁴θh), or GGX (Trowbridge–
// Reitz) D = α² / (π (cos²θh (α² − 1) + 1)²). G is Cook–Torrance's V-cavity term
// min(1, 2 (n·h)(n·ωo)/(ωo·h), 2 (n·h)(n·ωi)/(ωo·h)) — the one the published fits use — or Smith's separable
// term for the chosen D. F is Schlick's with F0 or a conductor's exact Fresnel; ks scales the specular term
// (1 for a physical conductor).
// The Cook–Torrance fits of Ngan et al. 2005 (presets.h) behave as this normalisation with their ks as is: with it
// their Cook–Torrance and Lafortune fits of one paint agree within 1.5× over the lobe, where Cook & Torrance's
// original F D' G / (π cos θi cos θo), D' = π D, would make them disagree fourfold (tests/brdf/models_test.cpp).
class CookTorrance final : public Brdf {
 public:
  enum class Distribution { kBeckmann, kGgx };
  enum class Shadowing { kVCavity, kSmith };
  struct Fresnel {
    enum class Kind { kSchlick, kConductor } kind = Kind::kSchlick;
    Rgb f0{1.0f};   // Schlick
    Rgb eta{1.0f};  // conductor
    Rgb k{0.0f};
  };
  struct Params {
    Rgb kd{0.0f};
    Rgb ks{1.0f};
    float roughness = 0.2f;  // Beckmann m or GGX α
    Distribution distribution = Distribution::kBeckmann;
    Shadowing shadowing = Shadowing::kVCavity;
    Fresnel fresnel;
  };
  explicit CookTorrance(const Params& p, std::string name = "cook-torrance") : p_(p), name_(std::move(name)) {}
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override { return name_; }
  const Params& params() const { return p_; }

  float distribution(float cos_theta_h) const;  // D, normalised as above

 private:
  Params p_;
  std::string name_;
};

// Lafortune et al. 1997 generalised cosine lobes, isotropic, in the normalisation of Ngan et al. 2005:
//   f = kd/π + Σ_lobes ks · (n + 2)/(2π) · max(0, Cxy (ωi,x ωo,x + ωi,y ωo,y) + Cz ωi,z ωo,z)^n / Cmax^n,
// Cmax = max(|Cxy|, |Cz|). With Cxy = −Cz the lobe is a Phong lobe about the mirror direction, peak
// ks (n + 2)/(2π); |Cxy| > |Cz| tilts it towards grazing angles (off-specular peaks, as measured paints show).
// With Cxy = −Cz, ks is exactly the lobe's directional albedo at normal incidence (∫ (n + 2)/(2π) cos^n θ cos θ
// dω = 1), not its peak; away from normal incidence the horizon clips the lobe and the albedo falls.
class Lafortune final : public Brdf {
 public:
  struct Lobe {
    Rgb ks{0.0f};
    float cxy = -1.0f;
    float cz = 1.0f;
    float n = 10.0f;
  };
  struct Params {
    Rgb kd{0.0f};
    Lobe lobes[3];
    int lobe_count = 1;
  };
  explicit Lafortune(const Params& p, std::string name = "lafortune");
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override { return name_; }
  const Params& params() const { return p_; }

 private:
  Params p_;
  float scale_[3];  // (n + 2)/(2π) / Cmax^n per lobe, computed in log space (n reaches thousands)
  std::string name_;
};

}  // namespace urushi
