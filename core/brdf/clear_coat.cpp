#include "core/brdf/clear_coat.h"

#include <algorithm>
#include <memory>

#include "core/brdf/models.h"

namespace urushi {

BrdfPtr make_clear_coat_brdf(const ClearCoat& coat) {
  CookTorrance::Params p;
  p.kd = Rgb(0.0f);
  p.ks = Rgb(coat.strength);
  p.roughness = coat.roughness;
  p.distribution = CookTorrance::Distribution::kGgx;
  p.shadowing = CookTorrance::Shadowing::kSmith;
  p.fresnel.kind = CookTorrance::Fresnel::Kind::kSchlick;
  p.fresnel.f0 = Rgb(clear_coat_f0(coat.ior));
  return std::make_shared<CookTorrance>(p, "urushi clear coat");
}

float coat_reflectance(float ior, float cos_theta) {
  const float f0 = clear_coat_f0(ior);
  const float m = 1.0f - std::clamp(cos_theta, 0.0f, 1.0f);
  return f0 + (1.0f - f0) * m * m * m * m * m;
}

}  // namespace urushi
