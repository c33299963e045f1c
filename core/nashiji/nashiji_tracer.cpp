#include "core/nashiji/nashiji_tracer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "core/brdf/clear_coat.h"
#include "core/brdf/models.h"
#include "core/image/colour.h"
#include "core/nashiji/distribution.h"
#include "core/raster/simd.h"
#include "core/raytrace/camera.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// Radiance below this is black on the screen at any exposure the kiosk uses (the 8-bit code of 1e-5 after ACES
// at +5 EV is 0).
constexpr float kInvisibleRadiance = 1e-5f;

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

// e^x per lane for −87 ≤ x ≤ 0 (Beer–Lambert: x = −optical depth), Cephes' expf: x = n ln 2 + r with
// |r| ≤ ln 2 / 2, e^r ≈ 1 + r + r²·P(r) with P its degree-5 minimax polynomial, 2^n put into the exponent's
// bits. Within 1 ulp of glibc's expf at every float of [−87, 0], four lanes (a path's R, G, B) for the price
// of one call; below −87 it gives e^−87 ≈ 1.6e-38, not 0 — black either way.
simd::f32x4 exp_lanes(simd::f32x4 x) {
  using simd::f32x4;
  x = x > -87.0f ? x : f32x4{} - 87.0f;
  const simd::i32x4 n = simd::floor_to_int(x * std::numbers::log2e_v<float> + 0.5f);
  const f32x4 fn = __builtin_convertvector(n, f32x4);
  const f32x4 r = x - fn * 0.693359375f + fn * 2.12194440e-4f;  // ln 2 in two parts: n ln 2 exact
  f32x4 y = r * 1.9875691500e-4f + 1.3981999507e-3f;
  y = y * r + 8.3334519073e-3f;
  y = y * r + 4.1665795894e-2f;
  y = y * r + 1.6666665459e-1f;
  y = y * r + 5.0000001201e-1f;
  y = y * (r * r) + r + 1.0f;
  const simd::i32x4 two_n = (n + 127) << 23;
  f32x4 scale;
  std::memcpy(&scale, &two_n, sizeof scale);
  return y * scale;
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

}  // namespace

struct NashijiTracer::Impl {
  NashijiPanel panel;
  std::vector<TraceLight> lights;  // slab frame
  NashijiOptions options;
  std::unique_ptr<FlakeField> field;
  glm::mat4 room_to_slab{1.0f};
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

