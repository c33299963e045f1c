#include "core/nashiji/nashiji_tracer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <limits>
#include <cmath>
#include <cstring>
#include <numbers>


#include "core/base/fast_math.h"
#include "core/brdf/clear_coat.h"
#include "core/brdf/models.h"
#include "core/nashiji/coat_lanes.h"
#include "core/nashiji/distribution.h"
#include "core/base/simd.h"
#include "core/raytrace/bvh.h"
#include "core/raytrace/camera.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// Radiance below this is black on the screen at any exposure the kiosk uses (the 8-bit code of 1e-5 after ACES
// at +5 EV is 0).
constexpr float kInvisibleRadiance = 1e-5f;
// A curved piece's shading normal is bent to face the eye at least this much (shade_piece): below it the
// interpolated normal of a silhouette triangle would see the coat from behind.
constexpr float kGrazingCos = 0.02f;
// Shadow rays towards the lights start this far off a curved piece (times its size), along the face's normal:
// well above float's rounding of a hit on a piece centimetres wide, well below the coat's thickness.
constexpr float kShadowOffset = 1e-5f;

// Normal-incidence reflectance of the three metals, linear RGB (gold and silver from their complex indices at
// the sRGB primaries' wavelengths, as PBR tables give them; electrum between them with the green kept high:
// the "faint bluish green tinge" of §2.2).
Rgb alloy_f0(Alloy alloy) {
  switch (alloy) {
    case Alloy::kGold: return {1.00f, 0.77f, 0.34f};
    case Alloy::kSilver: return {0.96f, 0.93f, 0.88f};
    case Alloy::kElectrum: return {0.86f, 0.86f, 0.60f};
  }
  return Rgb(1.0f);
}

// Unpolarised Fresnel reflectance of a dielectric seen from outside at cos θ (exact, not Schlick: the top
// surface's reflection is what the depth cue is seen through).
float dielectric_fresnel(float cos_i, float n) {
  cos_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float sin_t2 = (1.0f - cos_i * cos_i) / (n * n);
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin_t2));
  const float rs = (cos_i - n * cos_t) / (cos_i + n * cos_t), rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

// Beckmann's distribution, not GGX: a beaten flake is a mirror with a little waviness and no long tail — away
// from its mirror direction it is dark, which is what makes nashiji sparkle instead of glow (GGX of the same
// width still reflects 1/1000 of its peak 30° off it, a visible gold haze over every flake).
float beckmann_d(float cos_h, float m) {
  const float c2 = cos_h * cos_h;
  if (c2 <= 0.0f) return 0.0f;
  const float tan2 = (1.0f - c2) / c2;
  return std::exp(-tan2 / (m * m)) / (kPi * m * m * c2 * c2);
}
// Smith's shadowing for Beckmann in Walter et al.'s rational approximation (2007, eq. 27).
float beckmann_g1(float cos_theta, float m) {
  const float c = std::clamp(cos_theta, 1e-6f, 1.0f);
  const float a = c / (m * std::sqrt(std::max(1e-12f, 1.0f - c * c)));
  if (a >= 1.6f) return 1.0f;
  return (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
}

// The metal flake's glossy mirror: Beckmann with Smith shadowing and the alloy's Schlick Fresnel, n the flake's
// normal, both directions inside the coat and facing n.
Rgb flake_brdf(const glm::vec3& n, const glm::vec3& l, const glm::vec3& v, const Rgb& f0, float roughness) {
  const float nl = glm::dot(n, l), nv = glm::dot(n, v);
  if (nl <= 0.0f || nv <= 0.0f) return Rgb(0.0f);
  const glm::vec3 h = glm::normalize(l + v);
  const float d = beckmann_d(glm::dot(n, h), roughness);
  if (d <= 0.0f) return Rgb(0.0f);
  const float m = 1.0f - std::clamp(glm::dot(h, v), 0.0f, 1.0f), m5 = m * m * m * m * m;
  const Rgb f = f0 + (Rgb(1.0f) - f0) * m5;
  return f * (d * beckmann_g1(nl, roughness) * beckmann_g1(nv, roughness) / (4.0f * nl * nv));
}

// The varnish's glossy reflection of a light: core/brdf/clear_coat.h's BRDF — GGX with Smith shadowing and
// Schlick's Fresnel — written out here, where it is evaluated for every light at every pixel, from the GGX terms
// the general Cook–Torrance uses (models.h) but without its virtual call and switches.
struct VarnishGloss {
  float alpha = 0.0f, f0 = 0.0f, strength = 0.0f;

  explicit VarnishGloss(const ClearCoat& coat) : alpha(coat.roughness), strength(coat.strength) {
    const float r = (coat.ior - 1.0f) / (coat.ior + 1.0f);
    f0 = r * r;
  }
  float g1(float cos_theta) const { return ggx_smith_g1(alpha, cos_theta); }
  // f_r(l, v)·cos θ_l for l and v above the surface, with G1(l) and G1(v) given (a directional light's and the
  // view's are shared by many evaluations): F(l·h) D(h) G1(l) G1(v) / (4 cos θ_v).
  float reflected(const glm::vec3& l, const glm::vec3& v, float g1_l, float g1_v) const {
    const glm::vec3 sum = l + v;
    const float length = glm::length(sum);
    if (length <= 1e-7f) return 0.0f;
    // D is ill-conditioned at its peak: h is rounded as the general BRDF rounds it, so that the two agree.
    const glm::vec3 h = sum / length;
    const float fresnel = f0 + (1.0f - f0) * schlick_weight(glm::dot(l, h));  // fresnel_schlick in one channel
    return strength * fresnel * ggx_distribution(alpha, h.z) * g1_l * g1_v / (4.0f * v.z);
  }
};

simd::f32x4 lanes(const glm::vec3& v) { return simd::f32x4{v.x, v.y, v.z, 0.0f}; }

RgbaF sample_motif(const ImageRgbaF& image, float u, float v) {
  const float x = std::clamp(u, 0.0f, 1.0f) * static_cast<float>(image.width()) - 0.5f;
  const float y = (1.0f - std::clamp(v, 0.0f, 1.0f)) * static_cast<float>(image.height()) - 0.5f;
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, image.width() - 1), x1 = std::min(x0 + 1, image.width() - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, image.height() - 1), y1 = std::min(y0 + 1, image.height() - 1);
  const float ax = std::clamp(x - static_cast<float>(x0), 0.0f, 1.0f), ay = std::clamp(y - static_cast<float>(y0), 0.0f, 1.0f);
  auto at = [&](int px, int py) {
    const RgbaF& c = image.at(px, py);
    return glm::vec4(c.r, c.g, c.b, c.a);
  };
  const glm::vec4 c = glm::mix(glm::mix(at(x0, y0), at(x1, y0), ax), glm::mix(at(x0, y1), at(x1, y1), ax), ay);
  return {c.r, c.g, c.b, c.a};
}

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

