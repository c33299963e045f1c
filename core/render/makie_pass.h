// One rendering of a mesh as the makie multitexture pass of paper §4.3 draws it: unit 0 the residual texture
// (REPLACE, or MODULATE by the Gouraud colour when lit), unit 1 the metal's sphere map through sphere-map
// texgen, INTERPOLATEd by unit 0's alpha. `urushi render`, `urushi demo`, `urushi trace --mesh`, the raster
// tests, the benchmarks and the llvmpipe comparison all set a scene up through here, so they draw exactly the
// same thing.
//
// Without a mesh file the mesh is a built-in shape; without a texture or a sphere map the built-in pictures of
// core/demo stand in. The camera, unless given, frames the mesh's bounding sphere from above and in front, with
// near and far fitted around it (fit_depth_range), so that every shape fills the picture alike.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/base/result.h"
#include "core/geometry/mesh.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"
#include "core/raster/camera.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"

namespace urushi {

// What the pass draws and how: `urushi render --help` describes each as an option.
struct MakiePassOptions {
  std::string mesh = "bowl";  // an OBJ path or a built-in shape name
  std::string texture;        // empty: the built-in makie pattern
  std::string spheremap;      // empty: the built-in gold sphere map; "none": no metal
  int width = 1280, height = 720;
  std::optional<glm::vec3> eye;  // absent: framed from the mesh's bounds
  std::optional<glm::vec3> target;
  glm::vec3 up{0, 1, 0};
  float fov = 40, yaw = 0, pitch = 0;
  Filter filter = Filter::kLinearMipmapLinear;
  int anisotropy = 1;  // the makie texture's GL_TEXTURE_MAX_ANISOTROPY_EXT (1, 2, 4, 8 or 16)
  RgbaF background{0.08f, 0.08f, 0.09f, 1.0f};
  bool cull = false;
  bool light = false;
  int samples = 1;                                // per pixel: 1 or 4 (Framebuffer::is_sample_count)
  int texture_size = 1024, spheremap_size = 256;  // of the built-in pictures
  std::int64_t max_pixels = kDefaultPixelBudget;  // of a --texture or --spheremap file (image_limits.h)
};

// A prepared pass: the mesh, its two textures, the camera and the draw state.
struct MakiePass {
  Mesh mesh;
  Texture texture;
  Texture spheremap;  // empty: no metal
  ViewSpec view;
  DrawState state;  // points into texture and spheremap: a MakiePass is not copied or moved once prepared
  int width = 0, height = 0;
  int samples = 1;  // of the framebuffer the pass is drawn into (make_target)
  RgbaF background;

  MakiePass() = default;
  MakiePass(const MakiePass&) = delete;  // `state` would point into the other pass's textures
  MakiePass& operator=(const MakiePass&) = delete;
};

// Loads or makes everything the pass needs; errors name the file and the problem.
Status prepare_makie_pass(const MakiePassOptions& options, MakiePass& pass);

// The framebuffer the pass is drawn into: its size, RGBA8, its samples.
Framebuffer make_target(const MakiePass& pass);

// Clears `target` to the background and draws the mesh once.
void draw_makie_pass(Rasterizer& rasterizer, const MakiePass& pass, Framebuffer& target);

// The picture as a PNG writes it: top-down and opaque (the alpha of the blend is the metal's coverage, not
// transparency).
ImageRgba8 to_picture(const Framebuffer& framebuffer);

}  // namespace urushi
