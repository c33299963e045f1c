// The fast re-calculation of a sphere map (paper §3.3): instead of shading every pixel, each light gets an
// adaptive mesh over the part of the disc it lights, only the mesh's vertices are shaded with the BRDF, the
// triangles between them are Gouraud-interpolated by the fixed-function rasterizer, and the lights' meshes add up
// by additive blending into a float target.
//
// The mesh follows the BRDF. For a light from l and the viewer at V = +z, the pixel with normal N reflects the
// view ray into R = 2(N·V)N − V, and the angle θ between the outgoing direction V and the light's specular
// direction about N — the polar angle of the specular-frame table (§3.1) — equals the angle between R and l
// (reflecting both about N preserves it). So curves of constant θ are circles around l on the sphere of
// reflection directions, mapped onto the disc by N = normalize(R + V): the "ellipsoidal curves" of §3.3,
// centred on the highlight at N = normalize(l + V). The terminator N·l = 0 is the curve R·l = −V·l, a curve of
// constant θ too (θt = arccos(−V·l)), so rings from θ = 0 to θt cover exactly the lit part of the disc; the ring
// at θt passes through R = −V, which maps onto the rim, so the outer rings run along the rim of the lit side.
// - Rings (curves of constant θ) are spaced uniformly in log(1 + θ/w) − log(1 + (θt − θ)/w_rim), w the BRDF's
//   lobe width: dense near the highlight and again near the terminator, whose rings run along the rim where the
//   view grazes the sphere; sparse between.
// - Along each ring the vertices are spaced at equal arc length in the disc (the discrete arc-length
//   reparameterisation of §3.3), starting on the radial curve φ = 0 that runs from the highlight towards R = −V.
//   Unlike the paper's mesh, rings do not all have the same number of vertices: each gets as many as its length
//   needs, and neighbouring rings are zipped together by relative arc length, so that the small rings round the
//   highlight are not crowded with slivers (which cost the rasterizer per row, not per pixel).
// - Vertices on the rim are shaded at the outermost pixel centre and pushed slightly outside the disc, so that
//   the chords between them leave no pixel of the disc uncovered; pixels outside the disc are overwritten by
//   extend_rim() afterwards.
// - The shared path (SphereMapMeshOptions::path, the default from two lights on): one light's mesh covers the whole lit
// half of the
//   disc, so ten lights drew every lit pixel about six times, in slivers. Instead one disc mesh — a polar grid in
//   disc coordinates, circles uniform in the normal's polar angle (crowding towards the rim) — is drawn once for
//   all lights, its vertices shaded with the sum of the lights' smooth parts, and each light adds a lobe mesh of
//   the rings above out to θ = 3 lobe widths only. The split keeps the paper's idea (only vertices of rings and
//   radials are shaded, Gouraud blending adds the rest): a light's radiance f is s + (f − s) with s = β(θ)·f, β a
//   smoothstep from 0 at 1.5 lobe widths to 1 at 3, which the coarse disc mesh can carry; the lobe mesh's vertices
//   carry f minus what the disc mesh draws for s there — the disc mesh is a regular grid, so that is located and
//   interpolated exactly as the rasterizer does —, and its outer ring carries 0: no seam. Lobe rings are spaced
//   for equal Gouraud error across rings (density ∝ √|f″| of a model lobe) and get the segments their chords'
//   sagitta needs (many where the lobe falls steeply, few at the peak and in the tail). A light whose lobe would
//   reach its terminator (behind the sphere, lighting a crescent) keeps its whole mesh and puts nothing into the
//   disc mesh. Ten lights at 256²: 164 000 fragments instead of 314 000, 3 450 triangles instead of 10 900.
// Known limits (tests/spheremap): a few pixels at the two corners where the terminator meets the rim stay
// unlit (their radiance is ≈ 0), and for lights well behind the sphere, whose rings all pass close to R = −V
// where the map onto the disc is singular, a few per cent of the lit crescent is covered twice.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/raster/framebuffer.h"
#include "core/raster/texture.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

struct SphereMapMeshOptions {
  int rings = 20;         // curves of constant θ between the highlight centre and the terminator
  float edge = 0.15f;     // target distance between neighbours on a ring, in disc units (the disc is 2 wide)
  int min_segments = 24;  // vertices on the shortest ring
  int max_segments = 96;  // vertices on the longest ring
  // Which meshes (see above): one disc mesh for all lights plus a lobe mesh per light (kShared), or every light's
  // whole mesh as §3.3 draws it (kPerLight; the rings, edge and segment counts above are the whole meshes'); kAuto
  // shares from two lights on (for one light the disc mesh costs more than the half disc it saves) if the BRDF's
  // lobe has ended (fallen to 1 % of its height) at lobe_extent widths: not for a long GGX tail like the coat's.
  enum class Path { kAuto, kShared, kPerLight };
  Path path = Path::kAuto;
  int disc_rings = 10;               // circles of the disc mesh, the rim included
  int disc_sectors = 16;             // vertices on each circle
  float lobe_extent = 3.0f;          // lobe meshes reach θ = lobe_extent · the BRDF's lobe width
  int lobe_rings = 8;                // rings of a lobe mesh that stops short of the terminator
  int lobe_min_segments = 8;         // vertices on its shortest ring
  float lobe_chord_error = 0.0045f;  // chords along its rings err by at most this share of the peak
};

// One light's mesh in disc coordinates, with the radiance its vertices were shaded with.
struct LightMesh {
  std::vector<glm::vec2> positions;
  std::vector<Rgb> radiance;
  std::vector<glm::uvec3> triangles;
};

// The angular half-width of the BRDF's specular lobe (radians): where, at 30° incidence, f falls to half its
// value at the mirror direction (above the value 1 rad away). Clamped to [0.005, 0.6].
float lobe_width(const Brdf& brdf);

// The mesh of §3.3 for one light, shaded, for a map_size² map; empty when the light lights nothing of the
// visible hemisphere.
LightMesh build_light_mesh(const Brdf& brdf, const SphereLight& light, float lobe_width, int map_size,
                           const SphereMapMeshOptions& options = {});

class FastSphereMap {
 public:
  explicit FastSphereMap(ThreadPool& pool, SphereMapMeshOptions options = {});
  ~FastSphereMap();

  // Recomputes the map for `lights` (valid, see validate_lights) into `target`, a size×size RGBA float
  // framebuffer: meshes are built and shaded light by light in parallel (with fewer lights than threads, the
  // vertices of each light's mesh are shaded across the pool), then drawn in one additive draw.
  // The BRDF's lobe width is measured once per BRDF object.
  void render(const Brdf& brdf, std::span<const SphereLight> lights, Framebuffer& target);

  // The map of the last render() as an image (rows top-down, the rim extended outside the disc).
  static ImageRgbaF image(const Framebuffer& target);
  // The same map as a texture for sphere-map texgen, each texel's RGB scaled by `tint`: no image in between,
  // and the rows shared out on the pool (a map remade every frame costs these passes every frame).
  static Texture texture(const Framebuffer& target, ThreadPool& pool, const Rgb& tint = Rgb(1.0f));

  // The meshes of the last render(): one per light, or on the shared path the disc mesh first (its radiance the sum
  // over all lights) and then each light's lobe mesh (its radiance the difference it adds).
  const std::vector<LightMesh>& meshes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The meshes drawn over a picture of the map (the paper's Fig. 4, right), one colour per light.
ImageRgba8 draw_mesh_overlay(const ImageRgba8& picture, std::span<const LightMesh> meshes);

}  // namespace urushi
