// A BRDF a user brings (paper §3.1): an analytic model, a preset fitted to measurements, a MERL file or one of
// the tables of specular_frame_table.h. Everything downstream — the sphere-map generator (core/spheremap), the
// ray tracer, the table builder — sees only this interface.
//
// Conventions, shared by every model:
// - Directions are unit vectors in the local shading frame, z along the surface normal, both pointing away from
//   the surface: ωi towards the light, ωo towards the viewer.
// - eval() returns f(ωi, ωo) in 1/sr per linear RGB channel, so that reflected radiance is
//   L = f · E⊥ · cos θi for light of irradiance E⊥ arriving from ωi (§3.2). It is zero when either direction is
//   below the horizon (z ≤ 0).
// - Every BRDF here is isotropic: f depends on θi, θo and the azimuth difference φo − φi only.
// A call costs a few pow/exp at least, so the virtual call is not what a caller pays for; hot paths shade only
// the vertices of a mesh (spheremap/fast_spheremap.h).
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string>

namespace urushi {

using Rgb = glm::vec3;

class Brdf {
 public:
  virtual ~Brdf() = default;
  virtual Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const = 0;
  // What this BRDF is, for reports and errors: "lafortune gold-metallic-paint", "merl gold.binary", …
  virtual std::string name() const = 0;
};

using BrdfPtr = std::shared_ptr<const Brdf>;

// The mirror direction of ω about the normal (0, 0, 1): the specular direction s of the paper's Fig. 3.
inline glm::vec3 mirror(const glm::vec3& w) {
  return {-w.x, -w.y, w.z};
}

}  // namespace urushi
