// One rendering of a mesh as the makie multitexture pass of paper §4.3 draws it: unit 0 the residual texture
// (REPLACE, or MODULATE by the Gouraud colour when lit), unit 1 the metal's sphere map through sphere-map
// texgen, INTERPOLATEd by unit 0's alpha. `urushi render`, `urushi demo`, the benchmarks and the llvmpipe
// comparison all set a scene up through here, so they draw exactly the same thing.
#pragma once

#include <optional>
#include <string>

#include "core/geometry/mesh.h"
#include "core/raster/camera.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"
#include "kiosk/urushi/args.h"

namespace urushi::cli {

struct RenderOptions {
  std::string mesh = "bowl";     // an OBJ path or a built-in shape name
  std::string texture;           // empty: the built-in makie pattern
  std::string spheremap;         // empty: the built-in gold sphere map; "none": no metal
  int width = 1280, height = 720;
  std::optional<glm::vec3> eye;  // absent: framed from the mesh's bounds
  std::optional<glm::vec3> target;
  glm::vec3 up{0, 1, 0};
  float fov = 40, yaw = 0, pitch = 0;
  Filter filter = Filter::kLinearMipmapLinear;
  RgbaF background{0.08f, 0.08f, 0.09f, 1.0f};
  bool cull = false;
  bool light = false;
  int threads = 0;
  std::string out;
  int frames = 0, warmup = 0;
  int texture_size = 1024, spheremap_size = 256;  // of the built-in pictures
};

// The options shared by every command that renders (see `urushi render --help`).
const std::set<std::string>& render_option_names();
const std::set<std::string>& render_flag_names();
Result<RenderOptions> read_render_options(const Args& args);

struct Scene {
  Mesh mesh;
  Texture texture;
  Texture spheremap;  // empty: no metal
  ViewSpec view;
  DrawState state;    // points into texture and spheremap: a Scene is not copied or moved once prepared
  int width = 0, height = 0;
  RgbaF background;
};

// Loads or makes everything a render needs; errors name the file and the problem.
Status prepare_scene(const RenderOptions& options, Scene& scene);

void render_scene(Rasterizer& rasterizer, const Scene& scene, Framebuffer& target);

// The picture as a PNG writes it: top-down and opaque (the alpha of the blend is the metal's coverage, not
// transparency).
ImageRgba8 to_picture(const Framebuffer& framebuffer);

}  // namespace urushi::cli