glm::vec3 into_field(const glm::mat2& k, const glm::vec3& d) {
  const glm::vec2 xy = k * glm::vec2(d);
  return {xy.x, xy.y, d.z};
}
// A normal of the field back in the slab's orthonormal frame: normals go by the transpose of the map (a
// tangent x of the slab is k·x in the field, and n_f · (k x) = (kᵀ n_f) · x).
glm::vec3 out_of_field(const glm::mat2& k, const glm::vec3& n) {
  const glm::vec2 xy = glm::transpose(k) * glm::vec2(n);
  return glm::normalize(glm::vec3(xy.x, xy.y, n.z));
}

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

  CoatSlab(const NashijiCoat& coat, std::vector<Flake> flakes, bool exact) {
    std::vector<FlakeShape> shapes;
    for (const NashijiLayer& layer : coat.layers) shapes.push_back(layer.shape);
    field = std::make_unique<FlakeField>(std::move(flakes), shapes, exact);
    ground = coat.ground_colour;
    top = static_cast<float>(coat_thickness_m(coat));
    ior = static_cast<float>(coat.varnish.index_of_refraction);
    inv_ior = 1.0f / ior;
    cos_critical = std::sqrt(1.0f - 1.0f / (ior * ior));
    for (std::size_t k = 0; k < coat.layers.size(); ++k) {
      const float z0 = static_cast<float>(layer_bottom_m(coat, k));
      bands.push_back({z0, z0 + static_cast<float>(coat.layers[k].thickness_m), lanes(coat.layers[k].absorption_per_m)});
    }
    bands.push_back({static_cast<float>(layer_bottom_m(coat, coat.layers.size())), top, lanes(coat.varnish.absorption_per_m)});
    ClearCoat clear;
    clear.ior = ior;
    gloss = VarnishGloss(clear);
    const float r = (ior - 1.0f) / (ior + 1.0f), f0 = r * r;
    hemispherical_transmittance = 1.0f - f0 - (1.0f - f0) / 21.0f;
  }

  // Σ σ·(height of each band between z and the surface): the optical depth of a vertical path from z up; a
  // path at cos θ to the normal has τ / cos θ.
  simd::f32x4 optical_depth_up(float z) const {
    simd::f32x4 tau{};
    for (const Band& b : bands) tau += b.sigma * std::max(0.0f, b.z1 - std::max(b.z0, z));
    return tau;
  }
  // Beer–Lambert: what is left of light after a path `length` times as long as the vertical one of depth τ.
  static Rgb transmittance(simd::f32x4 tau, float length) {
    const simd::f32x4 t = exp_lanes(-(tau * length));
    return {t[0], t[1], t[2]};
  }

  // Where a light is seen from q, outside the coat, and its irradiance there (a point light's falloff applied).
  static std::pair<glm::vec3, Rgb> seen_from(const TraceLight& light, const glm::vec3& q) {
    if (light.kind != TraceLight::Kind::kPoint) return {light.direction, light.irradiance};
    const glm::vec3 to = light.position - q;
    const float distance = glm::length(to);
    return {to / distance,
            light.irradiance / (light.falloff.x + light.falloff.y * distance + light.falloff.z * distance * distance)};
  }

  LightIn light_at(const TraceLight& light, const glm::vec3& q) const {
    const auto [l, e] = seen_from(light, q);
    if (l.z <= 0.0f) return {l, glm::vec3(0.0f, 0.0f, -1.0f), Rgb(0.0f)};  // below the slab's horizon
    const glm::vec3 l_in = -glm::refract(-l, glm::vec3(0.0f, 0.0f, 1.0f), inv_ior);
    return {l, l_in, e * ((1.0f - dielectric_fresnel(l.z, ior)) * l.z / l_in.z)};
  }
  // A directional light (a point light is worked out per point): the same at every point of the slab.
  Directional directional(const TraceLight& light) const {
    return {light_at(light, glm::vec3(0.0f)), light.direction.z > 0.0f ? gloss.g1(light.direction.z) : 0.0f};
  }

  // The varnish's own glossy reflection of the light at the surface point p, seen from v (with its G1).
  Rgb varnish_reflection(const TraceLight& light, const Directional& pre, const glm::vec3& p, const glm::vec3& v,
                         float g1_v) const {
    const auto [l, e] = seen_from(light, p);
    if (!(l.z > 0.0f)) return Rgb(0.0f);
    const float g1_l = light.kind == TraceLight::Kind::kPoint ? gloss.g1(l.z) : pre.g1;
    return gloss.reflected(l, v, g1_l, g1_v) * e;
  }

  // The radiance towards the viewer from the top-surface point p, for the view ray's unit direction d (d.z < 0).
  // Directions are in the slab's orthonormal frame (z along the normal); p and the flakes are in the field,
  // which `to_field` maps the slab's tangent plane into — the identity for the flat panel (kFlat: no map at all,
  // the panel's bits), a chart's local Jacobian for a curved piece. `lights` are in the slab frame, with
  // `directional[i]` worked out for each directional one. Without `flakes` the coat is clear (a degenerate
  // part of a chart).
  template <bool kFlat>
  Rgb shade(const glm::vec3& p, const glm::vec3& d, const glm::mat2& to_field, bool flakes,
            std::span<const TraceLight> lights, std::span<const Directional> directional,
            const NashijiOptions& options) const {
    auto field_direction = [&](const glm::vec3& w) { return kFlat ? w : into_field(to_field, w); };
    const glm::vec3 v = -d;
    const float f_v = dielectric_fresnel(v.z, ior), t_v = 1.0f - f_v;
    Rgb radiance = f_v * options.ambient;
    // The varnish's own glossy reflection of the lights, on top of everything.
    const float g1_v = gloss.g1(v.z);
    for (std::size_t i = 0; i < lights.size(); ++i) radiance += varnish_reflection(lights[i], directional[i], p, v, g1_v);

    // Into the coat.
    const glm::vec3 inside = glm::refract(d, glm::vec3(0.0f, 0.0f, 1.0f), inv_ior);
    const glm::vec3 v_in = -inside;
    const float t_ground = top / -inside.z;
    FlakeFieldHit hit;
    const bool on_flake = flakes && field->intersect(p, field_direction(inside), 0.0f, t_ground, hit);
    const glm::vec3 q = p + (on_flake ? hit.t : t_ground) * field_direction(inside);  // in the field
    const glm::vec3 n = !on_flake ? glm::vec3(0.0f, 0.0f, 1.0f) : kFlat ? hit.normal : out_of_field(to_field, hit.normal);
    const simd::f32x4 tau = optical_depth_up(q.z);
    const float up_v = 1.0f / std::max(v_in.z, 1e-4f);
    const float view_scale = t_v / (ior * ior);
    const Rgb f0 = on_flake ? alloy_f0(hit.alloy) : Rgb(0.0f);
    float p_metal = 0.0f;
    if (!on_flake && motif)
      p_metal = std::clamp(sample_motif(*motif, q.x / static_cast<float>(size_m.x), q.y / static_cast<float>(size_m.y)).a,
                           0.0f, 1.0f);
    const float offset = 1e-3f * field->cell_size();
    const glm::vec3 lift = offset * (on_flake ? hit.normal : glm::vec3(0.0f, 0.0f, 1.0f));  // off the flake, in the field
    auto visible = [](const Rgb& c) { return std::max({c.r, c.g, c.b}) >= kInvisibleRadiance; };

    for (std::size_t i = 0; i < lights.size(); ++i) {
      const LightIn in = lights[i].kind == TraceLight::Kind::kPoint ? light_at(lights[i], q) : directional[i].in;
      const float cos_n = glm::dot(n, in.l_in);
      if (cos_n <= 0.0f || in.e_in == Rgb(0.0f)) continue;
      Rgb f;
      if (on_flake) {
        f = flake_brdf(n, in.l_in, v_in, f0, options.flake_roughness);
        if (f == Rgb(0.0f)) continue;
      } else {
        f = (1.0f - p_metal) * ground / kPi;
        if (p_metal > 0.0f && motif_metal) f += p_metal * motif_metal->eval(in.l_in, v_in);
      }
      // A flake turned away from this light's mirror direction sends back nothing the screen could show: no
      // need to ask whether another flake shades it (most flakes, for most lights: this is most shadow rays),
      // nor, if that is so before the coat's absorption (e^−τ ≤ 1), to work the absorption out.
      const Rgb unabsorbed = view_scale * f * in.e_in * cos_n;
      if (!visible(unabsorbed)) continue;
      const Rgb contribution = unabsorbed * transmittance(tau, up_v + 1.0f / in.l_in.z);
      if (!visible(contribution)) continue;
      if (flakes && field->occluded(q + lift, field_direction(in.l_in), 0.0f, (top - q.z) / in.l_in.z))
        continue;  // a flake in the way
      radiance += contribution;
    }

    // The room around, in the flake's mirror (if the mirrored ray gets out of the coat) or on the ground.
    if (on_flake) {
      const glm::vec3 r = glm::reflect(inside, n);
      const float cos_out_in = r.z;
      if (cos_out_in > cos_critical) {
        const float cos_out = std::sqrt(std::max(0.0f, 1.0f - ior * ior * (1.0f - cos_out_in * cos_out_in)));
        const float m = 1.0f - std::clamp(glm::dot(n, v_in), 0.0f, 1.0f), m5 = m * m * m * m * m;
        const Rgb f = f0 + (Rgb(1.0f) - f0) * m5;
        radiance += (t_v * (1.0f - dielectric_fresnel(cos_out, ior))) * transmittance(tau, up_v + 1.0f / cos_out_in) *
                    f * options.ambient;
      }
    } else {
      radiance += (view_scale * (1.0f - p_metal) * hemispherical_transmittance) * transmittance(tau, up_v) * ground *
                  options.ambient;
    }
    return radiance;
  }

  // shade<true> for four view rays of the flat panel at once (render's packet path): lane k of p and d is ray k's
  // top-surface point and unit direction, for the lanes set in `live` (the others' colours are undefined). The
  // formulas are coat_lanes.h's, the same operations as shade's lane for lane; what each ray meets — its flake,
  // the flakes shading it, the motif and its metal under it — is looked up ray by ray. The same bits as shade<true>.
  void shade_lanes(const coat_lanes::Vec3& p, const coat_lanes::Vec3& d, unsigned live,
                   std::span<const TraceLight> lights, std::span<const Directional> directional,
                   const NashijiOptions& options, Rgb out[4]) const {
    using namespace coat_lanes;
    // The lane versions, not the scalar ones above.
    using coat_lanes::beckmann_d, coat_lanes::beckmann_g1, coat_lanes::dielectric_fresnel, coat_lanes::clamp,
        coat_lanes::max, coat_lanes::dot, coat_lanes::length, coat_lanes::normalize, coat_lanes::select;
    const f32x4 zero{};
    const Vec3 v = -d;
    const f32x4 f_v = dielectric_fresnel(v.z, ior), t_v = 1.0f - f_v;
    Vec3 radiance = f_v * Vec3::splat(options.ambient);
    // The varnish's own glossy reflection of the lights.
    const f32x4 g1_v = ggx_smith_g1(gloss.alpha, v.z);
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const TraceLight& light = lights[i];
      Vec3 l, e;
      f32x4 g1_l;
      if (light.kind == TraceLight::Kind::kPoint) {
        const Vec3 to = Vec3::splat(light.position) - p;
        const f32x4 distance = length(to);
        l = to / distance;
        e = Vec3::splat(light.irradiance) /
            (light.falloff.x + light.falloff.y * distance + light.falloff.z * distance * distance);
        g1_l = ggx_smith_g1(gloss.alpha, l.z);
      } else {
        l = Vec3::splat(light.direction);
        e = Vec3::splat(light.irradiance);
        g1_l = splat(directional[i].g1);
      }
      const Vec3 sum = l + v;
      const f32x4 sum_length = length(sum);
      const Vec3 h = sum / sum_length;
      const f32x4 fresnel = gloss.f0 + (1.0f - gloss.f0) * schlick_weight(dot(l, h));
      const f32x4 reflected =
          gloss.strength * fresnel * ggx_distribution(gloss.alpha, h.z) * g1_l * g1_v / (4.0f * v.z);
      const i32x4 lit = (l.z > 0.0f) & ~(sum_length <= 1e-7f);
      radiance = radiance + select(lit, reflected * e, Vec3{zero, zero, zero});
    }

    // Into the coat, and down to a flake or the ground, ray by ray.
    const Vec3 inside = refract_up(d, inv_ior);
    const Vec3 v_in = -inside;
    const f32x4 t_ground = top / -inside.z;
    FlakeFieldHit hits[4];
    unsigned on_flake = 0;
    f32x4 t_end = t_ground;
    Vec3 n{zero, zero, splat(1.0f)}, f0{zero, zero, zero};
    for (unsigned lanes = live; lanes != 0; lanes &= lanes - 1) {
      const int k = std::countr_zero(lanes);
      if (!field->intersect(p.lane(k), inside.lane(k), 0.0f, t_ground[k], hits[k])) continue;
      on_flake |= 1u << k;
      t_end[k] = hits[k].t;
      n.set_lane(k, hits[k].normal);
      f0.set_lane(k, alloy_f0(hits[k].alloy));
    }
    const i32x4 flake = (i32x4{1, 2, 4, 8} & static_cast<std::int32_t>(on_flake)) != 0;
    const Vec3 q = p + t_end * inside;
    Vec3 tau{zero, zero, zero};
    for (const Band& b : bands) {
      const f32x4 height = max(zero, b.z1 - max(splat(b.z0), q.z));
      tau = tau + Vec3{b.sigma[0] * height, b.sigma[1] * height, b.sigma[2] * height};
    }
    auto transmittance = [&](f32x4 length) {
      return Vec3{exp_lanes(-(tau.x * length)), exp_lanes(-(tau.y * length)), exp_lanes(-(tau.z * length))};
    };
    const f32x4 up_v = 1.0f / max(v_in.z, splat(1e-4f));
    const f32x4 view_scale = t_v / (ior * ior);
    f32x4 p_metal = zero;
    if (motif)
      for (unsigned lanes = live & ~on_flake; lanes != 0; lanes &= lanes - 1) {
        const int k = std::countr_zero(lanes);
        p_metal[k] = std::clamp(
            sample_motif(*motif, q.x[k] / static_cast<float>(size_m.x), q.y[k] / static_cast<float>(size_m.y)).a,
            0.0f, 1.0f);
      }
    const float offset = 1e-3f * field->cell_size();
    const Vec3 lift = splat(offset) * n;  // off the flake (n is the ground's up elsewhere), in the field
    const Vec3 diffuse = ((1.0f - p_metal) * Vec3::splat(ground)) / splat(kPi);
    // The alloy's Schlick Fresnel, f0 + (1 − f0)·m⁵, for the lights' glints and the room's mirror image.
    const Vec3 one_minus_f0 = Vec3::splat(Rgb(1.0f)) - f0;
    auto alloy_fresnel = [&](f32x4 m5) { return f0 + one_minus_f0 * Vec3{m5, m5, m5}; };

    for (std::size_t i = 0; i < lights.size(); ++i) {
      const TraceLight& light = lights[i];
      Vec3 l_in, e_in;
      if (light.kind == TraceLight::Kind::kPoint) {
        // light_at at q, lane for lane.
        const Vec3 to = Vec3::splat(light.position) - q;
        const f32x4 distance = length(to);
        const Vec3 l = to / distance;
        const Vec3 e = Vec3::splat(light.irradiance) /
                       (light.falloff.x + light.falloff.y * distance + light.falloff.z * distance * distance);
        const i32x4 above = ~(l.z <= 0.0f);
        l_in = select(above, -refract_up(-l, inv_ior), Vec3{zero, zero, splat(-1.0f)});
        e_in = select(above, ((1.0f - dielectric_fresnel(l.z, ior)) * l.z / l_in.z) * e, Vec3{zero, zero, zero});
      } else {
        l_in = Vec3::splat(directional[i].in.l_in);
        e_in = Vec3::splat(directional[i].in.e_in);
      }
      const f32x4 cos_n = dot(n, l_in);
      i32x4 active = ~(cos_n <= 0.0f) & ~((e_in.x == 0.0f) & (e_in.y == 0.0f) & (e_in.z == 0.0f));
      // flake_brdf on the flakes.
      const f32x4 nl = cos_n, nv = dot(n, v_in);
      const Vec3 h = normalize(l_in + v_in);
      const f32x4 dist = beckmann_d(dot(n, h), options.flake_roughness);
      const f32x4 m = 1.0f - clamp(dot(h, v_in), 0.0f, 1.0f), m5 = m * m * m * m * m;
      const f32x4 scale = dist * beckmann_g1(nl, options.flake_roughness) * beckmann_g1(nv, options.flake_roughness) /
                          (4.0f * nl * nv);
      const i32x4 mirrors = ~(nl <= 0.0f) & ~(nv <= 0.0f) & ~(dist <= 0.0f);
      const Vec3 glint = select(mirrors, alloy_fresnel(m5) * Vec3{scale, scale, scale}, Vec3{zero, zero, zero});
      Vec3 f = select(flake, glint, diffuse);
      active &= ~flake | ~((f.x == 0.0f) & (f.y == 0.0f) & (f.z == 0.0f));
      if (motif && motif_metal)
        for (unsigned lanes = live & ~on_flake; lanes != 0; lanes &= lanes - 1) {
          const int k = std::countr_zero(lanes);
          if (!active[k] || !(p_metal[k] > 0.0f)) continue;
          f.set_lane(k, f.lane(k) + p_metal[k] * motif_metal->eval(l_in.lane(k), v_in.lane(k)));
        }
      const Vec3 unabsorbed = view_scale * f * e_in * Vec3{cos_n, cos_n, cos_n};
      active &= at_least(unabsorbed, kInvisibleRadiance);
      const Vec3 contribution = unabsorbed * transmittance(up_v + 1.0f / l_in.z);
      active &= at_least(contribution, kInvisibleRadiance);
      const f32x4 reach = (top - q.z) / l_in.z;
      for (unsigned lanes = live; lanes != 0; lanes &= lanes - 1) {
        const int k = std::countr_zero(lanes);
        if (active[k] && field->occluded(q.lane(k) + lift.lane(k), l_in.lane(k), 0.0f, reach[k])) active[k] = 0;
      }
      radiance = select(active, radiance + contribution, radiance);
    }

    // The room around: in a flake's mirror, if the mirrored ray gets out of the coat, and on the ground.
    const f32x4 r_z = inside.z - n.z * dot(n, inside) * 2.0f;  // glm::reflect's z
    const f32x4 cos_out = simd::sqrt(max(zero, 1.0f - ior * ior * (1.0f - r_z * r_z)));
    const f32x4 m = 1.0f - clamp(dot(n, v_in), 0.0f, 1.0f), m5 = m * m * m * m * m;
    const Vec3 mirrored = (t_v * (1.0f - dielectric_fresnel(cos_out, ior))) * transmittance(up_v + 1.0f / r_z) *
                          alloy_fresnel(m5) * Vec3::splat(options.ambient);
    const Vec3 grounded = (view_scale * (1.0f - p_metal) * hemispherical_transmittance) * transmittance(up_v) *
                          Vec3::splat(ground) * Vec3::splat(options.ambient);
    radiance = select(flake, select(r_z > cos_critical, radiance + mirrored, radiance), radiance + grounded);
    for (int k = 0; k < 4; ++k) out[k] = radiance.lane(k);
  }
};

