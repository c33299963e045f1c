// The environment as a few distant lights, for the kiosk's fixed-function path (issue 21, item 5): Debevec's
// median cut ("A median cut algorithm for light probe sampling", 2005). The panorama is cut, always through the
// region of most power, across its longer side (its width measured on the sphere, Δφ·sin θ) where the power
// halves, until there are `count` regions; each becomes one light at its power-weighted mean direction carrying
// the region's whole Σ L dω, so the lights together hold exactly the map's power and every region's irradiance
// on a surface facing it. The sphere maps (§3.2) sum lights: the environment is then lit through the paper's
// own path, and the more lights, the closer their sum comes to the map convolved with the BRDF.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/room/environment_map.h"

namespace urushi {

struct DistantLight {
  glm::vec3 direction{0.0f, 1.0f, 0.0f};  // room space, towards the light, unit length
  glm::vec3 irradiance{0.0f};             // E on a surface facing it: Σ L dω over its region
};

// At most `count` (≥ 1) lights; fewer only where a region is one texel and cannot be cut.
std::vector<DistantLight> median_cut(const EnvironmentMap& map, int count);

}  // namespace urushi
