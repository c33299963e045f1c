// The conformance scenes: small, fixed draws that together exercise every part of the fixed-function pipeline
// urushi reproduces (coverage and tie rules, near-plane clipping, perspective-correct interpolation, the
// three filters and the level of detail, sphere-map texgen, lighting, the texture environments, culling,
// depth and blending). urushi-conformance renders each through urushi and through llvmpipe; the golden-image
// tests render the very same scenes through urushi alone and compare with llvmpipe's pictures stored as PNGs.
//
// Everything here is plain urushi: no OSMesa, no files. A scene is deterministic (the same bytes in, on every
// machine), and a SceneSetup is the complete input of one draw.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/mesh.h"
#include "core/image/image.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"
#include "core/raster/vertex_stage.h"

namespace urushi::conformance {

// One draw of a scene before its main one — a stencil mark, a mirror's reflection — drawn in order into the same
// framebuffer, which is not cleared between the draws.
struct ScenePass {
  Mesh mesh;
  std::vector<glm::vec4> colours;  // glColorPointer, one per position; empty: the current colour
  DrawState state;                 // points into the SceneSetup's `textures`
  VertexArrays arrays() const;
};

// One draw as a renderer replays it: the arrays (views into a SceneSetup) and the state.
struct SceneDraw {
  VertexArrays arrays;
  DrawState state;
};

// One draw: geometry, textures, state, viewport and clear colour (depth is cleared to 1, the stencil to 0), and
// the draws before it, if any. The DrawStates point into `textures`, so a SceneSetup is neither copied nor
// moved once built.
struct SceneSetup {
  SceneSetup() = default;
  SceneSetup(const SceneSetup&) = delete;
  SceneSetup& operator=(const SceneSetup&) = delete;

  Mesh mesh;
  std::vector<glm::vec4> colours;  // glColorPointer, one per position; empty: the current colour
  std::vector<std::unique_ptr<Texture>> textures;
  DrawState state;
  int width = 0, height = 0;
  int samples = 1;  // per pixel: 4 renders into a multisampled framebuffer and resolves it (ARB_multisample)
  RgbaF clear;
  std::vector<ScenePass> before;  // drawn first, in order (stencil_scenes.cpp)

  VertexArrays arrays() const;
  // Every draw in order: `before`, then the main one.
  std::vector<SceneDraw> draws() const;
  // Keeps the texture and returns where it lives, for a TextureUnit.
  const Texture* add_texture(Texture texture);
  // Sets every enabled unit's filter, in every draw.
  void set_filter(Filter filter);
  bool textured() const;
};

// A pixel whose right value is known independently of any renderer; (x, y) with y = 0 the top row.
struct Probe {
  int x, y;
  Rgba8 expected;
};

struct ConformanceScene {
  std::string name;         // file-name safe: "makie-bowl"
  std::string description;  // one line for the report
  std::function<Status(SceneSetup&)> build;
  std::vector<Probe> probes;  // checked in every renderer's picture, with every filter
};

std::vector<ConformanceScene> conformance_scenes();
std::vector<ConformanceScene> shadow_scenes();   // shadow_scenes.cpp: depth textures, ARB_shadow, eye-linear texgen
std::vector<ConformanceScene> stencil_scenes();  // stencil_scenes.cpp: the stencil test, a planar mirror

// The filters a textured scene is rendered with, and their names in file names and reports.
inline constexpr Filter kFilters[] = {Filter::kNearest, Filter::kLinear, Filter::kLinearMipmapLinear};
const char* filter_name(Filter filter);  // "nearest", "bilinear", "trilinear"

// The same draws reduced to coverage: textures, lighting, vertex colours and blending off, white on a black
// clear (kCoverageClear); culling, the depth and stencil tests and the clip plane stay. Which pixels a
// renderer touches, independent of how it shades them.
struct CoverageDraw {
  std::vector<SceneDraw> draws;
};
CoverageDraw coverage_draw(const SceneSetup& scene);
inline constexpr RgbaF kCoverageClear{0, 0, 0, 1};

}  // namespace urushi::conformance