  // What a light gives a point inside the coat: its direction outside and inside, and its irradiance inside
  // normal to the refracted beam, T·E·cos θ / cos θ'.
  struct LightIn {
    glm::vec3 l, l_in;
    Rgb e_in;
  };
  // A directional light is the same at every point (point lights are worked out per point): inside the coat,
  // and on its surface, where the varnish's gloss takes the light's G1.
  struct Directional {
    LightIn in;
    float g1 = 0.0f;
  };
  std::vector<Directional> directional;  // one per light, used for the directional ones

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
    if (l.z <= 0.0f) return {l, glm::vec3(0.0f, 0.0f, -1.0f), Rgb(0.0f)};  // below the panel's horizon
    const glm::vec3 l_in = -glm::refract(-l, glm::vec3(0.0f, 0.0f, 1.0f), inv_ior);
    return {l, l_in, e * ((1.0f - dielectric_fresnel(l.z, ior)) * l.z / l_in.z)};
  }

  void set_lights(std::vector<TraceLight> room_lights) {
    const glm::mat3 to_slab(room_to_slab);
    lights.clear();
    directional.clear();
    for (TraceLight l : room_lights) {
      if (l.kind == TraceLight::Kind::kPoint) l.position = glm::vec3(room_to_slab * glm::vec4(l.position, 1.0f));
      else l.direction = glm::normalize(to_slab * l.direction);
      lights.push_back(l);
      if (l.kind == TraceLight::Kind::kPoint) directional.push_back({});
      else directional.push_back({light_at(l, glm::vec3(0.0f)), l.direction.z > 0.0f ? gloss.g1(l.direction.z) : 0.0f});
    }
  }

  // The varnish's own glossy reflection of light i at the surface point p, seen from v (with its G1).
  Rgb varnish_reflection(std::size_t i, const glm::vec3& p, const glm::vec3& v, float g1_v) const {
    const TraceLight& light = lights[i];
    const auto [l, e] = seen_from(light, p);
    if (!(l.z > 0.0f)) return Rgb(0.0f);
    const float g1_l = light.kind == TraceLight::Kind::kPoint ? gloss.g1(l.z) : directional[i].g1;
    return gloss.reflected(l, v, g1_l, g1_v) * e;
  }

  // Only the pixels the panel's top can cover are traced: the window box of its four corners, one pixel wider
  // for the samples' spread (all of the picture when a corner lies behind the eye).
  PixelRect window_box(const glm::mat4& view, const glm::mat4& projection, int width, int height) const {
    const glm::mat4 to_clip = projection * view * panel.placement;
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (const glm::vec2 c : {glm::vec2(0.0f), glm::vec2(panel.size_m.x, 0.0), glm::vec2(0.0, panel.size_m.y),
                              glm::vec2(panel.size_m)}) {
      const glm::vec4 clip = to_clip * glm::vec4(c.x, c.y, top, 1.0f);
      if (!(clip.w > 1e-6f)) return {0, 0, width, height};
      const glm::vec2 window((clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(width),
                             (clip.y / clip.w * 0.5f + 0.5f) * static_cast<float>(height));
      lo = glm::min(lo, window);
      hi = glm::max(hi, window);
    }
    return {std::clamp(static_cast<int>(std::floor(lo.x)) - 1, 0, width), std::clamp(static_cast<int>(std::floor(lo.y)) - 1, 0, height),
            std::clamp(static_cast<int>(std::ceil(hi.x)) + 1, 0, width), std::clamp(static_cast<int>(std::ceil(hi.y)) + 1, 0, height)};
  }

  // The radiance along the camera ray o + t·d (slab frame, d unit), or −1 where it misses the panel.
  Rgb shade(const glm::vec3& o, const glm::vec3& d) const {
    if (!(d.z < 0.0f) || o.z < top) return Rgb(-1.0f);  // seen from below or from inside: not the panel
    const float t_top = (top - o.z) / d.z;
    const glm::vec3 p = o + t_top * d;
    if (p.x < 0.0f || p.y < 0.0f || p.x > static_cast<float>(panel.size_m.x) || p.y > static_cast<float>(panel.size_m.y))
      return Rgb(-1.0f);
    const glm::vec3 v = -d;
    const float f_v = dielectric_fresnel(v.z, ior), t_v = 1.0f - f_v;
    Rgb radiance = f_v * options.ambient;
    // The varnish's own glossy reflection of the lights, on top of everything.
    const float g1_v = gloss.g1(v.z);
    for (std::size_t i = 0; i < lights.size(); ++i) radiance += varnish_reflection(i, p, v, g1_v);

    // Into the coat.
    const glm::vec3 inside = glm::refract(d, glm::vec3(0.0f, 0.0f, 1.0f), inv_ior);
    const glm::vec3 v_in = -inside;
    const float t_ground = top / -inside.z;
    FlakeFieldHit hit;
    const bool on_flake = field->intersect(p, inside, 0.0f, t_ground, hit);
    const glm::vec3 q = p + (on_flake ? hit.t : t_ground) * inside;
    const glm::vec3 n = on_flake ? hit.normal : glm::vec3(0.0f, 0.0f, 1.0f);
    const simd::f32x4 tau = optical_depth_up(q.z);
    const float up_v = 1.0f / std::max(v_in.z, 1e-4f);
    const float view_scale = t_v / (ior * ior);
    const Rgb f0 = on_flake ? alloy_f0(hit.alloy) : Rgb(0.0f);
    float p_metal = 0.0f;
    if (!on_flake && panel.motif)
      p_metal = std::clamp(sample_motif(*panel.motif, q.x / static_cast<float>(panel.size_m.x),
                                        q.y / static_cast<float>(panel.size_m.y)).a, 0.0f, 1.0f);
    const Rgb ground = panel.coat.ground_colour;
    const float offset = 1e-3f * field->cell_size();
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
        if (p_metal > 0.0f && panel.motif_metal) f += p_metal * panel.motif_metal->eval(in.l_in, v_in);
      }
      // A flake turned away from this light's mirror direction sends back nothing the screen could show: no
      // need to ask whether another flake shades it (most flakes, for most lights: this is most shadow rays),
      // nor, if that is so before the coat's absorption (e^−τ ≤ 1), to work the absorption out.
      const Rgb unabsorbed = view_scale * f * in.e_in * cos_n;
      if (!visible(unabsorbed)) continue;
      const Rgb contribution = unabsorbed * transmittance(tau, up_v + 1.0f / in.l_in.z);
      if (!visible(contribution)) continue;
      if (field->occluded(q + offset * n, in.l_in, 0.0f, (top - q.z) / in.l_in.z)) continue;  // a flake in the way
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
  impl->panel = panel;
  impl->options = options;
  std::vector<FlakeShape> shapes;
  for (const NashijiLayer& layer : panel.coat.layers) shapes.push_back(layer.shape);
  impl->field = std::make_unique<FlakeField>(std::move(flakes), shapes, options.exact_flakes);
  impl->room_to_slab = glm::inverse(panel.placement);
  impl->top = static_cast<float>(coat_thickness_m(panel.coat));
  impl->ior = static_cast<float>(panel.coat.varnish.index_of_refraction);
  impl->inv_ior = 1.0f / impl->ior;
  impl->cos_critical = std::sqrt(1.0f - 1.0f / (impl->ior * impl->ior));
  for (std::size_t k = 0; k < panel.coat.layers.size(); ++k) {
    const float z0 = static_cast<float>(layer_bottom_m(panel.coat, k));
    impl->bands.push_back({z0, z0 + static_cast<float>(panel.coat.layers[k].thickness_m), lanes(panel.coat.layers[k].absorption_per_m)});
  }
  impl->bands.push_back({static_cast<float>(layer_bottom_m(panel.coat, panel.coat.layers.size())), impl->top,
                         lanes(panel.coat.varnish.absorption_per_m)});
  ClearCoat coat;
  coat.ior = impl->ior;
  impl->gloss = VarnishGloss(coat);
  impl->set_lights(std::move(lights));
  const float r = (impl->ior - 1.0f) / (impl->ior + 1.0f), f0 = r * r;
  impl->hemispherical_transmittance = 1.0f - f0 - (1.0f - f0) / 21.0f;
  return std::unique_ptr<NashijiTracer>(new NashijiTracer(std::move(impl)));
}

