#include "core/brdf/models.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace urushi {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

bool above(const glm::vec3& wi, const glm::vec3& wo) {
  return wi.z > 0.0f && wo.z > 0.0f;
}

}  // namespace

Rgb Lambert::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  return above(wi, wo) ? albedo_ * kInvPi : Rgb(0.0f);
}

Rgb fresnel_conductor(float cos_theta, const Rgb& eta, const Rgb& k) {
  // The exact unpolarised reflectance of a conductor (e.g. pbrt's FrComplex written out per channel).
  const float c = std::clamp(cos_theta, 0.0f, 1.0f);
  const float c2 = c * c, s2 = 1.0f - c2;
  Rgb out;
  for (int i = 0; i < 3; ++i) {
    const float n = eta[i], kk = k[i];
    const float t0 = n * n - kk * kk - s2;
    const float a2b2 = std::sqrt(t0 * t0 + 4.0f * n * n * kk * kk);
    const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t0)));
    const float t1 = a2b2 + c2, t2 = 2.0f * c * a;
    const float rs = (t1 - t2) / (t1 + t2);
    const float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
    const float rp = rs * (t3 - t4) / (t3 + t4);
    out[i] = 0.5f * (rs + rp);
  }
  return out;
}

Rgb CoatedUrushi::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!above(wi, wo)) return Rgb(0.0f);
  const float t = (1.0f - fresnel_dielectric(wi.z, eta_)) * (1.0f - fresnel_dielectric(wo.z, eta_));
  return albedo_ * (t * kInvPi);
}

float CookTorrance::distribution(float cos_theta_h) const {
  if (p_.distribution == Distribution::kGgx) return ggx_distribution(p_.roughness, cos_theta_h);
  return beckmann_distribution(p_.roughness, cos_theta_h);
}

namespace {

// Smith's masking G1 for the distribution (Walter et al. 2007): Beckmann by its rational fit, GGX exactly.
float smith_g1(CookTorrance::Distribution d, float roughness, float cos_theta) {
  if (d == CookTorrance::Distribution::kGgx) return ggx_smith_g1(roughness, cos_theta);
  return beckmann_smith_g1(roughness, cos_theta);
}

}  // namespace

Rgb CookTorrance::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!above(wi, wo)) return Rgb(0.0f);
  Rgb f = p_.kd * kInvPi;
  const glm::vec3 sum = wi + wo;
  const float len = glm::length(sum);
  if (len <= 1e-7f) return f;
  const glm::vec3 h = sum / len;
  const float ih = std::max(0.0f, glm::dot(wi, h));
  float g;
  if (p_.shadowing == Shadowing::kVCavity) {
    g = std::min({1.0f, 2.0f * h.z * wo.z / ih, 2.0f * h.z * wi.z / ih});
  } else {
    g = smith_g1(p_.distribution, p_.roughness, wi.z) * smith_g1(p_.distribution, p_.roughness, wo.z);
  }
  const Rgb fresnel = p_.fresnel.kind == Fresnel::Kind::kSchlick ? fresnel_schlick(ih, p_.fresnel.f0)
                                                                 : fresnel_conductor(ih, p_.fresnel.eta, p_.fresnel.k);
  return f + p_.ks * fresnel * (distribution(h.z) * g / (4.0f * wi.z * wo.z));
}

Lafortune::Lafortune(const Params& p, std::string name) : p_(p), name_(std::move(name)) {
  for (int l = 0; l < p_.lobe_count; ++l) {
    const Lobe& lobe = p_.lobes[l];
    const double cmax = std::max(std::abs(lobe.cxy), std::abs(lobe.cz));
    // (n + 2)/(2π) / Cmax^n overflows float for n in the thousands; the lobe's value never does, because the
    // dot product it scales is at most Cmax. Keep the log and fold it into the power in eval().
    scale_[l] = static_cast<float>(std::log((lobe.n + 2.0) / (2.0 * std::numbers::pi)) - lobe.n * std::log(cmax));
  }
}

Rgb Lafortune::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!above(wi, wo)) return Rgb(0.0f);
  Rgb f = p_.kd * kInvPi;
  for (int l = 0; l < p_.lobe_count; ++l) {
    const Lobe& lobe = p_.lobes[l];
    const float dot = lobe.cxy * (wi.x * wo.x + wi.y * wo.y) + lobe.cz * wi.z * wo.z;
    if (dot <= 0.0f) continue;
    f += lobe.ks * std::exp(scale_[l] + lobe.n * std::log(dot));
  }
  return f;
}

}  // namespace urushi
