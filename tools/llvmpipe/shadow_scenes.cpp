// The shadow-map conformance scenes (docs/fixed_function.md §18): a sphere over a plane, its depth drawn first
// from the light by urushi (a depth-only draw) and taken over as a depth texture, then the scene drawn from the
// camera with the map on unit 1 through eye-linear texgen and ARB_shadow's LEQUAL comparison, MODULATEing the
// lit, textured colour. The harness renders every textured scene with each filter, so the comparison is measured
// with NEAREST and with LINEAR filtering. GlReference uploads the same depth map (GL_DEPTH_COMPONENT32F).
#include <glm/gtc/matrix_transform.hpp>

#include "core/base/thread_pool.h"
#include "core/geometry/shapes.h"
#include "core/raster/camera.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/render/shadow_maps.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi::conformance {
namespace {

constexpr int kMapSize = 256;

// The sphere (radius 0.6, centre 0.75 above the plane) and a 4×4 plane at y = 0 in one mesh.
Mesh sphere_over_plane() {
  Mesh mesh = make_sphere(0.6f, 64, 32);
  for (glm::vec3& p : mesh.positions) p.y += 0.75f;
  for (glm::vec2& uv : mesh.uvs) uv *= glm::vec2(4.0f, 2.0f);
  const int cells = 24;
  const auto first = static_cast<unsigned>(mesh.positions.size());
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const float u = static_cast<float>(i) / cells, v = static_cast<float>(j) / cells;
      mesh.positions.push_back({4 * u - 2, 0, 2 - 4 * v});
      mesh.normals.push_back({0, 1, 0});
      mesh.uvs.push_back({3 * u, 3 * v});
    }
  }
  auto at = [&](int i, int j) { return first + static_cast<unsigned>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

ImageRgba8 make_tiles(int size) {
  ImageRgba8 image(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool odd = (((x >> 4) ^ (y >> 4)) & 1) != 0;
      const auto g = static_cast<std::uint8_t>(odd ? 200 : 150 + (x * 7 + y * 3) % 40);
      image.row(y)[static_cast<std::size_t>(x)] = {g, static_cast<std::uint8_t>(odd ? 180 : 120), 110, 255};
    }
  return image;
}

// `spot`: a point light with a perspective projection (q varies: the divide by q is measured); otherwise the
// kiosk's case, a directional light with the fitted orthographic projection.
Status shadow_map_scene(SceneSetup& scene, bool spot) {
  scene.width = 640;
  scene.height = 480;
  scene.clear = {0.05f, 0.05f, 0.06f, 1};
  scene.mesh = sphere_over_plane();
  const glm::vec3 towards_light = glm::normalize(glm::vec3(0.5f, 1.0f, 0.35f));
  ShadowProjection light = fit_directional_shadow(towards_light, {0, 0.5f, 0}, 2.3f);
  if (spot) {
    light.view = glm::lookAt(glm::vec3(1.2f, 3.0f, 0.9f), glm::vec3(0, 0.3f, 0), glm::vec3(0, 1, 0));
    light.projection = glm::perspective(glm::radians(70.0f), 1.0f, 1.5f, 6.0f);
  }

  // The first draw: depth only, from the light.
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer map(kMapSize, kMapSize);
  DrawState depth_pass;
  depth_pass.model_view = light.view;
  depth_pass.projection = light.projection;
  depth_pass.depth_test = true;
  depth_pass.colour_write = false;
  const Rasterizer::ClearValues clear{{0, 0, 0, 1}, 1.0f};
  rasterizer.draw(scene.mesh, depth_pass, map, &clear);
  auto depth = Texture::from_depth(map, "shadow map");
  if (!depth) return depth.error();
  const Texture* shadow = scene.add_texture(std::move(*depth));
  const Texture* tiles = nullptr;
  auto image = Texture::from_image(make_tiles(128), true, "conformance texture");
  if (!image) return image.error();
  tiles = scene.add_texture(std::move(*image));

  ViewSpec view;
  view.eye = {0.4f, 2.2f, 3.4f};
  view.target = {0, 0.3f, 0};
  view.fov_y_degrees = 45;
  view.near = 1;
  view.far = 9;
  scene.state.model_view = model_view_matrix(view);
  scene.state.projection = projection_matrix(view, scene.width, scene.height);
  scene.state.depth_test = true;
  scene.state.lighting.enabled = true;
  Light sun;
  sun.position = scene.state.model_view * glm::vec4(towards_light, 0.0f);
  sun.diffuse = {0.9f, 0.85f, 0.8f, 1};
  scene.state.lighting.lights = {sun};
  scene.state.lighting.model_ambient = {0.25f, 0.25f, 0.3f, 1};
  scene.state.units[0] = {tiles, TexEnv::kModulate, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  TextureUnit& unit = scene.state.units[1];
  unit.texture = shadow;
  unit.env = TexEnv::kModulate;
  unit.texgen = TexGen::kEyeLinear;
  unit.wrap_s = unit.wrap_t = Wrap::kClampToEdge;
  unit.compare = ShadowCompare::kLequal;
  unit.eye_planes = shadow_eye_planes(light, scene.state.model_view, spot ? 0.002f : 0.004f);
  return {};
}

}  // namespace

std::vector<ConformanceScene> shadow_scenes() {
  return {
      {"shadow-map",
       "sphere over a plane, depth texture from a depth-only draw, EYE_LINEAR texgen, LEQUAL compare",
       [](SceneSetup& s) { return shadow_map_scene(s, false); },
       {}},
      {"shadow-map-spot",
       "the same lit by a spot light: perspective light projection, the divide by q per fragment",
       [](SceneSetup& s) { return shadow_map_scene(s, true); },
       {}},
      // Multisampled, the sphere's silhouette over the plane has samples shaded at pixel centres off the
      // triangle, with extrapolated r/q and (s, t) going past the map: the sampler's clamps at the edge.
      {"shadow-map-4x",
       "the shadow-map scene multisampled: the comparison at the pixel centre, per sample resolved",
       [](SceneSetup& s) {
         const Status status = shadow_map_scene(s, false);
         s.samples = 4;
         return status;
       },
       {}},
      {"shadow-map-spot-4x",
       "the spot-lit shadow-map scene multisampled",
       [](SceneSetup& s) {
         const Status status = shadow_map_scene(s, true);
         s.samples = 4;
         return status;
       },
       {}},
  };
}

}  // namespace urushi::conformance
