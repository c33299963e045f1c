#include "core/raytrace/makie_tracer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/base/hash.h"
#include "core/raytrace/bvh.h"
#include "core/raytrace/camera.h"

namespace urushi {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

// An orthonormal frame about n (Duff et al., "Building an orthonormal basis, revisited", JCGT 2017): the
// BRDFs are isotropic, so any tangent will do, but it must not degenerate anywhere on the sphere.
struct Frame {
  glm::vec3 t, b, n;
  explicit Frame(const glm::vec3& normal) : n(normal) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z), c = n.x * n.y * a;
    t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
    b = {c, sign + n.y * n.y * a, -n.y};
  }
  glm::vec3 to_local(const glm::vec3& w) const { return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)}; }
};

// Bilinear on the base level with GL_REPEAT, texel centres at (i + ½)/W, as the rasterizer's GL_LINEAR.
RgbaF sample_bilinear(const Texture& texture, glm::vec2 uv) {
  const Texture::Level& level = texture.level(0);
  const int w = level.width, h = level.height;
  const float x = uv.x * static_cast<float>(w) - 0.5f, y = uv.y * static_cast<float>(h) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  auto wrap = [](long i, int n) { return static_cast<std::size_t>(((i % n) + n) % n); };
  const std::size_t x0 = wrap(static_cast<long>(fx), w), x1 = wrap(static_cast<long>(fx) + 1, w);
  const std::size_t y0 = wrap(static_cast<long>(fy), h), y1 = wrap(static_cast<long>(fy) + 1, h);
  auto texel = [&](std::size_t tx, std::size_t ty) -> glm::vec4 {
    const std::size_t i = ty * static_cast<std::size_t>(w) + tx;
    if (texture.format() == Texture::Format::kRgbaF) {
      const RgbaF& c = level.texelsf[i];
      return {c.r, c.g, c.b, c.a};
    }
    const std::uint32_t c = level.texels8[i];
    return glm::vec4(c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff, c >> 24) * (1.0f / 255.0f);
  };
  const glm::vec4 c =
      glm::mix(glm::mix(texel(x0, y0), texel(x1, y0), ax), glm::mix(texel(x0, y1), texel(x1, y1), ax), ay);
  return {c.r, c.g, c.b, c.a};
}

}  // namespace

struct MakieTracer::Impl {
  MakieScene scene;
  TriangleScene triangles;
  BrdfPtr coat_brdf;
  std::vector<glm::mat3> normal_matrices;  // per piece: inverse transpose of the model's 3×3
  float hemispherical_transmittance = 1.0f;
  float offset = 1e-5f;  // how far secondary rays start off the surface, metres

  struct Surface {
    glm::vec3 position, geometric_normal, shading_normal;
    glm::vec2 uv;
  };

  Surface surface(const Hit& hit, const glm::vec3& origin, const glm::vec3& direction) const {
    const TracePiece& piece = scene.pieces[hit.instance];
    const Mesh& mesh = *piece.mesh;
    const glm::uvec3 tri = mesh.triangles[hit.triangle];
    const float b0 = 1.0f - hit.b1 - hit.b2;
    Surface s;
    s.position = origin + hit.t * direction;
    const glm::vec3 p0 = glm::vec3(piece.model * glm::vec4(mesh.positions[tri.x], 1.0f));
    const glm::vec3 p1 = glm::vec3(piece.model * glm::vec4(mesh.positions[tri.y], 1.0f));
    const glm::vec3 p2 = glm::vec3(piece.model * glm::vec4(mesh.positions[tri.z], 1.0f));
    s.geometric_normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    const glm::vec3 n = b0 * mesh.normals[tri.x] + hit.b1 * mesh.normals[tri.y] + hit.b2 * mesh.normals[tri.z];
    s.shading_normal = glm::normalize(normal_matrices[hit.instance] * n);
    s.uv = b0 * mesh.uvs[tri.x] + hit.b1 * mesh.uvs[tri.y] + hit.b2 * mesh.uvs[tri.z];
    return s;
  }

