// The conformance scenes, one function each. The makie-bowl scenes are built by the kiosk's own
// prepare_makie_pass(), so they are exactly what `urushi render` draws; the others are small synthetic draws that
// isolate one part of the pipeline, with procedural textures (no files) whose every mip level has detail.
#include "tools/llvmpipe/scenes.h"

#include <cmath>
#include <cstdint>
#include <glm/gtc/matrix_transform.hpp>

#include "core/base/hash.h"
#include "core/demo/demo_assets.h"
#include "core/geometry/shapes.h"
#include "core/raster/camera.h"
#include "core/render/makie_pass.h"

namespace urushi::conformance {

VertexArrays SceneSetup::arrays() const {
  VertexArrays a;
  a.positions = mesh.positions;
  a.normals = mesh.normals;
  a.uvs = mesh.uvs;
  a.colours = colours;
  a.triangles = mesh.triangles;
  return a;
}

VertexArrays ScenePass::arrays() const {
  VertexArrays a;
  a.positions = mesh.positions;
  a.normals = mesh.normals;
  a.uvs = mesh.uvs;
  a.colours = colours;
  a.triangles = mesh.triangles;
  return a;
}

std::vector<SceneDraw> SceneSetup::draws() const {
  std::vector<SceneDraw> out;
  for (const ScenePass& pass : before) out.push_back({pass.arrays(), pass.state});
  out.push_back({arrays(), state});
  return out;
}

const Texture* SceneSetup::add_texture(Texture texture) {
  textures.push_back(std::make_unique<Texture>(std::move(texture)));
  return textures.back().get();
}

void SceneSetup::set_filter(Filter filter) {
  for (TextureUnit& unit : state.units)
    if (unit.texture) unit.filter = filter;
  for (ScenePass& pass : before)
    for (TextureUnit& unit : pass.state.units)
      if (unit.texture) unit.filter = filter;
}

bool SceneSetup::textured() const {
  for (const SceneDraw& draw : draws())
    for (const TextureUnit& unit : draw.state.units)
      if (unit.texture) return true;
  return false;
}

const char* filter_name(Filter filter) {
  switch (filter) {
    case Filter::kNearest:
      return "nearest";
    case Filter::kLinear:
      return "bilinear";
    case Filter::kLinearMipmapLinear:
      return "trilinear";
  }
  return "?";
}

CoverageDraw coverage_draw(const SceneSetup& scene) {
  CoverageDraw d{scene.draws()};
  for (SceneDraw& draw : d.draws) {
    draw.arrays.colours = {};
    draw.state.units = {};
    draw.state.lighting.enabled = false;
    draw.state.colour = {1, 1, 1, 1};
    draw.state.blend = Blend::kOff;
  }
  return d;
}

namespace {

constexpr int kWidth = 640, kHeight = 480;

std::uint8_t to8(int v) {
  return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
}

// A 256² picture with detail at every scale: a 16-texel checker of two colours, one-texel white grid lines,
// fine diagonal hatching, a gradient and per-texel noise, so that each filter and mip level looks different.
ImageRgba8 make_detail_texture(int size, int divide = 1) {
  ImageRgba8 image(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      bool odd = (((x >> 4) ^ (y >> 4)) & 1) != 0;
      int r = odd ? 200 : 30, g = odd ? 70 : 100, b = odd ? 40 : 210;
      if (x % 16 == 0 || y % 16 == 0) r = g = b = 250;
      if ((x + y) % 4 == 0) r = r * 3 / 4, g = g * 3 / 4, b = b * 3 / 4;
      r += x / 8 - 16;
      b += y / 8 - 16;
      int n = static_cast<int>(hash2(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)) % 25) - 12;
      image.at(x, y) = {to8((r + n) / divide), to8((g + n) / divide), to8((b - n) / divide), 255};
    }
  }
  return image;
}

Status add(SceneSetup& scene, const ImageRgba8& image, bool mipmapped, const Texture*& out) {
  auto texture = Texture::from_image(image, mipmapped, "conformance texture");
  if (!texture) return texture.error();
  out = scene.add_texture(std::move(*texture));
  return {};
}

void set_view(SceneSetup& scene, const ViewSpec& view) {
  scene.state.model_view = model_view_matrix(view);
  scene.state.projection = projection_matrix(view, scene.width, scene.height);
}