// A curved piece: its mesh in the room, its chart, and its coat.
struct CoatedPiece {
  std::shared_ptr<const Mesh> mesh;
  glm::mat3 normal_matrix{1.0f};
  std::unique_ptr<SurfaceChart> chart;
  std::unique_ptr<CoatSlab> coat;
};

// The window box of room-space points: the pixels they can cover, one pixel wider for the samples' spread (all
// of the picture when a point lies behind the eye).
PixelRect window_box_of(std::span<const glm::vec3> points, const glm::mat4& to_clip, int width, int height) {
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : points) {
    const glm::vec4 clip = to_clip * glm::vec4(p, 1.0f);
    if (!(clip.w > 1e-6f)) return {0, 0, width, height};
    const glm::vec2 window((clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(width),
                           (clip.y / clip.w * 0.5f + 0.5f) * static_cast<float>(height));
    lo = glm::min(lo, window);
    hi = glm::max(hi, window);
  }
  return {std::clamp(static_cast<int>(std::floor(lo.x)) - 1, 0, width), std::clamp(static_cast<int>(std::floor(lo.y)) - 1, 0, height),
          std::clamp(static_cast<int>(std::ceil(hi.x)) + 1, 0, width), std::clamp(static_cast<int>(std::ceil(hi.y)) + 1, 0, height)};
}

}  // namespace

