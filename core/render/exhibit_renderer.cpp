#include "core/render/exhibit_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/render/coat_transmittance.h"
#include "core/render/planar_reflection.h"
#include "core/render/radiance_resolve.h"
#include "core/render/shadow_mask.h"
#include "core/render/shadow_pass.h"
#include "core/spheremap/fast_spheremap.h"

namespace urushi {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool same_lights(std::span<const SphereLight> a, const std::vector<SphereLight>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const SphereLight &x = a[i], &y = b[i];
    if (x.kind != y.kind || x.direction != y.direction || x.position != y.position || x.colour != y.colour ||
        x.intensity != y.intensity || x.falloff != y.falloff)
      return false;
  }
  return true;
}

// Where a light shines from, for the Gouraud lighting of the urushi: exhibit lights are directional or distant
// points, so both become directions (the sphere maps treat them the same way).
glm::vec3 towards(const SphereLight& light) {
  return glm::normalize(light.kind == SphereLight::Kind::kDirectional ? light.direction : light.position);
}

}  // namespace

struct ExhibitRenderer::Impl {
  Impl(ThreadPool& p, int size, ClearCoat c)
      : pool(p), rasterizer(p), map_size(size), coat(c), coat_brdf(make_clear_coat_brdf(c)) {}

  // One BRDF's sphere map and the lights it was made for.
  struct Map {
    std::unique_ptr<FastSphereMap> maker;  // on the renderer's pool
    Framebuffer target;
    Texture texture;
    std::vector<SphereLight> lights;
    bool made = false;
    // The room's share (room_light.h), kept apart: it changes only when the camera turns relative to the room,
    // not when a lamp moves, and costs tens of lights.
    Framebuffer room_target;
    std::vector<SphereLight> room_lights;
  };

  ThreadPool& pool;
  Rasterizer rasterizer;
  int map_size;
  ClearCoat coat;
  KeyShadow shadow;                        // look.quality.shadows
  std::vector<LightShadow> light_shadows;  // and shadow_every_light
  BrdfPtr coat_brdf;
  std::vector<std::vector<glm::vec4>> colours;  // per piece: the urushi's light through the coat, per vertex
  std::map<const Brdf*, Map> maps;
  std::map<const Brdf*, Map> key_maps;     // the key light's alone, for its shadowed pass
  std::map<const Brdf*, Map> mirror_maps;  // every light mirrored, for a mirror's image (planar_reflection.h)
  Framebuffer frame;
  Framebuffer resolved;                 // the multisampled frame's box-filtered picture
  Framebuffer key_frame;                // the key light's shadowed pass
  Framebuffer mirror_frame;             // a mirror's image (planar_reflection.h), one sample a pixel
  std::vector<glm::vec4> mirror_alpha;  // per vertex of the face: 1 − F (planar_reflection.h)
  RenderTimes times;

