// The coat slab (paper §2.2, §5): one coat of nashiji — layers of lacquer with flakes, under the varnish — as
// the light crosses it, in the frame of its top surface (z along the normal, the ground at z = 0, the varnish's
// top at z = `top`). A view ray meets the top, where the varnish reflects the room and the lights (optics.h)
// and the rest refracts in; inside, the ray walks the flake field (flake_field.h) down to a flake or the urushi
// ground; there each light, refracted in through the top and weakened by its Fresnel transmittance
// (T·E·cos θ / cos θ', the beam narrowing), is reflected towards the eye unless a flake above shades it (a
// flake is a tiny shining mirror: §2.4's sparkle); on both paths each layer absorbs by Beer–Lambert (§5's
// absorbing media: σ per RGB, the path's length in the layer); and what leaves the coat is T/n² of the radiance
// inside (Veach 1997, §5.2). The flat panel's slab is the panel itself; a curved piece's is the tangent plane
// at a hit, the flakes found through the chart's local Jacobian (surface_chart.h). `shade` works one ray out;
// `shade_lanes`, four of the flat panel's at once with coat_lanes.h — the slab's formulas one ray per vector
// lane, in the same order — for the same bits.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/base/simd.h"
#include "core/brdf/brdf.h"
#include "core/image/image.h"
#include "core/nashiji/coat.h"
#include "core/nashiji/coat_lanes.h"
#include "core/nashiji/flake.h"
#include "core/nashiji/flake_field.h"
#include "core/nashiji/optics.h"
#include "core/raytrace/makie_tracer.h"

namespace urushi {

// The lights a point of a coat sees, in the frame of its slab (z along the normal): the flat panel's are its
// own lights moved into the slab frame once; a curved piece's are made per hit (directional, at most
// kMaxNashijiLights).
struct LightIn {
  glm::vec3 l, l_in;  // towards the light outside the coat, and inside it after refraction
  Rgb e_in;           // irradiance inside, normal to the refracted beam: T·E·cos θ / cos θ'
};
struct Directional {
  LightIn in;
  float g1 = 0.0f;  // the varnish's Smith G1 of the light
};

// What a coat's shading takes of the tracer's options (NashijiOptions).
struct SlabShading {
  float flake_roughness;  // Beckmann RMS slope of a flake's face
  Rgb ambient;            // radiance of the room around
};

// One coat of nashiji over the points of its surface — the slab of §5: the field of its flakes, its layers'
// absorption, its varnish. The flat panel has one, in its slab frame; each curved piece has one, whose slab at a
// hit is the tangent plane there (surface_chart.h). `shade` is the one place the light's path through a coat is
// worked out, for both.
struct CoatSlab {
  std::unique_ptr<FlakeField> field;
  glm::dvec2 size_m{0.1, 0.06};  // the field's rectangle: the panel, or a chart's Lu × Lv (the motif spans it)
  Rgb ground{0.0f};
  std::shared_ptr<const ImageRgbaF> motif;
  BrdfPtr motif_metal;
  float top = 0.0f;  // the coat's surface height
  float ior = 1.5f, inv_ior = 1.0f / 1.5f;
  float cos_critical = 0.0f;  // inside the coat, of the steepest ray that gets out: √(1 − 1/n²)
  VarnishGloss gloss{ClearCoat{}};
  struct Band {
    float z0, z1;
    simd::f32x4 sigma;  // R, G, B, 0
  };
  std::vector<Band> bands;  // every layer and the varnish, bottom up
  float hemispherical_transmittance = 1.0f;

  CoatSlab(const NashijiCoat& coat, std::vector<Flake> flakes, bool exact);

  // Where a light is seen from q, outside the coat, and its irradiance there (a point light's falloff applied).
  static std::pair<glm::vec3, Rgb> seen_from(const TraceLight& light, const glm::vec3& q);
  // The light at q inside the coat: refracted in, its irradiance through the top.
  LightIn light_at(const TraceLight& light, const glm::vec3& q) const;
  // A directional light (a point light is worked out per point): the same at every point of the slab.
  Directional directional(const TraceLight& light) const;

  // The radiance towards the viewer from the top-surface point p, for the view ray's unit direction d (d.z < 0).
  // Directions are in the slab's orthonormal frame (z along the normal); p and the flakes are in the field,
  // which `to_field` maps the slab's tangent plane into — the identity for the flat panel (kFlat: no map at all,
  // the panel's bits), a chart's local Jacobian for a curved piece. `lights` are in the slab frame, with
  // `directional[i]` worked out for each directional one. Without `flakes` the coat is clear (a degenerate
  // part of a chart).
  template <bool kFlat>
  Rgb shade(const glm::vec3& p, const glm::vec3& d, const glm::mat2& to_field, bool flakes,
            std::span<const TraceLight> lights, std::span<const Directional> directional,
            const SlabShading& shading) const;
  // shade<true> for four view rays of the flat panel at once (render's packet path): lane k of p and d is ray k's
  // top-surface point and unit direction, for the lanes set in `live` (the others' colours are undefined). The
  // formulas are coat_lanes.h's, the same operations as shade's lane for lane; what each ray meets — its flake,
  // the flakes shading it, the motif and its metal under it — is looked up ray by ray. The same bits as shade<true>.
  void shade_lanes(const coat_lanes::Vec3& p, const coat_lanes::Vec3& d, unsigned live,
                   std::span<const TraceLight> lights, std::span<const Directional> directional,
                   const SlabShading& shading, Rgb out[4]) const;

 private:
  // Σ σ·(height of each band between z and the surface): the optical depth of a vertical path from z up; a
  // path at cos θ to the normal has τ / cos θ.
  simd::f32x4 optical_depth_up(float z) const;
  // Beer–Lambert: what is left of light after a path `length` times as long as the vertical one of depth τ.
  static Rgb transmittance(simd::f32x4 tau, float length);
  // The varnish's own glossy reflection of the light at the surface point p, seen from v (with its G1).
  Rgb varnish_reflection(const TraceLight& light, const Directional& pre, const glm::vec3& p, const glm::vec3& v,
                         float g1_v) const;
};

}  // namespace urushi
