#include "core/nashiji/nashiji_tracer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/nashiji/coat_lanes.h"
#include "core/nashiji/coat_slab.h"
#include "core/nashiji/distribution.h"
#include "core/raytrace/bvh.h"
#include "core/raytrace/camera.h"

namespace urushi {
namespace {

// A curved piece's shading normal is bent to face the eye at least this much (shade_piece): below it the
// interpolated normal of a silhouette triangle would see the coat from behind.
constexpr float kGrazingCos = 0.02f;
// Shadow rays towards the lights start this far off a curved piece (times its size), along the face's normal:
// well above float's rounding of a hit on a piece centimetres wide, well below the coat's thickness.
constexpr float kShadowOffset = 1e-5f;

// shade_piece keeps a point's lights in arrays of kMaxNashijiLights on the stack.
Status check_light_limit(std::size_t count) {
  if (count <= kMaxNashijiLights) return {};
  return Error{"nashiji: " + std::to_string(count) + " lights, at most " + std::to_string(kMaxNashijiLights)};
}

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
  return {std::clamp(static_cast<int>(std::floor(lo.x)) - 1, 0, width),
          std::clamp(static_cast<int>(std::floor(lo.y)) - 1, 0, height),
          std::clamp(static_cast<int>(std::ceil(hi.x)) + 1, 0, width),
          std::clamp(static_cast<int>(std::ceil(hi.y)) + 1, 0, height)};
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

  SlabShading shading() const { return {options.flake_roughness, options.ambient}; }

  void set_lights(std::vector<TraceLight> room) {
    room_lights = std::move(room);
    if (!panel) return;
    const glm::mat3 to_slab(room_to_slab);
    lights.clear();
    directional.clear();
    for (TraceLight l : room_lights) {
      if (l.kind == TraceLight::Kind::kPoint)
        l.position = glm::vec3(room_to_slab * glm::vec4(l.position, 1.0f));
      else
        l.direction = glm::normalize(to_slab * l.direction);
      lights.push_back(l);
      directional.push_back(l.kind == TraceLight::Kind::kPoint ? Directional{} : panel->directional(l));
    }
  }

  // The flat panel along the camera ray o + t·d (slab frame, d unit), or −1 where it misses the panel.
  Rgb shade_panel(const glm::vec3& o, const glm::vec3& d) const {
    glm::vec3 p;
    if (!panel_point(o, d, p)) return Rgb(-1.0f);
    return panel->shade<true>(p, d, glm::mat2(1.0f), true, lights, directional, shading());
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
    glm::vec3 n =
        piece.normal_matrix * (b0 * mesh.normals[tri.x] + hit.b1 * mesh.normals[tri.y] + hit.b2 * mesh.normals[tri.z]);
    n = glm::normalize(n);
    if (glm::dot(n, d) > 0.0f && glm::dot(geometric, d) > 0.0f) n = -n;  // a shell seen from its back
    // Near a silhouette the interpolated normal can turn away from the eye though the face does not: it is
    // bent towards the eye until it faces it at kGrazingCos, so that the coat there is seen at grazing
    // incidence (its Fresnel mirror), never as a black hole.
    if (const float c = glm::dot(n, -d); c < kGrazingCos) n = glm::normalize(n + (kGrazingCos - c) * -d);
    glm::vec3 tangent = pu - n * glm::dot(n, pu);
    if (!(glm::dot(tangent, tangent) > 1e-20f))
      tangent = glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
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
    const glm::mat2 k =
        flakes ? glm::mat2(static_cast<float>(lengths.x), 0.0f, 0.0f, static_cast<float>(lengths.y)) * glm::inverse(m)
               : glm::mat2(1.0f);
    auto local = [&](const glm::vec3& w) {
      return glm::vec3(glm::dot(w, tangent), glm::dot(w, bitangent), glm::dot(w, n));
    };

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
                             std::span(pre.data(), room_lights.size()), shading());
  }
};

NashijiTracer::NashijiTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NashijiTracer::~NashijiTracer() = default;

Result<std::unique_ptr<NashijiTracer>> NashijiTracer::make(const NashijiPanel& panel, std::vector<TraceLight> lights,
                                                           const NashijiOptions& options, ThreadPool& pool) {
  if (lights.empty()) return Error{"nashiji: the scene has no lights (nothing would sparkle)"};
  if (Status limit = check_light_limit(lights.size()); !limit) return limit.error();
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
  if (Status limit = check_light_limit(lights.size()); !limit) return limit.error();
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
  if (Status limit = check_light_limit(lights.size()); !limit) return limit.error();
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
    impl->corners.push_back(
        {c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z});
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
        glm::vec3 room[4] = {glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, -1.0f),
                             glm::vec3(0.0f, 0.0f, -1.0f)};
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
        if (live) coat.shade_lanes(p, d, live, m.lights, m.directional, m.shading(), colour);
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

Status NashijiTracer::set_lights(std::vector<TraceLight> lights) {
  if (Status limit = check_light_limit(lights.size()); !limit) return limit;
  impl_->set_lights(std::move(lights));
  return {};
}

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
const NashijiOptions& NashijiTracer::options() const {
  return impl_->options;
}
void NashijiTracer::set_samples_per_pixel(int spp) {
  impl_->options.spp = std::max(1, spp);
}

}  // namespace urushi