  // Remakes the maps of `brdfs` whose lights changed, one after the other, each on the whole pool. (Making
  // several side by side, each by one thread alone, waited for the slowest: the coat's map, one mesh per light,
  // costs twice the metal's.)
  void update_maps(std::map<const Brdf*, Map>& cache, const std::vector<const Brdf*>& brdfs,
                   std::span<const SphereLight> lights, const RoomLight& room_light) {
    const std::span<const SphereLight> room = room_light.glossy;
    std::vector<std::pair<const Brdf*, Map*>> stale;
    for (const Brdf* brdf : brdfs) {
      Map& m = cache[brdf];
      if (!m.made || !same_lights(lights, m.lights) || !same_lights(room, m.room_lights)) stale.emplace_back(brdf, &m);
    }
    for (auto& [brdf, m] : stale) {
      if (m->target.width() != map_size) m->target = Framebuffer(map_size, map_size, Framebuffer::Format::kRgbaF);
      if (!m->maker) m->maker = std::make_unique<FastSphereMap>(pool);
      if (!room.empty() && (!same_lights(room, m->room_lights) || m->room_target.width() != map_size)) {
        if (m->room_target.width() != map_size)
          m->room_target = Framebuffer(map_size, map_size, Framebuffer::Format::kRgbaF);
        if (brdf == coat_brdf.get() && room_light.coat)
          room_light.coat->render({m->room_target.colourf_row(0), static_cast<std::size_t>(map_size) * map_size},
                                  map_size, room_light.eye_to_room, pool);
        else
          m->maker->render(*brdf, room, m->room_target);
      }
      m->room_lights.assign(room.begin(), room.end());
      m->maker->render(*brdf, lights, m->target);
      if (!room.empty())  // sphere maps add (§3.2): the lamps' map plus the room's
        for (int y = 0; y < map_size; ++y) {
          RgbaF* row = m->target.colourf_row(y);
          const RgbaF* add = m->room_target.colourf_row(y);
          for (int x = 0; x < map_size; ++x) {
            row[x].r += add[x].r;
            row[x].g += add[x].g;
            row[x].b += add[x].b;
          }
        }
      // What lies under the coat reaches the viewer through it: the metal's map carries the tint (the coat's
      // own map does not: it reflects at the surface).
      m->texture = FastSphereMap::texture(m->target, pool, brdf != coat_brdf.get() ? coat.tint : Rgb(1.0f));
      m->lights.assign(lights.begin(), lights.end());
      m->made = true;
    }
    times.sphere_maps_made += static_cast<int>(stale.size());
  }
};

ExhibitRenderer::ExhibitRenderer(ThreadPool& pool, int sphere_map_size, ClearCoat coat)
    : impl_(std::make_unique<Impl>(pool, sphere_map_size, coat)) {}
ExhibitRenderer::~ExhibitRenderer() = default;

const RenderTimes& ExhibitRenderer::last_times() const {
  return impl_->times;
}

const Texture* ExhibitRenderer::sphere_map(const Brdf* brdf) const {
  auto it = impl_->maps.find(brdf);
  return it == impl_->maps.end() || !it->second.made ? nullptr : &it->second.texture;
}