  // The environment's light at a hit by multiple importance sampling (Veach's balance heuristic): n directions
  // drawn by the map's power, n by cos θ (the urushi and the metal's broad part), and n by the coat's GGX lobe
  // (its sharp reflection, which sampling the map alone finds only by chance), each weighted by
  // 1 / (n · Σ pdf). Stratified in the second coordinate, jittered by the camera sample's hash.
  template <class Visible, class Lit>
  void environment_light(const Surface& s, const Frame& frame, const glm::vec3& wo, const TraceOptions& options,
                         std::uint32_t seed, const Visible& visible, const Lit& lit) const {
    const EnvironmentMap& env = *scene.environment;
    const glm::mat3& turn = scene.environment_turn;
    const glm::mat3 unturn = glm::transpose(turn);
    const int n = options.environment_samples;
    const float alpha = scene.coat.roughness, a2 = alpha * alpha;
    const bool glossy_coat = coat_brdf != nullptr;
    const auto ggx_pdf = [&](const glm::vec3& wi) {
      if (!glossy_coat || wi.z <= 0.0f) return 0.0f;
      const glm::vec3 h = glm::normalize(wi + wo);
      const float c = h.z, wo_h = glm::dot(wo, h);
      if (!(c > 0.0f) || !(wo_h > 0.0f)) return 0.0f;
      const float c2 = c * c, t2 = (1.0f - c2) / c2, k = a2 + t2;
      const float d = a2 / (std::numbers::pi_v<float> * c2 * c2 * k * k);
      return d * c / (4.0f * wo_h);
    };
    const auto pdf_sum = [&](const glm::vec3& l, const glm::vec3& wi) {
      return env.pdf(unturn * l) + std::max(wi.z, 0.0f) * kInvPi + ggx_pdf(wi);
    };
    const int strategies = glossy_coat ? 3 : 2;
    for (int strategy = 0; strategy < strategies; ++strategy)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t key = static_cast<std::uint32_t>((strategy * n + i) * 2);
        const float u1 = static_cast<float>(hash2(seed, key) >> 8) * 0x1p-24f;
        const float u2 =
            (static_cast<float>(i) + static_cast<float>(hash2(seed, key + 1) >> 8) * 0x1p-24f) / static_cast<float>(n);
        glm::vec3 l, L;
        if (strategy == 0) {
          const EnvironmentMap::Sample es = env.sample({u1, u2});
          if (!(es.pdf > 0.0f)) continue;
          l = turn * es.direction;
          L = es.radiance;
        } else {
          glm::vec3 local;
          const float phi = 2.0f * std::numbers::pi_v<float> * u1;
          if (strategy == 1) {
            const float r = std::sqrt(u2);
            local = {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u2))};
          } else {
            const float t2 = a2 * u2 / std::max(1.0f - u2, 1e-7f);
            const float c = 1.0f / std::sqrt(1.0f + t2), sn = std::sqrt(std::max(0.0f, 1.0f - c * c));
            const glm::vec3 h(sn * std::cos(phi), sn * std::sin(phi), c);
            local = glm::reflect(-wo, h);
          }
          l = glm::normalize(local.x * frame.t + local.y * frame.b + local.z * frame.n);
          L = env.radiance(unturn * l);
        }
        const glm::vec3 wi = frame.to_local(l);
        const float p = pdf_sum(l, wi);
        if (!(p > 0.0f) || !std::isfinite(p)) continue;
        if (visible(l, std::numeric_limits<float>::infinity())) lit(l, L / (p * static_cast<float>(n)));
      }
    (void)s;
  }

  // Radiance towards the viewer at a hit; `towards_camera` is the camera's axis, pointing back at it.
  // The coat's mirror image of the pieces (TraceOptions::coat_mirror): a direction drawn from the GGX lobe (the
  // half vector by D(h)·cos θh), weighted f_coat·cos θi / pdf, and the radiance of the piece it meets. Where it
  // meets nothing, the lamps and the room are shade's own terms, so nothing is counted twice.
  Rgb coat_mirror(const Frame& frame, const glm::vec3& wo, const glm::vec3& origin, const glm::vec3& towards_camera,
                  const TraceOptions& options, std::uint32_t seed) const {
    const float alpha = scene.coat.roughness, a2 = alpha * alpha;
    const float u1 = static_cast<float>(hash2(seed, 0x6d697231u) >> 8) * 0x1p-24f;
    const float u2 = static_cast<float>(hash2(seed, 0x6d697232u) >> 8) * 0x1p-24f;
    const float t2 = a2 * u2 / std::max(1.0f - u2, 1e-7f);
    const float c = 1.0f / std::sqrt(1.0f + t2), sn = std::sqrt(std::max(0.0f, 1.0f - c * c));
    const float phi = 2.0f * std::numbers::pi_v<float> * u1;
    const glm::vec3 h(sn * std::cos(phi), sn * std::sin(phi), c);
    const glm::vec3 wi = glm::reflect(-wo, h);
    const float wo_h = glm::dot(wo, h);
    if (!(wi.z > 0.0f) || !(wo_h > 0.0f)) return Rgb(0.0f);
    const float c2 = c * c, k = a2 + (1.0f - c2) / c2;
    const float pdf = a2 / (std::numbers::pi_v<float> * c2 * c2 * k * k) * c / (4.0f * wo_h);
    if (!(pdf > 0.0f) || !std::isfinite(pdf)) return Rgb(0.0f);
    const Ray ray{origin, glm::normalize(wi.x * frame.t + wi.y * frame.b + wi.z * frame.n), 0.0f,
                  std::numeric_limits<float>::infinity()};
    Hit hit;
    if (!triangles.intersect(ray, hit)) return Rgb(0.0f);
    return coat_brdf->eval(wi, wo) * (wi.z / pdf) *
           shade(hit, ray, towards_camera, options, hash2(seed, 0x6d697233u), true);
  }

  Rgb shade(const Hit& hit, const Ray& ray, const glm::vec3& towards_camera, const TraceOptions& options,
            std::uint32_t seed, bool mirrored = false) const {
    const TracePiece& piece = scene.pieces[hit.instance];
    Surface s = surface(hit, ray.origin, ray.direction);
    const glm::vec3 to_viewer = -glm::normalize(ray.direction);
    // Seen from behind (an open shell's inside, a face the kiosk would cull): shade the side that faces the
    // viewer, as a thin lacquered sheet would look.
    if (glm::dot(s.geometric_normal, to_viewer) < 0.0f) {
      s.geometric_normal = -s.geometric_normal;
      s.shading_normal = -s.shading_normal;
    }
    // Interpolated normals can lean past the viewer near silhouettes; lean them back just enough.
    const float lean = glm::dot(s.shading_normal, to_viewer);
    if (lean < 1e-3f) s.shading_normal = glm::normalize(s.shading_normal + (1e-3f - lean) * to_viewer);

    const RgbaF texel = sample_bilinear(*piece.residual, s.uv);
    const Rgb rho(texel.r, texel.g, texel.b);
    const float p = piece.metal ? std::clamp(texel.a, 0.0f, 1.0f) : 0.0f;
    const Frame frame(s.shading_normal);
    const glm::vec3 wo = frame.to_local(to_viewer);
    // The frame a sphere map evaluates the glossy layers in (see TraceOptions::sphere_map_shading).
    const glm::vec3 reflected = glm::reflect(-to_viewer, s.shading_normal);
    const glm::vec3 map_normal = glm::normalize(reflected + towards_camera);
    const bool map_normal_ok = std::isfinite(map_normal.x + map_normal.y + map_normal.z);  // r = −a: the rim
    const Frame map_frame(map_normal_ok ? map_normal : s.shading_normal);
    const glm::vec3 map_wo = map_frame.to_local(towards_camera);
    const float ior = scene.coat.ior;
    const float t_o = options.coat_transmission ? coat_transmittance(ior, wo.z) : 1.0f;
    const Rgb& tint = scene.coat.tint;

    Rgb radiance = tint * (1.0f - p) * t_o * (options.coat_transmission ? hemispherical_transmittance : 1.0f) * rho *
                   scene.ambient * kInvPi;
    const glm::vec3 origin = s.position + offset * s.geometric_normal;
    // What one distant direction l with irradiance e adds, unshadowed.
    const auto lit = [&](const glm::vec3& l, const Rgb& e) {
      const glm::vec3 wi = frame.to_local(l);
      Rgb f(0.0f);
      if (wi.z > 0.0f) {
        const float t_i = options.coat_transmission ? coat_transmittance(ior, wi.z) : 1.0f;
        f = (1.0f - p) * t_i * t_o * kInvPi * rho * tint * wi.z;
      }
      if (options.sphere_map_shading) {
        const glm::vec3 map_wi = map_frame.to_local(l);
        if (map_wi.z > 0.0f) {
          Rgb glossy(0.0f);
          if (p > 0.0f) glossy += p * tint * piece.metal->eval(map_wi, map_wo);
          if (coat_brdf) glossy += coat_brdf->eval(map_wi, map_wo);
          f += glossy * map_wi.z;
        }
      } else if (wi.z > 0.0f) {
        Rgb glossy(0.0f);
        if (p > 0.0f) glossy += p * tint * piece.metal->eval(wi, wo);
        if (coat_brdf) glossy += coat_brdf->eval(wi, wo);
        f += glossy * wi.z;
      }
      radiance += f * e;
    };
    // A light below the shading horizon can still reach the map's frame; only then is it worth a shadow ray.
    const auto visible = [&](const glm::vec3& l, float t_max) {
      if (!options.shadows) return true;
      if (glm::dot(l, s.shading_normal) <= 0.0f) return true;
      return !triangles.occluded(Ray{origin, l, 0.0f, t_max});
    };
    for (const TraceLight& light : scene.lights) {
      glm::vec3 l = light.direction;
      Rgb e = light.irradiance;
      float t_max = std::numeric_limits<float>::infinity();
      if (light.kind == TraceLight::Kind::kPoint) {
        const glm::vec3 d = light.position - (options.distant_lights ? scene.light_origin : s.position);
        const float distance = glm::length(d);
        if (!(distance > 0.0f)) continue;
        l = d / distance;
        e /= light.falloff.x + light.falloff.y * distance + light.falloff.z * distance * distance;
        if (!options.distant_lights) t_max = distance;
      }
      if (visible(l, t_max)) lit(l, e);
    }
    if (scene.environment && options.environment_samples > 0)
      environment_light(s, frame, wo, options, seed, visible, lit);
    using CoatMirror = TraceOptions::CoatMirror;
    if (coat_brdf && !mirrored &&
        (options.coat_mirror == CoatMirror::kEveryPiece ||
         (options.coat_mirror == CoatMirror::kMirrorPieces && piece.mirror)))
      radiance += coat_mirror(frame, wo, origin, towards_camera, options, seed);
    return radiance;
  }
};

