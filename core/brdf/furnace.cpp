#include "core/brdf/furnace.h"

#include <cmath>
#include <numbers>

namespace urushi {

Rgb directional_albedo(const Brdf& brdf, float theta_i, int theta_steps, int phi_steps) {
  const double pi = std::numbers::pi;
  const glm::vec3 wi(std::sin(theta_i), 0.0f, std::cos(theta_i));
  const glm::vec3 s = mirror(wi);
  // An orthonormal frame around s: t in the plane of incidence, b perpendicular to it.
  const glm::vec3 b(0.0f, 1.0f, 0.0f);
  const glm::vec3 t = glm::cross(b, s);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < theta_steps; ++i) {
    const double u = (i + 0.5) / theta_steps;
    const double theta = pi * u * u;
    const double weight = std::sin(theta) * 2.0 * pi * u / theta_steps * (2.0 * pi / phi_steps);  // dθ = 2πu du
    const double st = std::sin(theta), ct = std::cos(theta);
    for (int j = 0; j < phi_steps; ++j) {
      const double phi = 2.0 * pi * (j + 0.5) / phi_steps;
      const glm::vec3 wo = glm::normalize(static_cast<float>(ct) * s + static_cast<float>(st * std::cos(phi)) * t +
                                          static_cast<float>(st * std::sin(phi)) * b);
      if (wo.z <= 0.0f) continue;
      sum += glm::dvec3(brdf.eval(wi, wo)) * (static_cast<double>(wo.z) * weight);
    }
  }
  return Rgb(sum);
}

}  // namespace urushi