struct NashijiTracer::Impl {
  NashijiOptions options;
  std::vector<TraceLight> room_lights;
  // The flat panel: its coat in the slab frame (none when the tracer draws curved pieces), its lights moved there.
  std::unique_ptr<CoatSlab> panel;
  glm::mat4 placement{1.0f}, room_to_slab{1.0f};
  std::vector<TraceLight> lights;        // slab frame
  std::vector<Directional> directional;  // beside lights, for the directional ones
  // The curved pieces.
  std::vector<CoatedPiece> pieces;
  TriangleScene scene;
  std::vector<glm::vec3> corners;  // of the pieces' room bounds: the window box
  float scene_scale = 1.0f;        // the pieces' size, for offsetting shadow rays

  void set_lights(std::vector<TraceLight> room) {
    room_lights = std::move(room);
    if (!panel) return;
    const glm::mat3 to_slab(room_to_slab);
    lights.clear();
    directional.clear();
    for (TraceLight l : room_lights) {
      if (l.kind == TraceLight::Kind::kPoint) l.position = glm::vec3(room_to_slab * glm::vec4(l.position, 1.0f));
      else l.direction = glm::normalize(to_slab * l.direction);
      lights.push_back(l);
      directional.push_back(l.kind == TraceLight::Kind::kPoint ? Directional{} : panel->directional(l));
    }
  }

