// The white-furnace test: the directional albedo a(ωi) = ∫ f(ωi, ωo) cos θo dωo, the fraction of light from ωi
// that a surface reflects. An energy-conserving BRDF has a ≤ 1 at every incidence; a normalised lobe has the
// albedo its parameters promise (models.h).
#pragma once

#include "core/brdf/brdf.h"

namespace urushi {

// Integrated in the specular frame of ωi (polar axis s = mirror(ωi), θ graded as θ = π u² so that lobes only a
// degree wide get hundreds of samples), midpoint rule, directions below the horizon contributing nothing.
Rgb directional_albedo(const Brdf& brdf, float theta_i, int theta_steps = 2048, int phi_steps = 256);

}  // namespace urushi
