#include "core/nashiji/coat_slab.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/base/fast_math.h"
#include "core/nashiji/distribution.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// Radiance below this is black on the screen at any exposure the kiosk uses (the 8-bit code of 1e-5 after ACES
// at +5 EV is 0).
constexpr float kInvisibleRadiance = 1e-5f;

simd::f32x4 lanes(const glm::vec3& v) {
  return simd::f32x4{v.x, v.y, v.z, 0.0f};
}

RgbaF sample_motif(const ImageRgbaF& image, float u, float v) {
  const float x = std::clamp(u, 0.0f, 1.0f) * static_cast<float>(image.width()) - 0.5f;
  const float y = (1.0f - std::clamp(v, 0.0f, 1.0f)) * static_cast<float>(image.height()) - 0.5f;
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, image.width() - 1);
  const int x1 = std::min(x0 + 1, image.width() - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, image.height() - 1);
  const int y1 = std::min(y0 + 1, image.height() - 1);
  const float ax = std::clamp(x - static_cast<float>(x0), 0.0f, 1.0f);
  const float ay = std::clamp(y - static_cast<float>(y0), 0.0f, 1.0f);
  auto at = [&](int px, int py) {
    const RgbaF& c = image.at(px, py);
    return glm::vec4(c.r, c.g, c.b, c.a);
  };
  const glm::vec4 c = glm::mix(glm::mix(at(x0, y0), at(x1, y0), ax), glm::mix(at(x0, y1), at(x1, y1), ax), ay);
  return {c.r, c.g, c.b, c.a};
}

// A direction of the slab's orthonormal frame in the field: its tangent part mapped by k, its height kept.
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

}  // namespace

CoatSlab::CoatSlab(const NashijiCoat& coat, std::vector<Flake> flakes, bool exact) {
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
  bands.push_back(
      {static_cast<float>(layer_bottom_m(coat, coat.layers.size())), top, lanes(coat.varnish.absorption_per_m)});
  ClearCoat clear;
  clear.ior = ior;
  gloss = VarnishGloss(clear);
  const float f0 = clear_coat_f0(ior);
  hemispherical_transmittance = 1.0f - f0 - (1.0f - f0) / 21.0f;
}

simd::f32x4 CoatSlab::optical_depth_up(float z) const {
  simd::f32x4 tau{};
  for (const Band& b : bands) tau += b.sigma * std::max(0.0f, b.z1 - std::max(b.z0, z));
  return tau;
}
Rgb CoatSlab::transmittance(simd::f32x4 tau, float length) {
  const simd::f32x4 t = exp_lanes(-(tau * length));
  return {t[0], t[1], t[2]};
}

std::pair<glm::vec3, Rgb> CoatSlab::seen_from(const TraceLight& light, const glm::vec3& q) {
  if (light.kind != TraceLight::Kind::kPoint) return {light.direction, light.irradiance};
  const glm::vec3 to = light.position - q;
  const float distance = glm::length(to);
  return {to / distance,
          light.irradiance / (light.falloff.x + light.falloff.y * distance + light.falloff.z * distance * distance)};
}

LightIn CoatSlab::light_at(const TraceLight& light, const glm::vec3& q) const {
  const auto [l, e] = seen_from(light, q);
  if (l.z <= 0.0f) return {l, glm::vec3(0.0f, 0.0f, -1.0f), Rgb(0.0f)};  // below the slab's horizon
  const glm::vec3 l_in = -glm::refract(-l, glm::vec3(0.0f, 0.0f, 1.0f), inv_ior);
  return {l, l_in, e * ((1.0f - fresnel_dielectric(l.z, ior)) * l.z / l_in.z)};
}
Directional CoatSlab::directional(const TraceLight& light) const {
  return {light_at(light, glm::vec3(0.0f)), light.direction.z > 0.0f ? gloss.g1(light.direction.z) : 0.0f};
}

Rgb CoatSlab::varnish_reflection(const TraceLight& light, const Directional& pre, const glm::vec3& p,
                                 const glm::vec3& v, float g1_v) const {
  const auto [l, e] = seen_from(light, p);
  if (!(l.z > 0.0f)) return Rgb(0.0f);
  const float g1_l = light.kind == TraceLight::Kind::kPoint ? gloss.g1(l.z) : pre.g1;
  return gloss.reflected(l, v, g1_l, g1_v) * e;
}

template <bool kFlat>
Rgb CoatSlab::shade(const glm::vec3& p, const glm::vec3& d, const glm::mat2& to_field, bool flakes,
                    std::span<const TraceLight> lights, std::span<const Directional> directional,
                    const SlabShading& shading) const {
  auto field_direction = [&](const glm::vec3& w) { return kFlat ? w : into_field(to_field, w); };
  const glm::vec3 v = -d;
  const float f_v = fresnel_dielectric(v.z, ior), t_v = 1.0f - f_v;
  Rgb radiance = f_v * shading.ambient;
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
      f = flake_brdf(n, in.l_in, v_in, f0, shading.flake_roughness);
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
      radiance += (t_v * (1.0f - fresnel_dielectric(cos_out, ior))) * transmittance(tau, up_v + 1.0f / cos_out_in) *
                  fresnel_schlick(glm::dot(n, v_in), f0) * shading.ambient;
    }
  } else {
    radiance += (view_scale * (1.0f - p_metal) * hemispherical_transmittance) * transmittance(tau, up_v) * ground *
                shading.ambient;
  }
  return radiance;
}