  // The flat panel along the camera ray o + t·d (slab frame, d unit), or −1 where it misses the panel.
  Rgb shade_panel(const glm::vec3& o, const glm::vec3& d) const {
    glm::vec3 p;
    if (!panel_point(o, d, p)) return Rgb(-1.0f);
    return panel->shade<true>(p, d, glm::mat2(1.0f), true, lights, directional, options);
  }
  // Where the ray o + t·d (slab frame) enters the panel's top surface, if it does.
  bool panel_point(const glm::vec3& o, const glm::vec3& d, glm::vec3& p) const {
    const CoatSlab& coat = *panel;
    if (!(d.z < 0.0f) || o.z < coat.top) return false;  // seen from below or from inside: not the panel
    const float t_top = (coat.top - o.z) / d.z;
    p = o + t_top * d;
    return !(p.x < 0.0f || p.y < 0.0f || p.x > static_cast<float>(coat.size_m.x) ||
             p.y > static_cast<float>(coat.size_m.y));
  }

  // A curved piece along the room ray, or −1 where it misses them all. The locally flat shell
  // (surface_chart.h): the hit's shading normal, position in the chart and Jacobian set up the slab of its
  // tangent plane, and CoatSlab::shade does the rest there.
  Rgb shade_piece(const Ray& ray) const {
    Hit hit;
    if (!scene.intersect(ray, hit)) return Rgb(-1.0f);
    const CoatedPiece& piece = pieces[hit.instance];
    const Mesh& mesh = *piece.mesh;
    const glm::uvec3 tri = mesh.triangles[hit.triangle];
    const float b0 = 1.0f - hit.b1 - hit.b2;
    const glm::vec3 d = ray.direction;
    const glm::vec3 at = ray.origin + hit.t * d;
    const glm::vec3 pu = piece.chart->dp_du(hit.triangle), pv = piece.chart->dp_dv(hit.triangle);
    glm::vec3 geometric = glm::cross(pu, pv);
    if (!(glm::dot(geometric, geometric) > 0.0f)) geometric = -d;  // a degenerate chart: only its facing matters
    glm::vec3 n = piece.normal_matrix * (b0 * mesh.normals[tri.x] + hit.b1 * mesh.normals[tri.y] + hit.b2 * mesh.normals[tri.z]);
    n = glm::normalize(n);
    if (glm::dot(n, d) > 0.0f && glm::dot(geometric, d) > 0.0f) n = -n;  // a shell seen from its back
    // Near a silhouette the interpolated normal can turn away from the eye though the face does not: it is
    // bent towards the eye until it faces it at kGrazingCos, so that the coat there is seen at grazing
    // incidence (its Fresnel mirror), never as a black hole.
    if (const float c = glm::dot(n, -d); c < kGrazingCos) n = glm::normalize(n + (kGrazingCos - c) * -d);
    glm::vec3 tangent = pu - n * glm::dot(n, pu);
    if (!(glm::dot(tangent, tangent) > 1e-20f)) tangent = glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
    tangent = glm::normalize(tangent);
    const glm::vec3 bitangent = glm::cross(n, tangent);
    // The chart's Jacobian in the tangent frame, M = [∂P/∂u ∂P/∂v] as seen in (T, B), and the map from the
    // tangent plane into the field: K = diag(Lu, Lv)·M⁻¹.
    const glm::mat2 m(glm::dot(pu, tangent), glm::dot(pu, bitangent), glm::dot(pv, tangent), glm::dot(pv, bitangent));
    const glm::dvec2 lengths = piece.chart->lengths();
    const float det = glm::determinant(m);
    const glm::vec2 uv = b0 * mesh.uvs[tri.x] + hit.b1 * mesh.uvs[tri.y] + hit.b2 * mesh.uvs[tri.z];
    const double j = piece.chart->area_ratio(uv.x * lengths.x, uv.y * lengths.y);
    const bool flakes = j > 0.0 && std::abs(det) > 0.0f;
    const glm::mat2 k = flakes ? glm::mat2(static_cast<float>(lengths.x), 0.0f, 0.0f, static_cast<float>(lengths.y)) * glm::inverse(m)
                               : glm::mat2(1.0f);
    auto local = [&](const glm::vec3& w) { return glm::vec3(glm::dot(w, tangent), glm::dot(w, bitangent), glm::dot(w, n)); };

    // The lights as this point sees them, in its slab: directional (a point light's direction and falloff at
    // the hit; the coat is thinner than the light is near by orders of magnitude), and none that the piece
    // itself hides (a shadow ray from just off the surface).
    const CoatSlab& coat = *piece.coat;
    std::array<TraceLight, kMaxNashijiLights> seen;
    std::array<Directional, kMaxNashijiLights> pre;
    const glm::vec3 face = glm::dot(geometric, d) > 0.0f ? -glm::normalize(geometric) : glm::normalize(geometric);
    const glm::vec3 origin = at + face * (kShadowOffset * scene_scale);
    for (std::size_t i = 0; i < room_lights.size(); ++i) {
      const TraceLight& light = room_lights[i];
      const auto [l, e] = CoatSlab::seen_from(light, at);
      Ray shadow{origin, l, 0.0f, std::numeric_limits<float>::infinity()};
      if (light.kind == TraceLight::Kind::kPoint) shadow.t_max = glm::length(light.position - origin);
      TraceLight s;
      s.direction = local(l);
      s.irradiance = glm::dot(l, face) > 0.0f && !scene.occluded(shadow) ? e : Rgb(0.0f);
      seen[i] = s;
      pre[i] = coat.directional(s);
    }
    const glm::vec3 p(static_cast<float>(uv.x * lengths.x), static_cast<float>(uv.y * lengths.y), coat.top);
    return coat.shade<false>(p, local(d), k, flakes, std::span(seen.data(), room_lights.size()),
                             std::span(pre.data(), room_lights.size()), options);
  }
};

