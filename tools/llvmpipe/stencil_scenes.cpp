// The stencil conformance scenes (docs/fixed_function.md §21). "stencil-mask" marks a star and a disc in the
// stencil with colour writes off (REPLACE, then INCR: 2 where they overlap), then draws a textured plane twice,
// where the stencil is EQUAL to 1 and where it is NOTEQUAL, in two tints. "planar-mirror" is the classic planar
// reflection: the mirror's face marks the stencil, the objects are drawn reflected across its plane (the
// model-view times a reflection, front faces flipped) where the stencil is set, cut by GL_CLIP_PLANE0 at the
// plane, then the face is alpha-blended over them and the objects drawn themselves. "stencil-ops" applies every
// op, repeated within one draw and under write masks, to cells of known values and reads the results out as grey
// levels, checked by probes. All also at 4 samples, where every sample keeps its own stencil.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/base/hash.h"
#include "core/geometry/shapes.h"
#include "core/raster/camera.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi::conformance {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr float kPi = 3.14159265358979f;

ImageRgba8 make_checker(int size) {
  ImageRgba8 image(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool odd = (((x >> 3) ^ (y >> 3)) & 1) != 0;
      const int n = static_cast<int>(hash2(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)) % 31) - 15;
      auto c = [&](int v) { return static_cast<std::uint8_t>(std::clamp(v + n, 0, 255)); };
      image.at(x, y) = odd ? Rgba8{c(220), c(190), c(90), 255} : Rgba8{c(60), c(40), c(120 + x / 4), 255};
    }
  return image;
}

Status add_texture(SceneSetup& scene, const ImageRgba8& image, const Texture*& out) {
  auto texture = Texture::from_image(image, true, "conformance texture");
  if (!texture) return texture.error();
  out = scene.add_texture(std::move(*texture));
  return {};
}

// A polygon fan around (cx, cy) in NDC: `points` corners, alternately at radius r0 and r1 (a star when they
// differ), squeezed in x by the picture's aspect so that it is round on screen.
Mesh make_fan(float cx, float cy, int points, float r0, float r1) {
  Mesh mesh;
  const float aspect = static_cast<float>(kHeight) / kWidth;
  mesh.positions.push_back({cx, cy, 0});
  for (int i = 0; i < points; ++i) {
    const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(points) + 0.3f;
    const float r = i % 2 ? r1 : r0;
    mesh.positions.push_back({cx + aspect * r * std::cos(a), cy + r * std::sin(a), 0});
  }
  for (int i = 0; i < points; ++i)
    mesh.triangles.push_back({0u, static_cast<unsigned>(1 + i), static_cast<unsigned>(1 + (i + 1) % points)});  // CCW
  return mesh;
}

// A plane of `cells`² quads, tilted away from the camera, textured `tiles` times (REPEAT, minified far off).
Mesh make_plane(int cells, float tiles) {
  Mesh mesh;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const float u = static_cast<float>(i) / cells, v = static_cast<float>(j) / cells;
      mesh.positions.push_back({(2 * u - 1) * 2.2f, 0, (1 - 2 * v) * 3.0f});
      mesh.normals.push_back({0, 1, 0});
      mesh.uvs.push_back({u * tiles, v * tiles});
    }
  auto at = [&](int i, int j) { return static_cast<unsigned>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

Status stencil_mask(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.2f, 0.2f, 0.2f, 1};
  DrawState mark;  // identity matrices: the shapes are in NDC
  mark.colour_write = false;
  mark.stencil.enabled = true;
  mark.stencil.ref = 1;
  mark.stencil.pass = StencilOp::kReplace;
  scene.before.push_back({make_fan(-0.15f, 0.05f, 10, 0.85f, 0.35f), {}, mark});
  mark.stencil.pass = StencilOp::kIncr;  // 2 where the disc covers the star, 1 in the disc alone
  scene.before.push_back({make_fan(0.35f, -0.2f, 48, 0.55f, 0.55f), {}, mark});

  const Texture* checker = nullptr;
  if (Status s = add_texture(scene, make_checker(128), checker); !s) return s;
  ViewSpec view;
  view.eye = {0, 1.6f, 3.2f};
  view.target = {0, 0, -0.5f};
  view.fov_y_degrees = 50;
  view.near = 0.5f;
  view.far = 12;
  DrawState plane;
  plane.model_view = model_view_matrix(view);
  plane.projection = projection_matrix(view, kWidth, kHeight);
  plane.units[0] = {checker, TexEnv::kModulate, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};
  plane.stencil.enabled = true;
  plane.stencil.func = StencilFunc::kEqual;
  plane.stencil.ref = 1;
  scene.before.push_back({make_plane(8, 6), {}, plane});
  // The main draw: the same plane, tinted, where the stencil is not 1 (0 outside, 2 in the overlap).
  scene.mesh = make_plane(8, 6);
  scene.state = plane;
  scene.state.colour = {0.45f, 0.55f, 1.0f, 1};
  scene.state.stencil.func = StencilFunc::kNotequal;
  return {};
}