void ExhibitRenderer::render(std::span<const RenderPiece> pieces, std::span<const SphereLight> lights,
                             const glm::mat4& view, const glm::mat4& projection, const RenderLook& look, int width,
                             int height, ImageRgba8& out) {
  Impl& m = *impl_;
  m.times = {};
  auto start = std::chrono::steady_clock::now();
  std::vector<const Brdf*> brdfs;
  if (m.coat.strength > 0.0f) brdfs.push_back(m.coat_brdf.get());
  for (const RenderPiece& piece : pieces)
    if (piece.metal && std::find(brdfs.begin(), brdfs.end(), piece.metal) == brdfs.end()) brdfs.push_back(piece.metal);
  // Shadows with several lights: the key light gets a pass of its own, shadowed and added (shadow_pass.h).
  const bool every_light = look.quality.shadows && look.quality.shadow_every_light;
  const std::size_t key = look.quality.shadows && !every_light ? key_light(lights) : lights.size();
  // One lamp alone is its mask over the whole pass; beside other lights or a room, its own pass (the mask would
  // darken their share too).
  const bool split = key < lights.size() && (lights.size() > 1 || !look.room.empty());
  std::vector<SphereLight> rest, key_alone;
  for (std::size_t i = 0; i < lights.size(); ++i) (i == key ? key_alone : rest).push_back(lights[i]);
  const std::span<const SphereLight> first_lights = split ? std::span<const SphereLight>(rest) : lights;
  const bool transmittance = look.quality.coat_transmittance;
  // The room's light goes with the first pass: the key light's own pass is that lamp's alone.
  m.update_maps(m.maps, brdfs, first_lights, look.room);
  if (split) m.update_maps(m.key_maps, brdfs, key_alone, RoomLight{});
  const Texture* coat_map = m.coat.strength > 0.0f ? &m.maps[m.coat_brdf.get()].texture : nullptr;
  std::map<const Brdf*, const Texture*> metal_maps;
  for (const RenderPiece& piece : pieces)
    if (piece.metal) metal_maps[piece.metal] = &m.maps[piece.metal].texture;
  m.times.sphere_maps_ms = m.times.sphere_maps_made > 0 ? ms_since(start) : 0.0;

  start = std::chrono::steady_clock::now();
  // quality.samples: the pieces drawn multisampled (ARB_multisample, docs/fixed_function.md §17) and resolved
  // before the tone map, which then sees the box-filtered radiance of each pixel; the sphere maps stay
  // single-sampled in their own targets.
  const int samples = Framebuffer::is_sample_count(look.quality.samples) ? look.quality.samples : 1;
  if (m.frame.width() != width || m.frame.height() != height || m.frame.samples() != samples)
    m.frame = Framebuffer(width, height, Framebuffer::Format::kRgbaF, samples);

  DrawState state;
  state.projection = projection;
  state.normalize = true;
  state.depth_test = true;
  state.depth_func = DepthFunc::kLess;
  state.clamp_vertex_colour = false;  // HDR: the lights' radiance may exceed 1
  state.lighting.enabled = true;
  state.lighting.model_ambient = glm::vec4((look.ambient + look.room.ambient) * m.coat.tint * kInvPi, 1.0f);
  state.lighting.material.ambient = {1, 1, 1, 1};
  state.lighting.material.diffuse = {1, 1, 1, 1};
  const auto gouraud = [&](std::span<const SphereLight> these, std::span<const SphereLight> room) {
    std::vector<Light> result;
    for (const auto* set : {&these, &room})
      for (const SphereLight& l : *set) {
        Light light;
        light.position = glm::vec4(towards(l), 0.0f);
        light.diffuse = glm::vec4(l.colour * m.coat.tint * (l.intensity * kInvPi), 1.0f);  // through the coat
        result.push_back(light);
      }
    return result;
  };
  // With the coat's transmittance the urushi's light is the kiosk's own per-vertex colour (lighting off,
  // coat_transmittance.h); the lamps and the room's lights stay apart until then.
  const auto diffuse_of = [&](std::span<const SphereLight> these, std::span<const SphereLight> room) {
    std::vector<SphereLight> all(these.begin(), these.end());
    all.insert(all.end(), room.begin(), room.end());
    return all;
  };
  const std::vector<SphereLight> diffuse_lights = diffuse_of(first_lights, look.room.diffuse);
  const glm::vec3 first_ambient = look.ambient + look.room.ambient;
  if (transmittance) {
    state.lighting.enabled = false;
    m.colours.resize(pieces.size());
  } else {
    state.lighting.lights = gouraud(first_lights, look.room.diffuse);
  }
  TextureUnit& urushi = state.units[0];
  urushi.env = TexEnv::kModulate;
  urushi.filter = Filter::kLinearMipmapLinear;
  TextureUnit& metal = state.units[1];
  metal.env = TexEnv::kCombineInterpolate;
  metal.texgen = TexGen::kSphereMap;
  metal.filter = Filter::kLinear;
  metal.wrap_s = metal.wrap_t = Wrap::kClampToEdge;
  TextureUnit& coat = state.units[2];
  coat.texture = coat_map;
  coat.env = TexEnv::kAdd;
  coat.texgen = TexGen::kSphereMap;
  coat.filter = Filter::kLinear;
  coat.wrap_s = coat.wrap_t = Wrap::kClampToEdge;
  TextureUnit shadow;
  if (key < lights.size()) {
    render_key_shadow(m.rasterizer, pieces, view, towards(lights[key]), look.quality.shadow_map_size, m.shadow);
    shadow = {&m.shadow.texture,  TexEnv::kModulate,  TexGen::kEyeLinear,  Filter::kLinear,
              Wrap::kClampToEdge, Wrap::kClampToEdge, m.shadow.eye_planes, ShadowCompare::kLequal};
    if (!split) state.units[3] = shadow;  // one lamp and no room: its mask is the whole picture's but the dim ambient
  }
  // The first draw clears each tile just before drawing into it, while the tile is in the cache.
  const Rasterizer::ClearValues clear{look.background, 1.0f};
  const Rasterizer::ClearValues* clear_first = &clear;
  // Nearest piece first: the pieces are opaque and depth-tested, so a farther piece's fragments behind a nearer
  // one fail the depth test in the tile pass's coverage phase and are never shaded (drawn in the exhibit's
  // order, the tray's fragments under the box and the cup were shaded and then overwritten: a third of the
  // frame's shading). The picture is the same but where two pieces' depths tie exactly.
  std::vector<std::pair<float, std::size_t>> order;  // (eye-space z of the piece's box centre, index)
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const RenderPiece& piece = pieces[i];
    if (!piece.mesh || !piece.residual) continue;
    const Bounds box = piece.bounds ? *piece.bounds : bounds(*piece.mesh);
    const glm::vec4 centre = view * piece.model * glm::vec4(0.5f * (box.min + box.max), 1.0f);
    const float depth = -centre.z;  // the camera looks down −z: nearer is less −z
    // A NaN would break the sort's ordering: such a piece (a broken placement) is drawn last, as the far ones.
    order.emplace_back(std::isfinite(depth) ? depth : std::numeric_limits<float>::infinity(), i);
  }
  std::sort(order.begin(), order.end());
  // One piece into `target`: GL's lighting, or with the coat's transmittance the kiosk's own per-vertex colour of
  // `diffuse` and `ambient` through the coat.
  int anisotropy = look.quality.anisotropy;  // trilinear in a mirror's image: F of its radiance, seen obliquely
  const auto draw_piece = [&](std::size_t index, std::span<const SphereLight> diffuse, const glm::vec3& ambient,
                              const glm::mat4& eye_from_room, Framebuffer& target,
                              const Rasterizer::ClearValues* clear_values) {
    const RenderPiece& piece = pieces[index];
    state.model_view = eye_from_room * piece.model;
    urushi.texture = piece.residual;
    // The makie texture is what oblique views blur (the lid's gold waves). A plain urushi's residual is 4×4 texels
    // of one colour (exhibit_scene.cpp), which the elliptical filter would only average with itself, at the cost
    // of a makie texture over a tray that fills half the frame; the sphere maps are magnified, where the filter
    // only widens bilinear's footprint. Those stay isotropic.
    urushi.max_anisotropy = piece.residual->width() * piece.residual->height() > 16 ? anisotropy : 1;
    state.cull = piece.closed ? CullFace::kBack : CullFace::kNone;
    if (transmittance) {
      coated_urushi_colours(*piece.mesh, state.model_view, diffuse, ambient, m.coat.tint, m.coat.ior, m.pool,
                            m.colours[index]);
      VertexArrays arrays;
      arrays.positions = piece.mesh->positions;
      arrays.normals = piece.mesh->normals;
      arrays.uvs = piece.mesh->uvs;
      arrays.triangles = piece.mesh->triangles;
      arrays.colours = m.colours[index];
      m.rasterizer.draw(arrays, state, target, clear_values);
    } else {
      m.rasterizer.draw(*piece.mesh, state, target, clear_values);
    }
    m.times.fragments_shaded += m.rasterizer.last_draw().fragments_shaded;
  };
  for (const auto& [depth, index] : order) {
    metal.texture = pieces[index].metal ? metal_maps[pieces[index].metal] : nullptr;
    draw_piece(index, diffuse_lights, first_ambient, view, m.frame, clear_first);
    clear_first = nullptr;
  }
  if (clear_first) m.rasterizer.clear(m.frame, look.background, 1.0f);
  if (split) {
    // The key light's pass: its Gouraud light and sphere maps alone, MODULATEd by the shadow map, drawn as the
    // first pass is into a frame of its own and added. INTERPOLATE and ADD are linear in the light, so
    // unshadowed pixels get the sum of all the lights, as the one pass gives them.
    if (m.key_frame.width() != width || m.key_frame.height() != height || m.key_frame.samples() != samples)
      m.key_frame = Framebuffer(width, height, Framebuffer::Format::kRgbaF, samples);
    if (!transmittance) state.lighting.lights = gouraud(key_alone, {});
    state.lighting.model_ambient = {0, 0, 0, 1};
    state.units[2].texture = m.coat.strength > 0.0f ? &m.key_maps[m.coat_brdf.get()].texture : nullptr;
    state.units[3] = shadow;
    const Rasterizer::ClearValues black{{0, 0, 0, 0}, 1.0f};
    const Rasterizer::ClearValues* clear_key = &black;
    for (const auto& [depth, index] : order) {
      metal.texture = pieces[index].metal ? &m.key_maps[pieces[index].metal].texture : nullptr;
      draw_piece(index, key_alone, glm::vec3(0.0f), view, m.key_frame, clear_key);
      clear_key = nullptr;
    }
    if (clear_key) m.rasterizer.clear(m.key_frame, black.colour, black.depth);
    // Summed sample by sample: the resolve's clamp at zero (radiance_resolve.h) is of the lights' sum.
    add_samples(m.key_frame, m.frame, m.pool);
  }
  if (samples > 1) resolve_radiance(m.frame, m.resolved, m.pool);
  Framebuffer& picture = samples > 1 ? m.resolved : m.frame;
  if (every_light) {
    m.light_shadows.resize(lights.size() + look.room.diffuse.size());
    for (std::size_t i = 0; i < lights.size(); ++i) set_light(lights[i], towards(lights[i]), m.light_shadows[i]);
    choose_casting_lamps(std::span(m.light_shadows).first(lights.size()), look.quality.shadow_min_share);
    for (std::size_t i = 0; i < lights.size(); ++i)
      if (m.light_shadows[i].casts)
        render_key_shadow(m.rasterizer, pieces, view, towards(lights[i]), look.quality.shadow_map_size,
                          m.light_shadows[i].map);
    // The room's light is part of each pixel's radiance, never hidden by a lamp's shadow.
    for (std::size_t i = 0; i < look.room.diffuse.size(); ++i) {
      LightShadow& room = m.light_shadows[lights.size() + i];
      set_light(look.room.diffuse[i], towards(look.room.diffuse[i]), room);
      room.casts = false;
    }
    apply_shadow_masks(picture, projection, m.light_shadows, m.pool);
  }
  // Planar reflections (planar_reflection.h), after the shadow masks: a shadow on the tray's floor does not
  // darken what the floor mirrors.
  if (look.quality.reflections)
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const RenderPiece& mirror = pieces[i];
      if (!mirror.mirror_face || mirror.mirror_face->triangles.empty() || !mirror.mesh || !mirror.residual) continue;
      const glm::mat4 mirror_view_matrix = view * mirror.model;
      const Bounds box = mirror.bounds ? *mirror.bounds : bounds(*mirror.mesh);
      // A ten-thousandth of the mirror's size: far above the float error of its face in eye space (about 1e-7 of
      // the distance), far below what a viewer could see cut off the mirrored pieces' bases.
      const float margin = 1e-4f * glm::length(glm::mat3(mirror_view_matrix) * (box.max - box.min));
      const std::optional<MirrorView> mv = mirror_view(mirror_view_matrix, mirror.mirror_plane, margin);
      if (!mv) continue;  // the camera is beneath the face
      const std::vector<SphereLight> mirrored = mirrored_lights(lights, mv->reflect);
      const RoomLight room = mirrored_room(look.room, mv->reflect);
      m.update_maps(m.mirror_maps, brdfs, mirrored, room);
      // One sample a pixel, added to the resolved picture: the image is a few percent of the floor's radiance
      // (F ≈ 0.05–0.1 at the kiosk's angles), where its aliased edges do not show, for a quarter of the
      // multisampled coverage and a framebuffer a quarter the size.
      Framebuffer& image = m.mirror_frame;
      if (image.width() != width || image.height() != height)
        image = Framebuffer(width, height, Framebuffer::Format::kRgbaF);
      m.rasterizer.clear(image, {0, 0, 0, 0}, 1.0f, 0);
      // 1. The face's visible pixels: every piece's depth, then the face drawn again (the same triangles
      // through the same matrices: the same depths, which LEQUAL passes) marking the stencil.
      DrawState depth_only;
      depth_only.projection = projection;
      depth_only.depth_test = true;
      depth_only.colour_write = false;
      for (const auto& [depth, index] : order) {
        depth_only.model_view = view * pieces[index].model;
        depth_only.cull = pieces[index].closed ? CullFace::kBack : CullFace::kNone;
        m.rasterizer.draw(*pieces[index].mesh, depth_only, image);
      }
      DrawState mark;
      mark.projection = projection;
      mark.model_view = mirror_view_matrix;
      mark.depth_test = true;
      mark.depth_func = DepthFunc::kLequal;
      mark.depth_write = false;
      mark.colour_write = false;
      mark.stencil.enabled = true;
      mark.stencil.func = StencilFunc::kAlways;
      mark.stencil.ref = 1;
      mark.stencil.pass = StencilOp::kReplace;
      m.rasterizer.draw(*mirror.mirror_face, mark, image);
      image.clear_depth(1.0f);
      // 2. Every piece mirrored, under the mirrored lights, within the stencil, nothing from beneath the face.
      const DrawState real = state;
      state.front_ccw = false;
      state.clip_plane_enabled = true;
      state.clip_plane = mv->clip;
      state.stencil.enabled = true;
      state.stencil.func = StencilFunc::kEqual;
      state.stencil.ref = 1;
      state.units[3] = {};
      state.lighting.model_ambient = glm::vec4(first_ambient * m.coat.tint * kInvPi, 1.0f);
      if (!transmittance) state.lighting.lights = gouraud(mirrored, room.diffuse);
      state.units[2].texture = m.coat.strength > 0.0f ? &m.mirror_maps[m.coat_brdf.get()].texture : nullptr;
      const std::vector<SphereLight> mirrored_diffuse = diffuse_of(mirrored, room.diffuse);
      const glm::mat4 mirrored_view = mv->reflect * view;
      anisotropy = 1;
      for (const auto& [depth, index] : order) {
        metal.texture = pieces[index].metal ? &m.mirror_maps[pieces[index].metal].texture : nullptr;
        draw_piece(index, mirrored_diffuse, first_ambient, mirrored_view, image, nullptr);
      }
      state = real;
      anisotropy = look.quality.anisotropy;
      // 3. The image weighted by the coat's Fresnel at the mirror: colour 0, alpha 1 − F, blended.
      mirror_weights(*mirror.mirror_face, mirror_view_matrix, mv->plane, m.coat.ior, m.coat.strength, m.mirror_alpha);
      DrawState weight;
      weight.projection = projection;
      weight.model_view = mirror_view_matrix;
      weight.blend = Blend::kAlpha;
      VertexArrays face;
      face.positions = mirror.mirror_face->positions;
      face.normals = mirror.mirror_face->normals;
      face.uvs = mirror.mirror_face->uvs;
      face.colours = m.mirror_alpha;
      face.triangles = mirror.mirror_face->triangles;
      m.rasterizer.draw(face, weight, image);
      // 4. Added to the picture: radiance = face + F·mirrored.
      add_samples(image, picture, m.pool);
    }
  m.times.raster_ms = ms_since(start);

  start = std::chrono::steady_clock::now();
  look.tone.apply(picture, out, m.pool);
  m.times.tone_ms = ms_since(start);
}

}  // namespace urushi
