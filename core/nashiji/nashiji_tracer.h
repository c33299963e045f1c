// Nashiji ray traced (paper §5, Fig. 7): a flat panel — a box lid — or curved pieces — meshes with a UV map,
// the coat laid over it as a locally flat shell (surface_chart.h) — under a clear coat in which every flake is
// explicit, seen through the coat's refracting top surface, so that each eye sees each flake where it really
// lies: at depth d below the surface it appears at ≈ d/n (the refraction's apparent depth), not on the surface
// as every surface glint model draws it. Rendered one view at a time: stereo.h makes the two eyes' views.
//
// Per primary ray the tracer finds where the ray meets the coat's top surface, and the coat slab
// (coat_slab.h) works out the light's path through the coat from there:
//  1. The top surface (z = coat thickness in the slab frame): Fresnel (exact, unpolarised, index n of the top
//     varnish) splits the light; the coat's glossy reflection of the lights is added (the clear coat of
//     core/brdf/clear_coat.h), and the ray refracts into the coat.
//  2. Inside, the refracted ray walks the flake field (flake_field.h) down to the ground. A flake is a metal
//     mirror with a slight roughness (optics.h: Beckmann about the flake's normal with the alloy's Schlick
//     Fresnel). The urushi ground (z = 0) is Lambertian of the coat's ground colour — or, where the panel's
//     makie motif lies, the motif's metal.
//  3. Each light reaches a point inside along its refracted direction, through the top (transmittance 1 − F),
//     unless a flake above is in the way (shadow rays in the field), and is absorbed on the way by each layer
//     it crosses (Beer–Lambert, §5), as is the light on its way up to the viewer.
//  4. Radiance leaving the coat is T/n² of the radiance inside (Veach 1997, §5.2): a Lambertian ground under a
//     clear coat looks darker by about 1/n², as real coated lacquer.
// The flat panel's rays are found by one plane and shaded four at a time (CoatSlab::shade_lanes, the bits of
// one at a time); the picture is made in tiles on the pool (core/raytrace/tiles.h), each pixel's samples summed
// in their order, so that any thread count gives the same bits.
// A curved piece's primary ray finds its top surface in a BVH (core/raytrace), and at the hit the coat is the flat
// slab of the tangent plane: the same steps 1–4 run there, in the frame of the interpolated shading normal, the
// flakes found in the chart's field through its local Jacobian (surface_chart.h); the lights are those the point
// sees (the piece's own shadow by a BVH shadow ray), taken as directional at the hit.
// Not modelled: light reflected between flakes, or back down by the top surface; flakes' edges (the platelet
// test) unless `exact_flakes`.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/brdf/brdf.h"
#include "core/image/image.h"
#include "core/nashiji/coat.h"
#include "core/nashiji/flake_field.h"
#include "core/nashiji/surface_chart.h"
#include "core/raytrace/makie_tracer.h"
#include "core/raytrace/tiles.h"

namespace urushi {

// The panel in the room: slab frame → room by `placement` (x along the panel's width, y along its depth, z up
// out of the coat), origin at a corner; the coat covers [0, size.x] × [0, size.y].
struct NashijiPanel {
  glm::mat4 placement{1.0f};  // rigid: a rotation and a translation
  glm::dvec2 size_m{0.10, 0.06};
  NashijiCoat coat = default_nashiji_coat();
  // A makie motif on the ground (optional): alpha = the metal's coverage p across the panel (v = 0 at the
  // image's bottom row, as textures), drawn with `motif_metal`. Give the coat's layers a density map that leaves
  // the motif clear, or the flakes lie over it as in real pieces with nashiji ground around makie.
  std::shared_ptr<const ImageRgbaF> motif;
  BrdfPtr motif_metal;
};

// A curved nashiji piece: a mesh whose UV map carries the coat (surface_chart.h), placed in the room.
struct NashijiSurface {
  std::string name = "nashiji piece";  // starts its errors: a file, or an exhibit's key
  std::shared_ptr<const Mesh> mesh;    // with UVs; in its own space
  glm::mat4 model{1.0f};               // the piece's space to the room
  NashijiCoat coat = default_nashiji_coat();
  // A makie motif on the ground (optional), alpha = the metal's coverage p over the UV map (v = 0 at the image's
  // bottom row), drawn with `motif_metal`; density maps span the UV map too (their extent is ignored: the
  // chart's Lu × Lv is the field's).
  std::shared_ptr<const ImageRgbaF> motif;
  BrdfPtr motif_metal;
};

// The most lights a tracer takes: a curved piece's are made per hit, in arrays this long on the stack. Every
// way of setting lights (make, make_with_flakes, set_lights) refuses more, with an Error naming the limit.
inline constexpr std::size_t kMaxNashijiLights = 16;

struct NashijiOptions {
  int spp = 1;
  bool exact_flakes = false;      // superellipsoids instead of platelets
  float flake_roughness = 0.08f;  // Beckmann RMS slope of a flake's face: beaten metal is nearly a mirror
  Rgb ambient{0.02f};             // radiance of the room around, reflected by the flakes and the coat
  RgbaF background{0.02f, 0.02f, 0.022f, 1.0f};
  // The flat panel's rays shaded four at a time (the same bits as one at a time, in less time: docs/nashiji.md);
  // off, one at a time, as curved pieces always are: the reference the packets are tested against.
  bool ray_packets = true;
};

class NashijiTracer {
 public:
  // Generates the flakes (distribution.h: errors from validate come back here, before any rendering) and
  // indexes them. Lights as the makie tracer takes them, in the room.
  static Result<std::unique_ptr<NashijiTracer>> make(const NashijiPanel& panel, std::vector<TraceLight> lights,
                                                     const NashijiOptions& options, ThreadPool& pool);
  // The same with the flakes given (slab frame) instead of generated from the coat, whose layers then only set
  // the optics (absorption, exponents, index): for measurements with flakes placed by hand.
  static Result<std::unique_ptr<NashijiTracer>> make_with_flakes(const NashijiPanel& panel, std::vector<Flake> flakes,
                                                                 std::vector<TraceLight> lights,
                                                                 const NashijiOptions& options);
  // Curved pieces, each with its own coat and chart; the flakes of each are generated over its chart
  // (flakes_of_chart). Errors: a mesh without UVs (named by NashijiSurface::name), a bad coat, no lights.
  static Result<std::unique_ptr<NashijiTracer>> make(std::span<const NashijiSurface> surfaces,
                                                     std::vector<TraceLight> lights, const NashijiOptions& options,
                                                     ThreadPool& pool);
  ~NashijiTracer();

  // Linear radiance, top-down; alpha = share of samples that hit the panel.
  ImageRgbaF render(const glm::mat4& view, const glm::mat4& projection, int width, int height, ThreadPool& pool,
                    const TileProgress& progress = {}) const;

  // New lights (room space), e.g. turned with the piece: cheap, the flakes stay. More than kMaxNashijiLights
  // is an Error, and the tracer keeps the lights it had.
  Status set_lights(std::vector<TraceLight> lights);

  std::size_t flake_count() const;
  std::size_t memory_bytes() const;  // flakes and their index (and the pieces' BVH)
  const NashijiOptions& options() const;
  void set_samples_per_pixel(int spp);

 private:
  struct Impl;
  explicit NashijiTracer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace urushi