// The objects: a bowl standing just above the mirror (y = 0), and a sphere sunk half into it, whose
// reflected lower half the clip plane must cut away.
Mesh mirror_objects() {
  Mesh mesh = make_bowl(BowlShape::with_triangle_budget(6000));
  for (glm::vec3& p : mesh.positions) p = p * 12.0f + glm::vec3(-0.35f, 0.02f, -0.2f);
  Mesh ball = make_sphere(0.38f, 48, 24);
  const auto first = static_cast<unsigned>(mesh.positions.size());
  for (glm::vec3& p : ball.positions) p += glm::vec3(0.75f, 0.12f, 0.35f);
  for (glm::vec2& uv : ball.uvs) uv *= glm::vec2(3.0f, 1.5f);
  mesh.positions.insert(mesh.positions.end(), ball.positions.begin(), ball.positions.end());
  mesh.normals.insert(mesh.normals.end(), ball.normals.begin(), ball.normals.end());
  mesh.uvs.insert(mesh.uvs.end(), ball.uvs.begin(), ball.uvs.end());
  for (const glm::uvec3& t : ball.triangles) mesh.triangles.push_back(t + glm::uvec3(first));
  return mesh;
}

// The mirror: a 2.8 × 2.2 rectangle in the plane y = 0, facing up, smaller than the reflections it holds.
Mesh mirror_face() {
  Mesh mesh;
  for (const glm::vec3 p :
       {glm::vec3(-1.4f, 0, 1.1f), glm::vec3(1.4f, 0, 1.1f), glm::vec3(1.4f, 0, -1.1f), glm::vec3(-1.4f, 0, -1.1f)}) {
    mesh.positions.push_back(p);
    mesh.normals.push_back({0, 1, 0});
  }
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

Status planar_mirror(SceneSetup& scene) {
  scene.width = kWidth;
  scene.height = kHeight;
  scene.clear = {0.16f, 0.15f, 0.14f, 1};
  const Texture* checker = nullptr;  // a pattern whose mirror image reads at a glance
  if (Status s = add_texture(scene, make_checker(128), checker); !s) return s;
  ViewSpec view;
  view.eye = {0.3f, 1.5f, 3.6f};
  view.target = {0, 0.25f, 0};
  view.fov_y_degrees = 40;
  view.near = 1;
  view.far = 10;
  const glm::mat4 eye_from_world = model_view_matrix(view);
  const glm::mat4 reflect = glm::scale(glm::mat4(1.0f), glm::vec3(1, -1, 1));  // across y = 0
  const glm::vec4 towards_light = glm::vec4(glm::normalize(glm::vec3(-0.4f, 1.0f, 0.6f)), 0.0f);

  DrawState objects;
  objects.model_view = eye_from_world;
  objects.projection = projection_matrix(view, kWidth, kHeight);
  objects.depth_test = true;
  objects.cull = CullFace::kBack;
  objects.lighting.enabled = true;
  objects.lighting.model_ambient = {0.35f, 0.33f, 0.3f, 1};
  Light lamp;
  lamp.position = eye_from_world * towards_light;
  lamp.diffuse = {1.0f, 0.95f, 0.9f, 1};
  objects.lighting.lights = {lamp};
  objects.units[0] = {checker, TexEnv::kModulate, TexGen::kNone, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat};

  // 1. The mirror's face marks the stencil: colour and depth writes off.
  DrawState mark;
  mark.model_view = eye_from_world;
  mark.projection = objects.projection;
  mark.depth_test = true;
  mark.depth_write = false;
  mark.colour_write = false;
  mark.stencil.enabled = true;
  mark.stencil.ref = 1;
  mark.stencil.pass = StencilOp::kReplace;
  scene.before.push_back({mirror_face(), {}, mark});

  // 2. The objects reflected where the stencil is 1: the reflection flips the winding, and the reflected world
  // is lit by the reflected lamp; GL_CLIP_PLANE0 keeps y ≤ 0 of it (the plane in eye space, as glClipPlane
  // stores it: the world plane times the inverse of the model-view).
  DrawState mirrored = objects;
  mirrored.model_view = eye_from_world * reflect;
  mirrored.front_ccw = false;
  mirrored.lighting.lights[0].position = eye_from_world * reflect * towards_light;
  mirrored.clip_plane_enabled = true;
  mirrored.clip_plane = glm::transpose(glm::inverse(eye_from_world)) * glm::vec4(0, -1, 0, 0);
  mirrored.stencil.enabled = true;
  mirrored.stencil.func = StencilFunc::kEqual;
  mirrored.stencil.ref = 1;
  scene.before.push_back({mirror_objects(), {}, mirrored});

  // 3. The face blended over the reflection (a red lacquer, 45 % opaque), where the stencil is 1 (INCR: the
  // blended path updates it too).
  DrawState face;
  face.model_view = eye_from_world;
  face.projection = objects.projection;
  face.depth_test = true;
  face.blend = Blend::kAlpha;
  face.colour = {0.3f, 0.05f, 0.04f, 0.45f};
  face.stencil.enabled = true;
  face.stencil.func = StencilFunc::kEqual;
  face.stencil.ref = 1;
  face.stencil.pass = StencilOp::kIncr;
  scene.before.push_back({mirror_face(), {}, face});

  // 4. The objects themselves: the main draw.
  scene.mesh = mirror_objects();
  scene.state = objects;
  return {};
}

// stencil-ops: 3 rows × 8 columns of 32 px cells. The rows are set to 250, 3 and 0x5a (REPLACE), each column
// then draws its quad several times in one draw with one op (kOpsColumns), and the value is read out bit by bit:
// eight full-picture draws, draw b where the stencil's bit b is set (EQUAL under value mask 2^b) adding 2^b/255,
// so each cell's grey is its stencil value, exactly.
struct OpsColumn {
  StencilOp op;
  int repeats;
  std::uint8_t ref, write_mask;
};
constexpr OpsColumn kOpsColumns[8] = {
    {StencilOp::kIncr, 8, 0, 0xff},       {StencilOp::kIncrWrap, 8, 0, 0xff}, {StencilOp::kDecr, 8, 0, 0xff},
    {StencilOp::kDecrWrap, 8, 0, 0xff},   {StencilOp::kInvert, 3, 0, 0xff},   {StencilOp::kZero, 1, 0, 0x3c},
    {StencilOp::kReplace, 1, 0xc3, 0x0f}, {StencilOp::kIncrWrap, 8, 0, 0xf0},  // a masked count cannot carry
};
constexpr std::uint8_t kOpsRows[3] = {250, 3, 0x5a};

// The cell's value worked out from GL's definitions alone, for the probes.
std::uint8_t expected_cell(int row, int column) {
  const OpsColumn& c = kOpsColumns[column];
  int v = kOpsRows[row];
  for (int k = 0; k < c.repeats; ++k) {
    int r = v;
    switch (c.op) {
      case StencilOp::kIncr:
        r = std::min(v + 1, 255);
        break;
      case StencilOp::kIncrWrap:
        r = (v + 1) & 255;
        break;
      case StencilOp::kDecr:
        r = std::max(v - 1, 0);
        break;
      case StencilOp::kDecrWrap:
        r = (v + 255) & 255;
        break;
      case StencilOp::kInvert:
        r = ~v & 255;
        break;
      case StencilOp::kZero:
        r = 0;
        break;
      case StencilOp::kReplace:
        r = c.ref;
        break;
      case StencilOp::kKeep:
        break;
    }
    v = (v & ~c.write_mask) | (r & c.write_mask);
  }
  return static_cast<std::uint8_t>(v);
}

constexpr int kOpsWidth = 256, kOpsHeight = 96;

// `repeats` copies of the NDC rectangle [x0, x1] × [y0, y1].
Mesh make_rects(float x0, float y0, float x1, float y1, int repeats) {
  Mesh mesh;
  for (int k = 0; k < repeats; ++k) {
    const auto first = static_cast<unsigned>(mesh.positions.size());
    for (const glm::vec3 p : {glm::vec3(x0, y0, 0), glm::vec3(x1, y0, 0), glm::vec3(x1, y1, 0), glm::vec3(x0, y1, 0)})
      mesh.positions.push_back(p);
    mesh.triangles.push_back({first, first + 1, first + 2});
    mesh.triangles.push_back({first, first + 2, first + 3});
  }
  return mesh;
}

Status stencil_ops(SceneSetup& scene) {
  scene.width = kOpsWidth;
  scene.height = kOpsHeight;
  scene.clear = {0, 0, 0, 1};
  DrawState set;  // identity matrices: NDC; rows top to bottom
  set.colour_write = false;
  set.stencil.enabled = true;
  set.stencil.pass = StencilOp::kReplace;
  for (int r = 0; r < 3; ++r) {
    set.stencil.ref = kOpsRows[r];
    const float top = 1.0f - 2.0f * static_cast<float>(r) / 3.0f,
                bottom = 1.0f - 2.0f * static_cast<float>(r + 1) / 3.0f;
    scene.before.push_back({make_rects(-1, bottom, 1, top, 1), {}, set});
  }
  for (int c = 0; c < 8; ++c) {
    DrawState column = set;
    column.stencil.pass = kOpsColumns[c].op;
    column.stencil.ref = kOpsColumns[c].ref;
    column.stencil.write_mask = kOpsColumns[c].write_mask;
    const float left = -1.0f + static_cast<float>(c) / 4.0f;
    scene.before.push_back({make_rects(left, -1, left + 0.25f, 1, kOpsColumns[c].repeats), {}, column});
  }
  DrawState read;
  read.blend = Blend::kAdditive;
  read.stencil.enabled = true;
  read.stencil.func = StencilFunc::kEqual;
  for (int b = 0; b < 8; ++b) {
    read.stencil.ref = read.stencil.value_mask = static_cast<std::uint8_t>(1u << b);
    const float level = static_cast<float>(1u << b) / 255.0f;
    read.colour = {level, level, level, 1};
    if (b < 7) {
      scene.before.push_back({make_rects(-1, -1, 1, 1, 1), {}, read});
    } else {
      scene.mesh = make_rects(-1, -1, 1, 1, 1);
      scene.state = read;
    }
  }
  return {};
}

std::vector<Probe> stencil_ops_probes() {
  std::vector<Probe> probes;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 8; ++c) {
      const std::uint8_t v = expected_cell(r, c);
      probes.push_back({32 * c + 16, 32 * r + 16, {v, v, v, 255}});
    }
  return probes;
}

std::function<Status(SceneSetup&)> at_4x(Status (*build)(SceneSetup&)) {
  return [build](SceneSetup& s) {
    Status status = build(s);
    s.samples = 4;
    return status;
  };
}

}  // namespace

std::vector<ConformanceScene> stencil_scenes() {
  return {
      {"stencil-mask",
       "a star and a disc marked in the stencil (colour off, REPLACE then INCR), a plane drawn EQUAL 1 and NOTEQUAL 1",
       stencil_mask,
       {}},
      {"planar-mirror",
       "mirror face marks the stencil; objects reflected (front face flipped, CLIP_PLANE0), face blended, objects",
       planar_mirror,
       {}},
      {"stencil-ops", "every op, saturating and wrapping, under write masks, repeated in one draw; read out bit by bit",
       stencil_ops, stencil_ops_probes()},
      {"stencil-mask-4x", "the stencil-mask scene multisampled: a stencil per sample", at_4x(stencil_mask), {}},
      {"planar-mirror-4x", "the planar mirror multisampled", at_4x(planar_mirror), {}},
      {"stencil-ops-4x", "the stencil-ops cells multisampled", at_4x(stencil_ops), stencil_ops_probes()},
  };
}

}  // namespace urushi::conformance