// A `cells`×`cells` grid in the z = 0 plane from (-half, -half) to (half, half), normal +z, uv 0..tiles.
Mesh make_grid(int cells, float half, float tiles) {
  Mesh mesh;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      float u = static_cast<float>(i) / static_cast<float>(cells),
            v = static_cast<float>(j) / static_cast<float>(cells);
      mesh.positions.push_back({(2 * u - 1) * half, (2 * v - 1) * half, 0});
      mesh.normals.push_back({0, 0, 1});
      mesh.uvs.push_back({u * tiles, v * tiles});
    }
  }
  auto at = [&](int i, int j) { return static_cast<unsigned>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

// The kiosk's makie pass, as `urushi render` sets it up with these options.
Status from_render_options(const MakiePassOptions& options, SceneSetup& out) {
  MakiePass scene;
  if (Status s = prepare_makie_pass(options, scene); !s) return s;
  out.width = scene.width;
  out.height = scene.height;
  out.clear = scene.background;
  out.state = scene.state;
  for (TextureUnit& unit : out.state.units) {
    if (unit.texture == &scene.texture)
      unit.texture = out.add_texture(std::move(scene.texture));
    else if (unit.texture == &scene.spheremap)
      unit.texture = out.add_texture(std::move(scene.spheremap));
  }
  out.mesh = std::move(scene.mesh);
  return {};
}

MakiePassOptions bowl_options() {
  MakiePassOptions o;
  o.width = kWidth;
  o.height = kHeight;
  return o;
}

// An asymmetric picture whose right answer is known: a 4×4 texture (top row green, bottom row red, the middle
// rows blue on the left and yellow on the right) on a quad in the top-left quarter of a 64×32 viewport.
Status orientation(SceneSetup& scene) {
  scene.width = 64;
  scene.height = 32;
  scene.clear = {0.2f, 0.2f, 0.2f, 1};
  ImageRgba8 image(4, 4);
  for (int x = 0; x < 4; ++x) {
    image.at(x, 0) = {0, 255, 0, 255};
    image.at(x, 1) = image.at(x, 2) = x < 2 ? Rgba8{0, 0, 255, 255} : Rgba8{255, 255, 0, 255};
    image.at(x, 3) = {255, 0, 0, 255};
  }
  const Texture* texture = nullptr;
  if (Status s = add(scene, image, false, texture); !s) return s;
  // Window coordinates, y up: the quad covers x in [0, 32], y in [16, 32], the top-left of the picture.
  scene.mesh.positions = {{0, 16, 0}, {32, 16, 0}, {32, 32, 0}, {0, 32, 0}};
  scene.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  scene.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  scene.state.projection = glm::ortho(0.0f, 64.0f, 0.0f, 32.0f, -1.0f, 1.0f);
  scene.state.units[0] = {texture,          TexEnv::kReplace,   TexGen::kNone,
                          Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge};
  return {};
}

// Shared edges and exact ties: a 16×16 grid of 8-pixel cells on pixel centres, inner vertices jittered by
// quarter pixels, drawn additively at 1/4 intensity with the depth test off, in window coordinates. Every
// pixel of the grid must be hit exactly once (64); a gap shows the clear colour, a double hit 128.
Status fill_rule(SceneSetup& scene) {
  scene.width = scene.height = 128;
  scene.clear = {0, 0, 0, 1};
  const int n = 16;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      float x = 8.0f * static_cast<float>(i) + 0.5f, y = 8.0f * static_cast<float>(j) + 0.5f;
      if (i > 0 && i < n && j > 0 && j < n) {
        std::uint32_t h = hash2(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
        x += 0.25f * static_cast<float>(static_cast<int>(h % 9) - 4);
        y += 0.25f * static_cast<float>(static_cast<int>((h >> 8) % 9) - 4);
      }
      scene.mesh.positions.push_back({x, y, 0});
    }
  }
  auto at = [&](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        scene.mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        scene.mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      } else {  // the other diagonal, and clockwise, so both windings meet the tie rule
        scene.mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
        scene.mesh.triangles.push_back({at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
      }
    }
  }
  scene.state.projection = glm::ortho(0.0f, 128.0f, 0.0f, 128.0f, -1.0f, 1.0f);
  scene.state.colour = {0.25f, 0.25f, 0.25f, 1};
  scene.state.blend = Blend::kAdditive;
  return {};
}

// A long plane seen at a grazing angle, the texture tiled 24 times: magnification in front, strong and
// anisotropic minification towards the horizon, and two large triangles to stress perspective division.
Status perspective_quad(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.45f, 0.62f, 0.85f, 1};
  const Texture* texture = nullptr;
  if (Status s = add(scene, make_detail_texture(256), true, texture); !s) return s;
  scene.mesh.positions = {{-12, 0, 1.5f}, {12, 0, 1.5f}, {12, 0, -60}, {-12, 0, -60}};
  scene.mesh.normals.assign(4, {0, 1, 0});
  scene.mesh.uvs = {{0, 0}, {24 * 24.0f / 61.5f, 0}, {24 * 24.0f / 61.5f, 24}, {0, 24}};
  scene.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  ViewSpec view;
  view.eye = {0.3f, 1.0f, 2.0f};
  view.target = {0, 0, -8};
  view.fov_y_degrees = 50;
  view.near = 0.4f;
  view.far = 100;
  set_view(scene, view);
  scene.state.units[0] = {texture, TexEnv::kReplace, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  scene.state.depth_test = true;
  return {};
}