NashijiTracer::NashijiTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NashijiTracer::~NashijiTracer() = default;

Result<std::unique_ptr<NashijiTracer>> NashijiTracer::make(const NashijiPanel& panel, std::vector<TraceLight> lights,
                                                           const NashijiOptions& options, ThreadPool& pool) {
  if (lights.empty()) return Error{"nashiji: the scene has no lights (nothing would sparkle)"};
  if (!(panel.size_m.x > 0.0 && panel.size_m.y > 0.0)) return Error{"nashiji: the panel's size must be positive"};
  auto flakes = flakes_of_rectangle(panel.coat, panel.size_m, kDefaultFlakeBudget, &pool);
  if (!flakes) return flakes.error();
  return make_with_flakes(panel, std::move(flakes->flakes), std::move(lights), options);
}

Result<std::unique_ptr<NashijiTracer>> NashijiTracer::make_with_flakes(const NashijiPanel& panel,
                                                                       std::vector<Flake> flakes,
                                                                       std::vector<TraceLight> lights,
                                                                       const NashijiOptions& options) {
  if (lights.empty()) return Error{"nashiji: the scene has no lights (nothing would sparkle)"};
  if (!(panel.size_m.x > 0.0 && panel.size_m.y > 0.0)) return Error{"nashiji: the panel's size must be positive"};
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->placement = panel.placement;
  impl->room_to_slab = glm::inverse(panel.placement);
  auto coat = std::make_unique<CoatSlab>(panel.coat, std::move(flakes), options.exact_flakes);
  coat->size_m = panel.size_m;
  coat->motif = panel.motif;
  coat->motif_metal = panel.motif_metal;
  impl->panel = std::move(coat);
  impl->set_lights(std::move(lights));
  return std::unique_ptr<NashijiTracer>(new NashijiTracer(std::move(impl)));
}