MakieTracer::MakieTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MakieTracer::~MakieTracer() = default;

Result<std::unique_ptr<MakieTracer>> MakieTracer::make(MakieScene scene, ThreadPool& pool) {
  if (scene.pieces.empty()) return Error{"ray tracer: the scene has no piece"};
  if (scene.lights.empty() && !scene.environment)
    return Error{"ray tracer: the scene has no lights (nothing would be seen)"};
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    TraceLight& l = scene.lights[i];
    const std::string name = "ray tracer: light " + std::to_string(i + 1);
    if (l.kind == TraceLight::Kind::kDirectional) {
      const float length = glm::length(l.direction);
      if (!(length > 0.0f) || !std::isfinite(length)) return Error{name + ": zero or non-finite direction"};
      l.direction /= length;
    } else if (!(l.falloff.x >= 0.0f && l.falloff.y >= 0.0f && l.falloff.z >= 0.0f &&
                 l.falloff.x + l.falloff.y + l.falloff.z > 0.0f)) {
      return Error{name + ": falloff kc, kl, kq must be non-negative and not all zero"};
    }
    if (!(glm::all(glm::greaterThanEqual(l.irradiance, Rgb(0.0f)))) ||
        !std::isfinite(l.irradiance.r + l.irradiance.g + l.irradiance.b))
      return Error{name + ": negative or non-finite irradiance"};
  }
  auto impl = std::make_unique<Impl>();
  float extent = 0.0f;
  for (std::size_t i = 0; i < scene.pieces.size(); ++i) {
    const TracePiece& piece = scene.pieces[i];
    const std::string name = "ray tracer: piece " + std::to_string(i + 1);
    if (!piece.mesh || piece.mesh->triangles.empty()) return Error{name + ": no mesh"};
    if (!piece.residual || piece.residual->empty()) return Error{name + ": no texture"};
    if (piece.mesh->normals.size() != piece.mesh->positions.size() ||
        piece.mesh->uvs.size() != piece.mesh->positions.size())
      return Error{name + ": the mesh needs a normal and a uv per vertex"};
    impl->triangles.add(*piece.mesh, piece.model);
    impl->normal_matrices.push_back(glm::transpose(glm::inverse(glm::mat3(piece.model))));
    for (const glm::vec3& p : piece.mesh->positions) {
      const glm::vec3 w = glm::vec3(piece.model * glm::vec4(p, 1.0f));
      extent = std::max({extent, std::abs(w.x), std::abs(w.y), std::abs(w.z)});
    }
  }
  impl->triangles.build(pool);
  // Float positions of a scene `extent` across are exact to ~extent·6e-8; start shadow rays a thousand times
  // further off the surface than that, which is still far below a texel on any piece.
  impl->offset = std::max(1e-7f, extent * 6e-5f);
  if (scene.coat.strength > 0.0f) impl->coat_brdf = make_clear_coat_brdf(scene.coat);
  // ∫ T(μ) 2μ dμ over the hemisphere for Schlick: 1 − F0 − (1 − F0)/21, since ∫₀¹ (1 − μ)⁵ 2μ dμ = 1/21.
  const float r = (scene.coat.ior - 1.0f) / (scene.coat.ior + 1.0f), f0 = r * r;
  impl->hemispherical_transmittance = 1.0f - f0 - (1.0f - f0) / 21.0f;
  impl->scene = std::move(scene);
  return std::unique_ptr<MakieTracer>(new MakieTracer(std::move(impl)));
}