template Rgb CoatSlab::shade<true>(const glm::vec3&, const glm::vec3&, const glm::mat2&, bool,
                                   std::span<const TraceLight>, std::span<const Directional>, const SlabShading&) const;
template Rgb CoatSlab::shade<false>(const glm::vec3&, const glm::vec3&, const glm::mat2&, bool,
                                    std::span<const TraceLight>, std::span<const Directional>,
                                    const SlabShading&) const;

void CoatSlab::shade_lanes(const coat_lanes::Vec3& p, const coat_lanes::Vec3& d, unsigned live,
                           std::span<const TraceLight> lights, std::span<const Directional> directional,
                           const SlabShading& shading, Rgb out[4]) const {
  using namespace coat_lanes;
  // The lane versions, not the scalar ones above.
  using coat_lanes::beckmann_distribution, coat_lanes::beckmann_smith_g1, coat_lanes::fresnel_dielectric,
      coat_lanes::clamp, coat_lanes::max, coat_lanes::dot, coat_lanes::length, coat_lanes::normalize,
      coat_lanes::select;
  const f32x4 zero{};
  const Vec3 v = -d;
  const f32x4 f_v = fresnel_dielectric(v.z, ior), t_v = 1.0f - f_v;
  Vec3 radiance = f_v * Vec3::splat(shading.ambient);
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
    const f32x4 reflected = gloss.strength * fresnel * ggx_distribution(gloss.alpha, h.z) * g1_l * g1_v / (4.0f * v.z);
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
          sample_motif(*motif, q.x[k] / static_cast<float>(size_m.x), q.y[k] / static_cast<float>(size_m.y)).a, 0.0f,
          1.0f);
    }
  const float offset = 1e-3f * field->cell_size();
  const Vec3 lift = splat(offset) * n;  // off the flake (n is the ground's up elsewhere), in the field
  const Vec3 diffuse = ((1.0f - p_metal) * Vec3::splat(ground)) / splat(kPi);
  // The alloy's Schlick Fresnel, f0 + (1 − f0)·w, for the lights' glints and the room's mirror image.
  const Vec3 one_minus_f0 = Vec3::splat(Rgb(1.0f)) - f0;
  auto alloy_fresnel = [&](f32x4 cos_theta) {
    const f32x4 w = schlick_weight(cos_theta);
    return f0 + one_minus_f0 * Vec3{w, w, w};
  };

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
      e_in = select(above, ((1.0f - fresnel_dielectric(l.z, ior)) * l.z / l_in.z) * e, Vec3{zero, zero, zero});
    } else {
      l_in = Vec3::splat(directional[i].in.l_in);
      e_in = Vec3::splat(directional[i].in.e_in);
    }
    const f32x4 cos_n = dot(n, l_in);
    i32x4 active = ~(cos_n <= 0.0f) & ~((e_in.x == 0.0f) & (e_in.y == 0.0f) & (e_in.z == 0.0f));
    // flake_brdf on the flakes.
    const f32x4 nl = cos_n, nv = dot(n, v_in);
    const Vec3 h = normalize(l_in + v_in);
    const f32x4 dist = beckmann_distribution(shading.flake_roughness, dot(n, h));
    const f32x4 scale = dist * beckmann_smith_g1(shading.flake_roughness, nl) *
                        beckmann_smith_g1(shading.flake_roughness, nv) / (4.0f * nl * nv);
    const i32x4 mirrors = ~(nl <= 0.0f) & ~(nv <= 0.0f) & ~(dist <= 0.0f);
    const Vec3 glint = select(mirrors, alloy_fresnel(dot(h, v_in)) * Vec3{scale, scale, scale}, Vec3{zero, zero, zero});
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
  const Vec3 mirrored = (t_v * (1.0f - fresnel_dielectric(cos_out, ior))) * transmittance(up_v + 1.0f / r_z) *
                        alloy_fresnel(dot(n, v_in)) * Vec3::splat(shading.ambient);
  const Vec3 grounded = (view_scale * (1.0f - p_metal) * hemispherical_transmittance) * transmittance(up_v) *
                        Vec3::splat(ground) * Vec3::splat(shading.ambient);
  radiance = select(flake, select(r_z > cos_critical, radiance + mirrored, radiance), radiance + grounded);
  for (int k = 0; k < 4; ++k) out[k] = radiance.lane(k);
}

}  // namespace urushi
