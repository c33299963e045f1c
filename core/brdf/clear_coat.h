// The clear top coat of urushi (paper §2.3, §4.1: "Lambertian plus the Fresnel reflection from the outer
// pigment-free layer"), shared by the kiosk's coat sphere map and the ray tracer so both draw the same coat:
// a smooth dielectric whose mirror-like reflection of the lights sits on top of the makie, and whose
// transmittance (a yellowish varnish) tints what lies beneath.
#pragma once

#include "core/brdf/brdf.h"

namespace urushi {

struct ClearCoat {
  float ior = 1.5f;
  // GGX α: polished urushi is nearly a mirror, but lights of a few centimetres seen from a metre need a
  // highlight of a few degrees to show at all in a 256² sphere map.
  float roughness = 0.06f;
  float strength = 1.0f;  // 0: no coat reflection
  Rgb tint{1.0f};         // transmittance of the coat, applied to the urushi and the metal below
};

// The coat's F0 = ((n − 1)/(n + 1))², of Schlick's Fresnel.
inline float clear_coat_f0(float ior) {
  const float r = (ior - 1.0f) / (ior + 1.0f);
  return r * r;
}

// The coat's reflection as a BRDF: GGX with Smith shadowing and Schlick Fresnel from F0 = ((n − 1)/(n + 1))²,
// scaled by strength, no diffuse part.
BrdfPtr make_clear_coat_brdf(const ClearCoat& coat);

// Schlick's Fresnel reflectance of the coat at incidence cos θ, and what passes through: 1 − F.
float coat_reflectance(float ior, float cos_theta);
inline float coat_transmittance(float ior, float cos_theta) {
  return 1.0f - coat_reflectance(ior, cos_theta);
}

}  // namespace urushi
