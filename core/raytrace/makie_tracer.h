// Makie ray traced per pixel: the ground truth the kiosk's sphere-map path approximates (paper §4.1, §4.3,
// §6).
//
// At every hit the makie texture's alpha p mixes the metal's BRDF with the coloured urushi beneath the clear
// coat, and the coat reflects the lights on top (§4.1, §2.3):
//
//   L = Σ_lights V · E · cos θi · [ tint · ( p · f_metal(ωi, ωo)  +  (1 − p) · T(θi) · T(θo) · ρ/π )  +
//   f_coat(ωi, ωo) ]
//     + tint · (1 − p) · T(θo) · T̄ · ρ · A/π
//
// with E the light's irradiance (a point light's falloff at its true distance), V its visibility by a shadow
// ray, ρ the residual colour, T = 1 − F the coat's Schlick transmittance (T̄ its cosine-weighted hemispherical
// mean, for the ambient irradiance A), f_metal the piece's BRDF (an analytic preset, a specular-frame table
// or a MERL file) and f_coat the coat's GGX lobe — both evaluated for the actual directions of the light and
// of the viewer, in the frame of the interpolated vertex normal. No sphere map anywhere: where the kiosk
// assumes a distant viewer, distant lights, no shadows and per-vertex texture coordinates, this computes each
// per sample. The textures are the kiosk's own (the same residual texels, bilinear on the base level,
// REPEAT), so a difference between the two pictures is the rendering's, not the inputs'.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/brdf/brdf.h"
#include "core/brdf/clear_coat.h"
#include "core/geometry/mesh.h"
#include "core/image/image.h"
#include "core/raster/texture.h"
#include "core/raytrace/tiles.h"
#include "core/room/environment_map.h"

namespace urushi {

// A light in world space.
struct TraceLight {
  enum class Kind { kDirectional, kPoint };
  Kind kind = Kind::kDirectional;
  glm::vec3 direction{0.0f, 1.0f, 0.0f};  // directional: towards the light, unit length
  glm::vec3 position{0.0f, 2.0f, 0.0f};   // point
  Rgb irradiance{1.0f};                   // colour · intensity: E on a surface facing the light, before falloff
  glm::vec3 falloff{1.0f, 0.0f, 0.0f};    // point: E / (kc + kl·d + kq·d²)
};

struct TracePiece {
  const Mesh* mesh = nullptr;
  glm::mat4 model{1.0f};
  const Texture* residual = nullptr;  // RGB = ρ (linear), A = p; float or 8-bit; rows bottom-up as GL's
  const Brdf* metal = nullptr;        // nullptr: plain urushi (p ignored)
  bool mirror = false;                // an exhibit's mirror piece (TraceOptions::coat_mirror)
};

struct MakieScene {
  std::vector<TracePiece> pieces;
  std::vector<TraceLight> lights;
  ClearCoat coat;
  Rgb ambient{0.03f};
  RgbaF background{0.02f, 0.02f, 0.022f, 1.0f};
  glm::vec3 light_origin{0.0f};  // where distant_lights measures point lights from (the kiosk: the camera's target)
  // The room's light (core/room), importance-sampled at every hit with shadow rays; nullptr: none. It must
  // outlive the tracer. `environment_turn` turns its directions into the room's (the light gesture's turn).
  const EnvironmentMap* environment = nullptr;
  glm::mat3 environment_turn{1.0f};
};

// The kiosk's approximations, each of which can be switched on here to measure what it costs on its own:
// with all four on, the tracer computes per sample exactly what the kiosk computes per vertex and per sphere-map
// texel, and what differences remain are the rasterizer's (texgen interpolated between vertices, the sphere
// maps' resolution and fast mesh, Gouraud urushi, filtered 8-bit textures).
struct TraceOptions {
  int spp = 16;
  bool shadows = true;            // off: every light reaches every point that faces it
  bool coat_transmission = true;  // off: the urushi is lit without the coat's 1 − F, as the kiosk's Gouraud colour
  bool distant_lights = false;    // point lights as the sphere maps see them: from MakieScene::light_origin
  // The metal and the coat looked up as a sphere map holds them: for the view reflected about the normal,
  // r, the map's texel has normal m = normalize(r + a) and view a (the camera's axis, towards it), so f is
  // evaluated at (ωi, a) about m — the distant-viewer assumption of §3.2 — instead of at (ωi, ωo) about n.
  bool sphere_map_shading = false;
  int environment_samples = 8;  // directions drawn from the environment per camera sample, by its power
  // The coat mirrors the pieces: per sample one direction drawn from the coat's GGX lobe, and where it meets a
  // piece, that piece's radiance (shaded without a further bounce) through f_coat. kNone: the coat reflects the
  // lights and the room only; kMirrorPieces: at the pieces marked TracePiece::mirror only (the exhibit's mirror
  // pieces, what the kiosk's planar reflections draw); kEveryPiece: every coat (the box's walls mirror the tray).
  enum class CoatMirror { kNone, kMirrorPieces, kEveryPiece };
  CoatMirror coat_mirror = CoatMirror::kNone;
};

inline constexpr int kMaxSamplesPerPixel = 4096;

// The scene's trees and per-piece data; the meshes, textures and BRDFs must outlive it.
class MakieTracer {
 public:
  // Errors: a piece without mesh or texture, a scene with no lights, a light of zero or non-finite direction.
  static Result<std::unique_ptr<MakieTracer>> make(MakieScene scene, ThreadPool& pool);
  ~MakieTracer();

  // Linear radiance, top-down, width × height; alpha is the share of samples that hit a piece (1 inside, 0 on
  // the background). view and projection as the rasterizer takes them (core/raster/camera.h).
  ImageRgbaF render(const glm::mat4& view, const glm::mat4& projection, int width, int height,
                    const TraceOptions& options, ThreadPool& pool, const TileProgress& progress = {}) const;

  // What lies at each pixel centre, for masks: r = the metal fraction p there, a = 1 where a piece is hit.
  ImageRgbaF surface_at_pixel_centres(const glm::mat4& view, const glm::mat4& projection, int width, int height,
                                      ThreadPool& pool) const;

  struct Counts {
    std::size_t triangles = 0, bvh_bytes = 0;
  };
  Counts counts() const;

 private:
  struct Impl;
  explicit MakieTracer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace urushi