// A squashed, turned sphere with the built-in gold sphere map through GL_SPHERE_MAP texgen: exercises the
// normal matrix (non-uniform scale), GL_NORMALIZE and CLAMP_TO_EDGE.
Status sphere_map_sphere(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.08f, 0.08f, 0.09f, 1};
  scene.mesh = make_sphere(1.0f, 96, 48);
  const Texture* map = nullptr;
  if (Status s = add(scene, make_demo_sphere_map(256, {-0.45f, 0.6f, 0.65f}), true, map); !s) return s;
  ViewSpec view;
  view.eye = {0, 0.4f, 3.2f};
  view.fov_y_degrees = 40;
  view.yaw_degrees = 25;
  view.pitch_degrees = 10;
  view.near = 1.5f;
  view.far = 5;
  set_view(scene, view);
  scene.state.model_view = glm::scale(scene.state.model_view, {1.0f, 0.8f, 1.1f});
  scene.state.normalize = true;
  scene.state.units[0] = {
      map, TexEnv::kReplace, TexGen::kSphereMap, Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge};
  scene.state.depth_test = true;
  return {};
}

// The camera inside the bowl's bounding sphere with a near plane that cuts through the front of the rim:
// triangles clipped against the near plane, their attributes interpolated at the new vertices.
Status near_clip(SceneSetup& scene) {
  if (Status s = from_render_options(bowl_options(), scene); !s) return s;
  ViewSpec view;
  view.eye = {0.01f, 0.075f, 0.07f};
  view.target = {0, 0.02f, -0.01f};
  view.fov_y_degrees = 60;
  view.near = 0.035f;
  view.far = 0.5f;
  set_view(scene, view);
  return {};
}

// A sphere drawn additively with the depth test off, so front and back faces add up; per-vertex colours
// (glColorPointer) MODULATE a tiled texture.
Status additive_sphere(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.02f, 0.02f, 0.05f, 1};
  scene.mesh = make_sphere(1.0f, 64, 32);
  for (std::size_t i = 0; i < scene.mesh.positions.size(); ++i) {
    glm::vec3 p = scene.mesh.positions[i];
    scene.mesh.uvs[i] *= glm::vec2(4.0f, 2.0f);
    scene.colours.push_back({0.25f + 0.2f * p.x, 0.3f + 0.15f * p.y, 0.3f - 0.2f * p.z, 1.0f});
  }
  const Texture* texture = nullptr;
  if (Status s = add(scene, make_detail_texture(256), true, texture); !s) return s;
  ViewSpec view;
  view.eye = {0, 0, 3.0f};
  view.yaw_degrees = 30;
  view.pitch_degrees = 20;
  view.near = 1;
  view.far = 5;
  set_view(scene, view);
  scene.state.units[0] = {texture, TexEnv::kModulate, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  scene.state.blend = Blend::kAdditive;
  return {};
}

// Two units on a tilted grid with per-vertex colours: DECAL of the makie texture (whose alpha varies) over
// the colours, then ADD of a dim detail texture.
Status decal_add(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.1f, 0.1f, 0.1f, 1};
  scene.mesh = make_grid(16, 1.0f, 2.0f);
  for (const glm::vec3& p : scene.mesh.positions)
    scene.colours.push_back({0.5f + 0.4f * p.x, 0.4f, 0.5f - 0.4f * p.y, 1.0f});
  const Texture* makie = nullptr;
  const Texture* dim = nullptr;
  if (Status s = add(scene, make_demo_makie_texture(256), true, makie); !s) return s;
  if (Status s = add(scene, make_detail_texture(128, 4), true, dim); !s) return s;
  ViewSpec view;
  view.eye = {0.2f, -1.6f, 1.9f};
  view.target = {0, -0.1f, 0};
  view.fov_y_degrees = 45;
  view.near = 0.5f;
  view.far = 6;
  set_view(scene, view);
  scene.state.units[0] = {makie, TexEnv::kDecal, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  scene.state.units[1] = {dim, TexEnv::kAdd, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  scene.state.depth_test = true;
  return {};
}

// A scene with every texture unit's maximum anisotropy set to n.
Status with_anisotropy(Status (*build)(SceneSetup&), int n, SceneSetup& scene) {
  if (Status s = build(scene); !s) return s;
  for (TextureUnit& unit : scene.state.units)
    if (unit.texture) unit.max_anisotropy = n;
  return {};
}

// A scene drawn with 4 samples per pixel.
std::function<Status(SceneSetup&)> at_4x(std::function<Status(SceneSetup&)> build) {
  return [build = std::move(build)](SceneSetup& s) {
    Status status = build(s);
    s.samples = 4;
    return status;
  };
}

}  // namespace

