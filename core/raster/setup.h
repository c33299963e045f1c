// Primitive assembly and triangle setup: clipping in homogeneous coordinates, the viewport transform, culling,
// and the fixed-point edge functions and attribute planes the tile rasterizer evaluates.
//
// Numeric contract (docs/fixed_function.md §1–§5):
// - Vertices snap to 1/256 pixel (kSubpixelBits = 8, as llvmpipe's FIXED_ORDER), after moving the origin to the
//   centre of pixel (0, 0): X = round_half_even((x_w − ½)·256). Pixel (i, j) is then sampled at (256i, 256j).
// - Triangles that cross a plane of the view volume are clipped against it, in x and y as well as near and
//   far, as llvmpipe's draw module does (draw_pipe_clip.c: same plane order, same intersection arithmetic).
//   Clipping at the viewport rather than at a wide guard band also keeps far-off vertices out of the attribute
//   planes, whose rounding they would otherwise magnify where a texture is minified hundreds of times.
//   Snapped coordinates are then within [−2^7, 2^22], edge coefficients within ±2^23 and edge values within
//   ±2^46: int64 holds them with room to spare.
// - Coverage: E(X, Y) = A·X + B·Y + C > 0 inside a counter-clockwise triangle. Ties (E = 0) are inside on left
//   edges (A > 0) and on horizontal bottom edges (A = 0, B > 0), outside on the others: llvmpipe's rule, which
//   draws every edge shared by two triangles exactly once. The tie rule is folded into C, so that the test is E ≥ 0.
// - Attributes (1/w, colour/w, s/w, t/w) and window z are planes a0 + ax·(x − x0) + ay·(y − y0) in float
//   window coordinates, evaluated at pixel centres (i + ½, j + ½); colours and texture coordinates are
//   perspective-correct: f = plane(f/w) / plane(1/w).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/raster/state.h"
#include "core/raster/vertex_stage.h"