ImageRgbaF MakieTracer::render(const glm::mat4& view, const glm::mat4& projection, int width, int height,
                               const TraceOptions& options, ThreadPool& pool, const TileProgress& progress) const {
  const Impl& m = *impl_;
  const RayCamera camera(view, projection, width, height);
  // The eye's +z in the room: the direction back towards the camera along its axis.
  const glm::vec3 towards_camera = glm::normalize(glm::transpose(glm::mat3(view)) * glm::vec3(0.0f, 0.0f, 1.0f));
  const int spp = std::clamp(options.spp, 1, kMaxSamplesPerPixel);
  return render_tiles(
      pool, width, height, spp,
      [&](int x, int y, std::span<const glm::vec2> samples, unsigned) {
        Rgb sum(0.0f);
        int hits = 0;
        const std::uint32_t pixel = hash2(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
        for (std::size_t k = 0; k < samples.size(); ++k) {
          const glm::vec2& sample = samples[k];
          const Ray ray = camera.primary(sample.x, sample.y);
          Hit hit;
          if (m.triangles.intersect(ray, hit)) {
            sum +=
                m.shade(hit, ray, towards_camera, options, hash2(pixel, static_cast<std::uint32_t>(k) ^ 0x9e3779b9u));
            ++hits;
          } else {
            sum += Rgb(m.scene.background.r, m.scene.background.g, m.scene.background.b);
          }
        }
        const float n = static_cast<float>(samples.size());
        return RgbaF{sum.r / n, sum.g / n, sum.b / n, static_cast<float>(hits) / n};
      },
      progress);
}

ImageRgbaF MakieTracer::surface_at_pixel_centres(const glm::mat4& view, const glm::mat4& projection, int width,
                                                 int height, ThreadPool& pool) const {
  const Impl& m = *impl_;
  const RayCamera camera(view, projection, width, height);
  return render_tiles(pool, width, height, 1, [&](int, int, std::span<const glm::vec2> samples, unsigned) {
    const Ray ray = camera.primary(samples[0].x, samples[0].y);
    Hit hit;
    if (!m.triangles.intersect(ray, hit)) return RgbaF{0.0f, 0.0f, 0.0f, 0.0f};
    const TracePiece& piece = m.scene.pieces[hit.instance];
    const Impl::Surface s = m.surface(hit, ray.origin, ray.direction);
    const float p = piece.metal ? std::clamp(sample_bilinear(*piece.residual, s.uv).a, 0.0f, 1.0f) : 0.0f;
    return RgbaF{p, 0.0f, 0.0f, 1.0f};
  });
}

MakieTracer::Counts MakieTracer::counts() const {
  return {impl_->triangles.triangle_count(), impl_->triangles.memory_bytes()};
}

}  // namespace urushi