ImageRgbaF NashijiTracer::render(const glm::mat4& view, const glm::mat4& projection, int width, int height,
                                 ThreadPool& pool, const TileProgress& progress) const {
  const Impl& m = *impl_;
  const RayCamera camera(view, projection, width, height);
  const PixelRect active = m.window_box(view, projection, width, height);
  const RgbaF outside{m.options.background.r, m.options.background.g, m.options.background.b, 0.0f};
  const Rgb background(m.options.background.r, m.options.background.g, m.options.background.b);
  const glm::vec3 eye(m.room_to_slab * glm::vec4(camera.eye(), 1.0f));
  const glm::mat3 to_slab(m.room_to_slab);
  auto pixel = [&](int, int, std::span<const glm::vec2> samples, unsigned) {
    Rgb sum(0.0f);
    int hits = 0;
    for (const glm::vec2& s : samples) {
      // The camera's rays are unit length and the placement is rigid: the direction needs no normalising.
      const Rgb c = m.shade(eye, to_slab * camera.primary(s.x, s.y).direction);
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
  return render_tiles_inline(pool, width, height, std::max(1, m.options.spp), pixel, progress, active, outside);
}

void NashijiTracer::set_lights(std::vector<TraceLight> lights) { impl_->set_lights(std::move(lights)); }

std::size_t NashijiTracer::flake_count() const { return impl_->field->flakes().size(); }
std::size_t NashijiTracer::memory_bytes() const { return impl_->field->memory_bytes(); }
const NashijiOptions& NashijiTracer::options() const { return impl_->options; }
void NashijiTracer::set_samples_per_pixel(int spp) { impl_->options.spp = std::max(1, spp); }

std::pair<EyeView, EyeView> stereo_views(const glm::mat4& view, float fov_y_deg, float aspect, float near, float far,
                                         const StereoRig& rig) {
  const float top = near * std::tan(glm::radians(fov_y_deg) / 2.0f), half_width = top * aspect;
  const float s = rig.interocular_m / 2.0f, shift = s * near / rig.convergence_m;
  EyeView left, right;
  left.view = glm::translate(glm::mat4(1.0f), glm::vec3(s, 0.0f, 0.0f)) * view;
  left.projection = glm::frustum(-half_width + shift, half_width + shift, -top, top, near, far);
  right.view = glm::translate(glm::mat4(1.0f), glm::vec3(-s, 0.0f, 0.0f)) * view;
  right.projection = glm::frustum(-half_width - shift, half_width - shift, -top, top, near, far);
  return {left, right};
}

ImageRgba8 side_by_side(const ImageRgba8& left, const ImageRgba8& right, bool cross_eyed) {
  const ImageRgba8& a = cross_eyed ? right : left;
  const ImageRgba8& b = cross_eyed ? left : right;
  ImageRgba8 out(a.width() + b.width(), std::max(a.height(), b.height()));
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) out.at(x, y) = a.at(x, y);
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width(); ++x) out.at(a.width() + x, y) = b.at(x, y);
  return out;
}

ImageRgba8 anaglyph(const ImageRgba8& left, const ImageRgba8& right) {
  // Dubois (2001), red–cyan: the least-squares projection of the two eyes' colours onto what the glasses pass.
  static const glm::mat3 kLeft = glm::transpose(glm::mat3(0.456f, 0.500f, 0.176f, -0.040f, -0.038f, -0.016f,
                                                          -0.015f, -0.021f, -0.005f));
  static const glm::mat3 kRight = glm::transpose(glm::mat3(-0.043f, -0.088f, -0.002f, 0.378f, 0.734f, -0.018f,
                                                           -0.072f, -0.113f, 1.226f));
  ImageRgba8 out(std::min(left.width(), right.width()), std::min(left.height(), right.height()));
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      const Rgba8 a = left.at(x, y), b = right.at(x, y);
      const glm::vec3 la(srgb8_to_linear(a.r), srgb8_to_linear(a.g), srgb8_to_linear(a.b));
      const glm::vec3 lb(srgb8_to_linear(b.r), srgb8_to_linear(b.g), srgb8_to_linear(b.b));
      const glm::vec3 c = glm::clamp(kLeft * la + kRight * lb, 0.0f, 1.0f);
      out.at(x, y) = {linear_to_srgb8(c.r), linear_to_srgb8(c.g), linear_to_srgb8(c.b), 255};
    }
  return out;
}

}  // namespace urushi