std::vector<ConformanceScene> conformance_scenes() {
  std::vector<ConformanceScene> scenes{
      {"orientation",
       "asymmetric textured quad in the top-left: rows, columns and texture t = 0",
       orientation,
       {{4, 1, {0, 255, 0, 255}},      // top of the quad: the texture's top row (t = 1), green
        {4, 14, {255, 0, 0, 255}},     // bottom of the quad: t = 0, the image's bottom row, red
        {4, 7, {0, 0, 255, 255}},      // middle rows, left: blue
        {28, 7, {255, 255, 0, 255}},   // middle rows, right: yellow
        {48, 8, {51, 51, 51, 255}},    // right of the quad: clear
        {8, 24, {51, 51, 51, 255}}}},  // below the quad: clear
      {"fill-rule", "16x16 grid on pixel centres, jittered, additive: every pixel hit exactly once", fill_rule, {}},
      {"perspective-quad",
       "tiled detail texture on a plane to the horizon (REPEAT, minification)",
       perspective_quad,
       {}},
      {"sphere-map-sphere",
       "squashed sphere, GL_SPHERE_MAP texgen, CLAMP_TO_EDGE, GL_NORMALIZE",
       sphere_map_sphere,
       {}},
      {"makie-bowl",
       "urushi render defaults: 50k-triangle bowl, 1024^2 makie texture, 256^2 sphere map",
       [](SceneSetup& s) { return from_render_options(bowl_options(), s); },
       {}},
      {"makie-bowl-lit",
       "urushi render --light: Gouraud lighting MODULATEs the makie texture",
       [](SceneSetup& s) {
         MakiePassOptions o = bowl_options();
         o.light = true;
         return from_render_options(o, s);
       },
       {}},
      {"makie-bowl-culled",
       "urushi render --cull: back faces culled",
       [](SceneSetup& s) {
         MakiePassOptions o = bowl_options();
         o.cull = true;
         return from_render_options(o, s);
       },
       {}},
      {"perspective-quad-aniso4",
       "perspective-quad with GL_TEXTURE_MAX_ANISOTROPY_EXT 4",
       [](SceneSetup& s) { return with_anisotropy(perspective_quad, 4, s); },
       {}},
      {"perspective-quad-aniso16",
       "perspective-quad with GL_TEXTURE_MAX_ANISOTROPY_EXT 16",
       [](SceneSetup& s) { return with_anisotropy(perspective_quad, 16, s); },
       {}},
      {"makie-bowl-aniso4",
       "urushi render --anisotropy 4: the makie texture filtered anisotropically",
       [](SceneSetup& s) {
         MakiePassOptions o = bowl_options();
         o.anisotropy = 4;
         return from_render_options(o, s);
       },
       {}},
      {"makie-bowl-aniso16",
       "urushi render --anisotropy 16",
       [](SceneSetup& s) {
         MakiePassOptions o = bowl_options();
         o.anisotropy = 16;
         return from_render_options(o, s);
       },
       {}},
      {"near-clip", "camera inside the bowl's bounds, the near plane cuts the rim", near_clip, {}},
      {"additive-sphere", "additive blending, depth test off, vertex colours MODULATE a texture", additive_sphere, {}},
      {"decal-add", "two units: DECAL (makie alpha) over vertex colours, then ADD", decal_add, {}},
      {"clip-plane",
       "the makie bowl cut by GL_CLIP_PLANE0, oblique through its middle (eye space)",
       [](SceneSetup& s) {
         Status status = from_render_options(bowl_options(), s);
         s.state.clip_plane_enabled = true;
         s.state.clip_plane = {1.0f, 0.35f, 0.0f, 0.02f};
         return status;
       },
       {}},
      {"makie-bowl-4x",
       "urushi render --samples 4: the makie bowl multisampled, resolved by glBlitFramebuffer",
       at_4x([](SceneSetup& s) { return from_render_options(bowl_options(), s); }),
       {}},
      {"fill-rule-4x", "the fill-rule grid multisampled: every sample hit exactly once", at_4x(fill_rule), {}},
      {"near-clip-4x", "the near-clip scene multisampled", at_4x(near_clip), {}},
      {"additive-sphere-4x", "the additive sphere multisampled: blending per sample", at_4x(additive_sphere), {}},
  };
  for (ConformanceScene& scene : shadow_scenes()) scenes.push_back(std::move(scene));
  for (ConformanceScene& scene : stencil_scenes()) scenes.push_back(std::move(scene));
  return scenes;
}

}  // namespace urushi::conformance
