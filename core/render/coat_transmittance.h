// The coat's transmittance on the urushi's diffuse light (issue 21, item 6): light reaches the coloured urushi
// through the clear coat and leaves through it again, so its Lambertian term is ρ/π · T(θi) · T(θo), with
// T = 1 − F (Schlick, core/brdf/clear_coat.h). GL's per-vertex lighting weights a light by n·l alone and cannot
// take T(θi), which depends on each light's own angle at each vertex. A diffuse sphere map of the coated
// Lambertian can (its texel knows n·l and n·v), but sphere-map texgen indexes by the *reflected* view, which on
// a flat piece seen by a near camera sweeps across the map while the normal stays put: under a grazing light the
// tray came out in a gradient from black to lit. So the kiosk computes the urushi's irradiance per vertex
// itself, for the true normal and the true (local) view, and hands it to the rasterizer as the vertex colours
// (glColorPointer with lighting off): the Gouraud colour as GL would compute it, with the coat's two factors.
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/brdf/brdf.h"
#include "core/geometry/mesh.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// ∫ T(μ) 2μ dμ over the hemisphere for Schlick's T: 1 − F0 − (1 − F0)/21 (∫₀¹ (1 − μ)⁵ 2μ dμ = 1/21), the share
// of a uniform ambient irradiance that passes the coat.
float hemispherical_coat_transmittance(float ior);

// Per vertex of `mesh` drawn with `model_view`: tint/π · [Σ E_l · T(n·l) · T(n·v) · max(n·l, 0) + A · T̄ · T(n·v)]
// for the directional eye-space `lights`, the ambient irradiance A and the view v towards the eye from the vertex;
// alpha 1. On the pool, in blocks of vertices, each vertex on its own: the same bits at any thread count.
void coated_urushi_colours(const Mesh& mesh, const glm::mat4& model_view, std::span<const SphereLight> lights,
                           const glm::vec3& ambient, const glm::vec3& tint, float ior, ThreadPool& pool,
                           std::vector<glm::vec4>& out);

}  // namespace urushi