namespace urushi {

inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixelOne = 1 << kSubpixelBits;
inline constexpr int kMaxViewport = 16384;

struct Plane {
  float a0, ax, ay;
};

// What the coverage and depth pass needs: one 64-byte cache line per triangle.
//
// Pixel (i, j) is inside when every E = 256·(a·i + b·j) + c ≥ 0. Because c = 256·⌊c/256⌋ + r with 0 ≤ r < 256,
// that is exactly K = a·i + b·j + ⌊c/256⌋ ≥ 0: the same test in whole pixels. For all but huge triangles K fits
// 32 bits over the bounding box, measured from its corner (k0 = K at (x0, y0)), and the tile pass tests four
// pixels at a time in 32-bit lanes. Huge triangles (`large` ≠ kSmall) keep their 64-bit c in SetupOutput.
// (⌊c/256⌋ is c >> 8: an arithmetic shift floors.)
inline constexpr std::uint32_t kSmall = 0xFFFFFFFFu;
struct alignas(64) TriangleCoverage {
  std::int32_t a[3], b[3];      // edge coefficients per 1/256 pixel, and per pixel in K
  std::int32_t k0[3];           // K at (x0, y0), when small
  std::int16_t x0, y0, x1, y1;  // covered pixel bounding box, inclusive, inside the viewport
  Plane z;
  std::uint32_t large;  // kSmall, or where SetupOutput keeps the 64-bit edge constants
  // c mod 256 per edge: what ⌊c/256⌋ in K drops, and what a sample's offset (o_x, o_y) adds to before it
  // carries into K: K_s = K + ⌊(r + a·o_x + b·o_y)/256⌋ (multisampling, docs/fixed_function.md §17).
  std::uint8_t rem[3];
  bool small() const { return large == kSmall; }
};
static_assert(sizeof(TriangleCoverage) == 64);

// Whether pixel (x, y) of the bounding box is covered, tie rule included; `c`: SetupOutput::edge_constants.
inline bool covers(const TriangleCoverage& t, const std::int64_t* c, int x, int y) {
  bool inside = true;
  if (t.small()) {
    for (int e = 0; e < 3; ++e) inside &= t.k0[e] + t.a[e] * (x - t.x0) + t.b[e] * (y - t.y0) >= 0;
  } else {
    for (int e = 0; e < 3; ++e)
      inside &= c[e] + std::int64_t{t.a[e]} * kSubpixelOne * x + std::int64_t{t.b[e]} * kSubpixelOne * y >= 0;
  }
  return inside;
}

// The interpolated attributes, read only for visible pixels: AttributeLayout::stride() floats per triangle, the
// planes' origin (x0, y0) in window coordinates and then a0, ax, ay of each plane. Plane 0 is 1/w, planes 1–4
// colour/w when the layout has colour, then s/w and t/w for each distinct texture coordinate pair in order;
// an eye-linear unit's pair is followed by r/w and q/w (the pair kRqPair).
// Only the planes a draw reads are stored, to keep setup's memory traffic small.
inline constexpr int kMaxPlanes = 1 + 4 + 2 * kMaxTextureUnits + 2;  // + r/w, q/w of one eye-linear unit
static_assert(kMaxPlaneValues >= 1 + kMaxPlanes && kMaxPlaneValues % 4 == 0);
struct TriangleAttributes {
  const float* data;
  float x0() const { return data[0]; }
  float y0() const { return data[1]; }
  Plane plane(int k) const { return {data[2 + 3 * k], data[3 + 3 * k], data[4 + 3 * k]}; }
};

// Which attributes the fragment stage reads; fixed per draw. Units with sphere-map texgen share one pair of
// coordinate planes: the vertex stage gives them the same coordinates, and clipping and setup do the same
// arithmetic on the same bits, so their planes would be equal (the kiosk's metal and coat maps).
struct AttributeLayout {
  explicit AttributeLayout(const DrawState& state);
  bool colour;                  // the primary colour is read (MODULATE, DECAL, ADD, no texture…)
  int units[kMaxTextureUnits];  // enabled units in order
  int unit_count;
  int coordinate_plane[kMaxTextureUnits];      // per enabled unit, the plane of its s/w (t/w follows)
  int coordinate_units[kMaxTextureUnits + 1];  // the unit whose coordinates each pair of planes interpolates
  int coordinate_count;
  int projective_unit;  // the unit with eye-linear texgen (its planes s, t, r, q follow each other), or −1
  int plane_count;
  int stride() const { return 2 + 3 * plane_count; }
  int value_groups() const { return (1 + plane_count + 3) / 4; }  // vectors of WindowVertex::plane_values
};

inline constexpr int kRqPair = -1;  // AttributeLayout::coordinate_units: ClipVertex::rq

struct SetupTarget {
  int width;
  int height;
  bool cull_ccw;  // counter-clockwise triangles (in window coordinates) are culled, front_ccw resolved
  bool cull_cw;
  // Samples per pixel: with more than one, the bounding box also holds the pixels whose samples alone are
  // covered (kMaxSampleOffset around each centre).
  int samples = 1;
  // GL_CLIP_PLANE0 in clip coordinates: the eye-space plane times the inverse projection (Mesa's
  // _ClipUserPlane), clipped against after the view volume's six planes, as llvmpipe's draw module does.
  bool user_clip = false;
  glm::vec4 user_plane{0.0f};
};

// DrawState's clip plane in clip coordinates.
glm::vec4 clip_space_plane(const DrawState& state);

// The farthest a sample lies from its pixel's centre, in 1/256 pixel, in x or y (4× multisampling).
inline constexpr int kMaxSampleOffset = 96;

// The triangles one chunk of a draw sets up: grow-only buffers kept from draw to draw, so that once they have
// grown, appending a triangle costs neither an allocation nor zero-filling.
class SetupOutput {
 public:
  void reset(int stride) {
    count_ = 0;
    large_count_ = 0;
    stride_ = static_cast<std::size_t>(stride);
    attributes_.resize(coverage_.size() * stride_ + kAttributePadding);
  }
  std::size_t size() const { return count_; }
  const TriangleCoverage& coverage(std::size_t i) const { return coverage_[i]; }
  // The 64-bit edge constants of a triangle that is not small (nullptr for a small one).
  const std::int64_t* edge_constants(const TriangleCoverage& t) const {
    return t.small() ? nullptr : large_[t.large].data();
  }
  std::uint32_t keep_edge_constants(const std::int64_t c[3]) {
    if (large_count_ == large_.size()) large_.resize(std::max<std::size_t>(16, 2 * large_.size()));
    large_[large_count_] = {c[0], c[1], c[2]};
    return static_cast<std::uint32_t>(large_count_++);
  }
  TriangleAttributes attributes(std::size_t i) const { return {attributes_.data() + i * stride_}; }

  // Room for one more triangle: its coverage record and stride() floats of attributes.
  TriangleCoverage& append(float*& attributes) {
    if (count_ == coverage_.size()) {
      coverage_.resize(std::max<std::size_t>(256, 2 * coverage_.size()));
      attributes_.resize(coverage_.size() * stride_ + kAttributePadding);
    }
    attributes = attributes_.data() + count_ * stride_;
    return coverage_[count_++];
  }

 private:
  // Setup stores planes four at a time, as four floats each, the lanes past the layout's last plane too; what
  // lies beyond a record is overwritten by the next triangle, or lands here after the last one.
  static constexpr std::size_t kAttributePadding = 16;
  std::vector<TriangleCoverage> coverage_;
  std::vector<float> attributes_;
  std::vector<std::array<std::int64_t, 3>> large_;
  std::size_t large_count_ = 0;
  std::size_t count_ = 0;
  std::size_t stride_ = 0;
};

// Bits 0–5: outside the view volume's right, left, top, bottom, near or far plane; bit 6: outside the target's
// user clip plane. NaN or infinite coordinates set kNotFinite instead.
inline constexpr unsigned kNotFinite = 1u << 16;
unsigned clip_codes(const glm::vec4& clip, const SetupTarget& target);

// Sets clip_codes and, for a vertex inside the view volume, its window coordinates and plane values: each
// vertex is projected once, not once per triangle that uses it.
void project_vertex(ClipVertex& v, const SetupTarget& target, const AttributeLayout& layout);

// Sets up one triangle, clipping it first if it leaves the view volume; appends zero to seven triangles. The vertices'
// clip_codes must be set.
void setup_triangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, const SetupTarget& target,
                    const AttributeLayout& layout, SetupOutput& out);

}  // namespace urushi