Result<std::unique_ptr<NashijiTracer>> NashijiTracer::make(std::span<const NashijiSurface> surfaces,
                                                           std::vector<TraceLight> lights,
                                                           const NashijiOptions& options, ThreadPool& pool) {
  if (lights.empty()) return Error{"nashiji: the scene has no lights (nothing would sparkle)"};
  if (lights.size() > kMaxNashijiLights)
    return Error{"nashiji: " + std::to_string(lights.size()) + " lights, at most " + std::to_string(kMaxNashijiLights)};
  if (surfaces.empty()) return Error{"nashiji: no nashiji piece to trace"};
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  Bounds box{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(std::numeric_limits<float>::lowest())};
  for (const NashijiSurface& surface : surfaces) {
    if (!surface.mesh || surface.mesh->triangles.empty()) return error_at(surface.name, "the piece has no triangles");
    auto chart = SurfaceChart::make(*surface.mesh, surface.model, surface.name);
    if (!chart) return chart.error();
    // Density maps span the UV map, as the motif does: their slab is the chart's field.
    NashijiCoat coat = surface.coat;
    for (NashijiLayer& layer : coat.layers)
      if (layer.density_map) layer.density_map->extent_m = chart->lengths();
    auto flakes = flakes_of_chart(coat, *chart, kDefaultFlakeBudget, &pool);
    if (!flakes) return error_at(surface.name, flakes.error().message);
    CoatedPiece piece;
    piece.mesh = surface.mesh;
    piece.normal_matrix = glm::transpose(glm::inverse(glm::mat3(surface.model)));
    piece.coat = std::make_unique<CoatSlab>(coat, std::move(flakes->flakes), options.exact_flakes);
    piece.coat->size_m = chart->lengths();
    piece.coat->motif = surface.motif;
    piece.coat->motif_metal = surface.motif_metal;
    piece.chart = std::make_unique<SurfaceChart>(std::move(*chart));
    impl->scene.add(*surface.mesh, surface.model);
    for (const glm::vec3& p : surface.mesh->positions) {
      const glm::vec3 room(surface.model * glm::vec4(p, 1.0f));
      box.min = glm::min(box.min, room);
      box.max = glm::max(box.max, room);
    }
    impl->pieces.push_back(std::move(piece));
  }
  impl->scene.build(pool);
  for (int c = 0; c < 8; ++c)
    impl->corners.push_back({c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z});
  impl->scene_scale = std::max(1e-3f, glm::length(box.max - box.min));
  impl->set_lights(std::move(lights));
  return std::unique_ptr<NashijiTracer>(new NashijiTracer(std::move(impl)));
}

