// The kiosk's frame (paper §4.3, §2.3): every piece drawn once through the fixed-function rasterizer with three
// texture units, into a float framebuffer, then exposed and tone-mapped to the 8-bit picture.
//
//   unit 0  the residual texture (the coloured urushi's reflectance ρ, linear), MODULATEd by the Gouraud
//           colour: fixed-function diffuse lighting with each light's radiance scaled by 1/π, so that the
//           product is the Lambertian radiance ρ/π · I · cos θ (§4.3: "a texture for rendering the Lambertian
//           reflectance of colored urushi");
//   unit 1  the metal's sphere map through sphere-map texgen, INTERPOLATEd by unit 0's alpha, the metal fraction
//           p of Eq. 4: the paper's multitexture blend p·L_metal + (1 − p)·L_urushi;
//   unit 2  the clear lacquer coat's sphere map, ADDed: the coat's glossy reflection of the lights, with its
//           Fresnel factor (a smooth dielectric of index ≈ 1.5, Schlick) built into the map, which knows n·v at
//           every texel (v = +z in a sphere map).
//
// Sphere maps are made by the fast re-calculation of §3.3 (FastSphereMap) and kept until the lights move
// relative to the camera (they live in eye space); turning the piece under fixed lights reuses them. One map per
// distinct metal BRDF, one for the coat.
#pragma once

#include <chrono>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/brdf/brdf.h"
#include "core/brdf/clear_coat.h"
#include "core/geometry/mesh.h"
#include "core/image/image.h"
#include "core/raster/texture.h"
#include "core/render/render_quality.h"
#include "core/render/room_light.h"
#include "core/render/tone_map.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// The clear coat (paper §2.3) is core/brdf's ClearCoat: its glossy reflection of the lights is the second sphere
// map, its tint the transmittance applied to the urushi and the metal below.

struct RenderPiece {
  const Mesh* mesh = nullptr;
  const Texture* residual = nullptr;  // linear RGB reflectance, alpha = p; float or 8-bit
  const Brdf* metal = nullptr;        // nullptr: no metal on this piece (unit 1 off)
  glm::mat4 model{1.0f};
  bool closed = false;             // a closed, consistently wound mesh (is_closed): its back faces are culled
  std::optional<Bounds> bounds{};  // of the mesh (geometry's bounds()), if the caller keeps them; else found
  // A mirror (Piece::mirror, planar_reflection.h): the triangles of its face that mirrors the others and their
  // plane (a, b, c, d), both in the mesh's own space; nullptr: not a mirror.
  const Mesh* mirror_face = nullptr;
  glm::vec4 mirror_plane{0.0f};
};

struct RenderLook {
  RgbaF background{0.02f, 0.02f, 0.022f, 1.0f};  // linear radiance
  Rgb ambient{0.03f};                            // irradiance added to every urushi texel, like a dim room
  ToneMapper tone;
  RenderQuality quality;
  RoomLight room;  // the environment's light in eye space (room_light.h); empty: none
};

struct RenderTimes {
  double sphere_maps_ms = 0;  // 0 when the lights had not moved
  double raster_ms = 0;
  double tone_ms = 0;
  int sphere_maps_made = 0;
  std::size_t fragments_shaded = 0;  // by the pieces' draws: each visible pixel about once (nearest piece first)
};

class ExhibitRenderer {
 public:
  explicit ExhibitRenderer(ThreadPool& pool, int sphere_map_size = 256, ClearCoat coat = {});
  ~ExhibitRenderer();
  ExhibitRenderer(const ExhibitRenderer&) = delete;
  ExhibitRenderer& operator=(const ExhibitRenderer&) = delete;

  // One frame of width × height: `lights` in eye space (valid, see validate_lights), `view` and `projection`
  // the camera's matrices (model-view of a piece = view · piece.model).
  void render(std::span<const RenderPiece> pieces, std::span<const SphereLight> lights, const glm::mat4& view,
              const glm::mat4& projection, const RenderLook& look, int width, int height, ImageRgba8& out);

  const RenderTimes& last_times() const;
  // The sphere map of a BRDF under the lights of the last frame (nullptr if it has none yet): for overlays.
  const Texture* sphere_map(const Brdf* brdf) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace urushi