ImageRgbaF NashijiTracer::render(const glm::mat4& view, const glm::mat4& projection, int width, int height,
                                 ThreadPool& pool, const TileProgress& progress) const {
  const Impl& m = *impl_;
  const RayCamera camera(view, projection, width, height);
  const RgbaF outside{m.options.background.r, m.options.background.g, m.options.background.b, 0.0f};
  const Rgb background(m.options.background.r, m.options.background.g, m.options.background.b);
  auto pixel_of = [&](auto&& shade) {
    return [&, shade](int, int, std::span<const glm::vec2> samples, unsigned) {
      Rgb sum(0.0f);
      int hits = 0;
      for (const glm::vec2& s : samples) {
        const Rgb c = shade(camera.primary(s.x, s.y));
        if (c.r < 0.0f) {
          sum += background;
        } else {
          sum += c;
          ++hits;
        }
      }
      const float n = static_cast<float>(samples.size());
      return RgbaF{sum.r / n, sum.g / n, sum.b / n, static_cast<float>(hits) / n};
    };
  };
  const int spp = std::max(1, m.options.spp);
  if (m.panel) {
    const CoatSlab& coat = *m.panel;
    const glm::vec2 size(coat.size_m);
    const glm::vec3 corners[4] = {glm::vec3(m.placement * glm::vec4(0.0f, 0.0f, coat.top, 1.0f)),
                                  glm::vec3(m.placement * glm::vec4(size.x, 0.0f, coat.top, 1.0f)),
                                  glm::vec3(m.placement * glm::vec4(0.0f, size.y, coat.top, 1.0f)),
                                  glm::vec3(m.placement * glm::vec4(size.x, size.y, coat.top, 1.0f))};
    const PixelRect active = window_box_of(corners, projection * view, width, height);
    const glm::vec3 eye(m.room_to_slab * glm::vec4(camera.eye(), 1.0f));
    const glm::mat3 to_slab(m.room_to_slab);
    // The camera's rays are unit length and the placement is rigid: the direction needs no normalising. A row's
    // samples are shaded four at a time (CoatSlab::shade_lanes: the bits of shade_panel), and each pixel sums its
    // own in their order, as pixel_of does.
    if (!m.options.ray_packets) {
      auto pixel = pixel_of([&](const Ray& ray) { return m.shade_panel(eye, to_slab * ray.direction); });
      return render_tiles_inline(pool, width, height, spp, pixel, progress, active, outside);
    }
    const float n = static_cast<float>(spp);
    auto row = [&](int, int, int, std::span<const glm::vec2> samples, unsigned, RgbaF* out) {
      Rgb sum(0.0f);
      int hits = 0, taken = 0;
      for (std::size_t first = 0; first < samples.size(); first += 4) {
        const int count = static_cast<int>(std::min<std::size_t>(4, samples.size() - first));
        glm::vec3 room[4] = {glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, -1.0f),
                             glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
        camera.directions(samples.data() + first, count, room);
        auto p = coat_lanes::Vec3::splat(glm::vec3(0.0f, 0.0f, coat.top));
        auto d = coat_lanes::Vec3::splat(glm::vec3(0.0f, 0.0f, -1.0f));
        unsigned live = 0;
        for (int k = 0; k < count; ++k) {
          const glm::vec3 dk = to_slab * room[k];
          glm::vec3 pk;
          if (!m.panel_point(eye, dk, pk)) continue;
          live |= 1u << k;
          p.set_lane(k, pk);
          d.set_lane(k, dk);
        }
        Rgb colour[4];
        if (live) coat.shade_lanes(p, d, live, m.lights, m.directional, m.options, colour);
        for (int k = 0; k < count; ++k) {
          if (live >> k & 1u) {
            sum += colour[k];
            ++hits;
          } else {
            sum += background;
          }
          if (++taken == spp) {
            *out++ = RgbaF{sum.r / n, sum.g / n, sum.b / n, static_cast<float>(hits) / n};
            sum = Rgb(0.0f);
            hits = taken = 0;
          }
        }
      }
    };
    return render_tile_rows_inline(pool, width, height, spp, row, progress, active, outside);
  }
  const PixelRect active = window_box_of(m.corners, projection * view, width, height);
  auto pixel = pixel_of([&](const Ray& ray) { return m.shade_piece(ray); });
  return render_tiles_inline(pool, width, height, spp, pixel, progress, active, outside);
}

void NashijiTracer::set_lights(std::vector<TraceLight> lights) { impl_->set_lights(std::move(lights)); }

std::size_t NashijiTracer::flake_count() const {
  std::size_t n = 0;
  if (impl_->panel) n += impl_->panel->field->flakes().size();
  for (const CoatedPiece& piece : impl_->pieces) n += piece.coat->field->flakes().size();
  return n;
}
std::size_t NashijiTracer::memory_bytes() const {
  std::size_t n = impl_->scene.built() ? impl_->scene.memory_bytes() : 0;
  if (impl_->panel) n += impl_->panel->field->memory_bytes();
  for (const CoatedPiece& piece : impl_->pieces) n += piece.coat->field->memory_bytes();
  return n;
}
const NashijiOptions& NashijiTracer::options() const { return impl_->options; }
void NashijiTracer::set_samples_per_pixel(int spp) { impl_->options.spp = std::max(1, spp); }

}  // namespace urushi
