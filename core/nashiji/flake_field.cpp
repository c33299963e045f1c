#include "core/nashiji/flake_field.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/base/simd.h"
#include "core/nashiji/superellipsoid.h"

namespace urushi {
namespace {

constexpr std::size_t kMaxCells = std::size_t{1} << 24;

// The flake's footprint on the surface: the x–y extent of its tilted bounding box [±a, ±b, ±c].
glm::vec2 footprint_half_extent(const Flake& f) {
  const glm::mat3 axes = glm::mat3_cast(f.orientation);
  const glm::vec3 e = f.half_axes;
  return {std::abs(axes[0].x) * e.x + std::abs(axes[1].x) * e.y + std::abs(axes[2].x) * e.z,
          std::abs(axes[0].y) * e.x + std::abs(axes[1].y) * e.y + std::abs(axes[2].y) * e.z};
}

simd::f32x4 load(const float* p) {
  simd::f32x4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Bit k set where lane k of a comparison result is set.
unsigned lane_bits(simd::i32x4 mask) {
#if defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_ps(reinterpret_cast<__m128>(mask)));
#else
  return (mask[0] ? 1u : 0u) | (mask[1] ? 2u : 0u) | (mask[2] ? 4u : 0u) | (mask[3] ? 8u : 0u);
#endif
}

}  // namespace

FlakeField::FlakeField(std::vector<Flake> flakes, std::span<const FlakeShape> shapes, bool exact)
    : flakes_(std::move(flakes)), shapes_(shapes.begin(), shapes.end()), exact_(exact) {
  if (flakes_.empty()) {
    cell_start_.assign(1, 0);
    return;
  }
  glm::vec2 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  double widths = 0;
  for (const Flake& f : flakes_) {
    const glm::vec2 half = footprint_half_extent(f);
    lo = glm::min(lo, glm::vec2(f.centre) - half);
    hi = glm::max(hi, glm::vec2(f.centre) + half);
    widths += 2.0 * std::max(f.half_axes.x, f.half_axes.y);
  }
  // Cells about a flake wide: a ray's path then crosses a few of them, each holding a few flakes.
  cell_ = static_cast<float>(widths / static_cast<double>(flakes_.size()));
  // Flakes too small for a float (validate refuses them, a coat made in code might not) make the cell 0, and the
  // doubling below would never end.
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = std::max({hi.x - lo.x, hi.y - lo.y, 1e-6f});
  const glm::vec2 span = glm::max(hi - lo, glm::vec2(cell_));
  while (static_cast<double>(std::ceil(span.x / cell_)) * std::ceil(span.y / cell_) > static_cast<double>(kMaxCells))
    cell_ *= 2.0f;
  inv_cell_ = 1.0f / cell_;
  origin_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(span.x * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(span.y * inv_cell_)));
  corner_ = origin_ + glm::vec2(static_cast<float>(nx_), static_cast<float>(ny_)) * cell_;

  auto cells_of = [&](const Flake& f, auto&& visit) {
    const glm::vec2 half = footprint_half_extent(f);
    const glm::vec2 a = (glm::vec2(f.centre) - half - origin_) * inv_cell_,
                    b = (glm::vec2(f.centre) + half - origin_) * inv_cell_;
    const int x0 = std::clamp(static_cast<int>(std::floor(a.x)), 0, nx_ - 1),
              x1 = std::clamp(static_cast<int>(std::floor(b.x)), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor(a.y)), 0, ny_ - 1),
              y1 = std::clamp(static_cast<int>(std::floor(b.y)), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        visit(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x));
  };
  // Each cell's flakes, then laid into its blocks from the highest flake down (ties in the order given).
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> count(cells + 1, 0);
  for (const Flake& f : flakes_) cells_of(f, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c <= cells; ++c) count[c] += count[c - 1];
  std::vector<std::uint32_t> members(count.back());
  std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
  for (std::size_t i = 0; i < flakes_.size(); ++i)
    cells_of(flakes_[i], [&](std::size_t c) { members[fill[c]++] = static_cast<std::uint32_t>(i); });
  std::vector<float> height(flakes_.size());  // the vertical half-extent of each flake's tilted box
  for (std::size_t i = 0; i < flakes_.size(); ++i) {
    const glm::mat3 axes = glm::mat3_cast(flakes_[i].orientation);
    const glm::vec3 e = flakes_[i].half_axes;
    height[i] = std::abs(axes[0].z) * e.x + std::abs(axes[1].z) * e.y + std::abs(axes[2].z) * e.z;
  }
  cell_start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + (count[c + 1] - count[c] + 3) / 4;
  Block empty{};
  for (int k = 0; k < 4; ++k) empty.index[k] = std::numeric_limits<std::uint32_t>::max();
  empty.z_low = std::numeric_limits<float>::max();
  empty.z_high = std::numeric_limits<float>::lowest();
  blocks_.assign(cell_start_.back(), empty);
  for (std::size_t c = 0; c < cells; ++c) {
    const auto first = members.begin() + count[c], last = members.begin() + count[c + 1];
    std::stable_sort(first, last, [&](std::uint32_t a, std::uint32_t b) {
      return flakes_[a].centre.z + height[a] > flakes_[b].centre.z + height[b];
    });
    for (auto it = first; it != last; ++it) {
      const std::uint32_t i = *it;
      const std::size_t slot = static_cast<std::size_t>(it - first);
      Block& b = blocks_[cell_start_[c] + slot / 4];
      const std::size_t k = slot % 4;
      const Flake& f = flakes_[i];
      const glm::mat3 axes = glm::mat3_cast(f.orientation);
      const glm::vec3 n = axes[2], u = axes[0] / f.half_axes.x, v = axes[1] / f.half_axes.y;
      const float e2 = f.layer < shapes_.size() ? shapes_[f.layer].e2 : 1.0f;
      b.cx[k] = f.centre.x, b.cy[k] = f.centre.y, b.cz[k] = f.centre.z;
      b.nx[k] = n.x, b.ny[k] = n.y, b.nz[k] = n.z;
      b.ux[k] = u.x, b.uy[k] = u.y, b.uz[k] = u.z;
      b.vx[k] = v.x, b.vy[k] = v.y, b.vz[k] = v.z;
      b.exponent[k] = 2.0f / e2;
      b.index[k] = i;
      b.alloy[k] = f.alloy;
      b.z_low = std::min(b.z_low, f.centre.z - height[i]);
      b.z_high = std::max(b.z_high, f.centre.z + height[i]);
    }
  }
  // A little wider than the flakes' boxes, so that a hit found at the slab's edge by another float rounding
  // of the same point is never outside the walk.
  const float pad = 1e-3f * cell_;
  z_low_ = std::numeric_limits<float>::max();
  z_high_ = std::numeric_limits<float>::lowest();
  for (std::size_t i = 0; i < flakes_.size(); ++i) {
    z_low_ = std::min(z_low_, flakes_[i].centre.z - height[i] - pad);
    z_high_ = std::max(z_high_, flakes_[i].centre.z + height[i] + pad);
  }
}

std::size_t FlakeField::memory_bytes() const {
  return flakes_.capacity() * sizeof(Flake) + blocks_.capacity() * sizeof(Block) +
         cell_start_.capacity() * sizeof(std::uint32_t);
}

bool FlakeField::test_exact(std::uint32_t index, const glm::vec3& origin, const glm::vec3& direction, float t_min,
                            float t_max, FlakeFieldHit& hit) const {
  const Flake& f = flakes_[index];
  const glm::quat to_flake = glm::conjugate(f.orientation);
  Superellipsoid s{f.half_axes, f.layer < shapes_.size() ? shapes_[f.layer] : FlakeShape{}};
  Ray ray{to_flake * (origin - f.centre), to_flake * direction, t_min, t_max};
  FlakeHit h;
  if (!intersect_superellipsoid(s, ray, h) || !(h.t > t_min)) return false;
  glm::vec3 n = f.orientation * h.normal;
  if (glm::dot(n, direction) > 0.0f) n = -n;
  hit = {h.t, index, n, f.alloy};
  return true;
}

struct FlakeField::RayLanes {
  simd::f32x4 ox, oy, oz, dx, dy, dz;
  explicit RayLanes(const glm::vec3& o, const glm::vec3& d)
      : ox{o.x, o.x, o.x, o.x},
        oy{o.y, o.y, o.y, o.y},
        oz{o.z, o.z, o.z, o.z},
        dx{d.x, d.x, d.x, d.x},
        dy{d.y, d.y, d.y, d.y},
        dz{d.z, d.z, d.z, d.z} {}
};

template <bool kAny>
bool FlakeField::test_block_exact(const Block& b, const glm::vec3& origin, const glm::vec3& direction, float t_min,
                                  float& best, FlakeFieldHit& hit) const {
  bool found = false;
  for (int k = 0; k < 4; ++k) {
    FlakeFieldHit h;
    if (b.index[k] == std::numeric_limits<std::uint32_t>::max()) continue;
    if (test_exact(b.index[k], origin, direction, t_min, best, h) &&
        (h.t < best || (h.t == best && h.flake < hit.flake) || !found)) {
      if constexpr (kAny) return true;
      best = h.t;
      hit = h;
      found = true;
    }
  }
  return found;
}

template <bool kAny>
inline bool FlakeField::test_block(const Block& b, const RayLanes& ray, float t_min, float& best,
                                   FlakeFieldHit& hit) const {
  using simd::f32x4;
  using simd::i32x4;
  const f32x4 nx = load(b.nx), ny = load(b.ny), nz = load(b.nz);
  const f32x4 cx = load(b.cx) - ray.ox, cy = load(b.cy) - ray.oy, cz = load(b.cz) - ray.oz;
  const f32x4 denominator = ray.dx * nx + ray.dy * ny + ray.dz * nz;
  const f32x4 t = (cx * nx + cy * ny + cz * nz) / denominator;  // empty lanes: 0/0, NaN, never valid
  const i32x4 valid = (t > t_min) & (t <= best);
  if (!simd::any(valid)) return false;
  const f32x4 px = t * ray.dx - cx, py = t * ray.dy - cy, pz = t * ray.dz - cz;
  const f32x4 x = px * load(b.ux) + py * load(b.uy) + pz * load(b.uz);
  const f32x4 y = px * load(b.vx) + py * load(b.vy) + pz * load(b.vz);
  const f32x4 x2 = x * x, y2 = y * y, r2 = x2 + y2;
  const i32x4 in_square = (x2 <= 1.0f) & (y2 <= 1.0f);
  const f32x4 exponent = load(b.exponent);
  // For 2/e2 ≥ 2 the superellipse holds the unit circle, for 2/e2 ≤ 2 the circle holds it: only the lanes
  // between the two need a power.
  const i32x4 square_like = exponent >= 2.0f;
  const i32x4 sure = valid & in_square & square_like & (r2 <= 1.0f);
  const i32x4 unsure = valid & in_square & ((square_like & (r2 > 1.0f)) | (~square_like & (r2 <= 1.0f)));
  const unsigned unsure_lanes = lane_bits(unsure);
  bool found = false;
  // Only the lanes that may be hits, in lane order (the tie rule below depends on it).
  for (unsigned lanes = lane_bits(sure | unsure); lanes != 0; lanes &= lanes - 1) {
    const int k = std::countr_zero(lanes);
    if ((unsure_lanes >> k & 1u) &&
        std::pow(std::abs(x[k]), exponent[k]) + std::pow(std::abs(y[k]), exponent[k]) > 1.0f)
      continue;
    if constexpr (kAny) return true;
    // The same t from two flakes: the one given first wins, whatever block or cell it is found in.
    if (t[k] < best || (t[k] == best && (!found || b.index[k] < hit.flake))) {
      best = t[k];
      const glm::vec3 n(nx[k], ny[k], nz[k]);
      hit = {t[k], b.index[k], denominator[k] > 0.0f ? -n : n, b.alloy[k]};
      found = true;
    }
  }
  return found;
}

template <bool kAny>
bool FlakeField::walk(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max,
                      FlakeFieldHit* hit) const {
  if (blocks_.empty() || !(t_max > t_min)) return false;
  const float inf = std::numeric_limits<float>::infinity();
  const glm::vec3 inverse(direction.x != 0.0f ? 1.0f / direction.x : inf,
                          direction.y != 0.0f ? 1.0f / direction.y : inf,
                          direction.z != 0.0f ? 1.0f / direction.z : inf);
  // Clip the segment to the grid's box: its rectangle on the surface and the heights the flakes span. Hits
  // are accepted up to the rectangle's exit (t1), but the walk only visits the cells where the ray is at the
  // flakes' heights (w0 to w1): the varnish above the flakes and the clear lacquer under the lowest hold none.
  float t0 = t_min, t1 = t_max;
  const float bounds[2][2] = {{origin_.x, corner_.x}, {origin_.y, corner_.y}};
  for (int axis = 0; axis < 2; ++axis) {
    const float o = origin[axis];
    if (direction[axis] == 0.0f) {
      if (o < bounds[axis][0] || o > bounds[axis][1]) return false;
      continue;
    }
    float a = (bounds[axis][0] - o) * inverse[axis], b = (bounds[axis][1] - o) * inverse[axis];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return false;
  float w0 = t0, w1 = t1;
  if (direction.z == 0.0f) {
    if (origin.z < z_low_ || origin.z > z_high_) return false;
  } else {
    float a = (z_low_ - origin.z) * inverse.z, b = (z_high_ - origin.z) * inverse.z;
    if (a > b) std::swap(a, b);
    w0 = std::max(w0, a);
    w1 = std::min(w1, b);
    if (w0 > w1) return false;
  }
  // Amanatides & Woo's walk over the cells the segment's shadow on the surface crosses. The start lies in the
  // grid's rectangle (but for rounding), so truncation clamped to the grid is its floor.
  const glm::vec2 start = (glm::vec2(origin + w0 * direction) - origin_) * inv_cell_;
  int ix = std::clamp(static_cast<int>(start.x), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(start.y), 0, ny_ - 1);
  const int step_x = direction.x > 0.0f ? 1 : -1, step_y = direction.y > 0.0f ? 1 : -1;
  const float delta_x = cell_ * std::abs(inverse.x), delta_y = cell_ * std::abs(inverse.y);
  auto boundary = [&](int axis, int i, int step) {
    const float edge = (axis == 0 ? origin_.x : origin_.y) + static_cast<float>(i + (step > 0 ? 1 : 0)) * cell_;
    return direction[axis] != 0.0f ? (edge - origin[axis]) * inverse[axis] : inf;
  };
  float next_x = boundary(0, ix, step_x), next_y = boundary(1, iy, step_y);
  const RayLanes lanes(origin, direction);
  float best = t1;
  bool found = false;
  FlakeFieldHit scratch;
  FlakeFieldHit& out = hit ? *hit : scratch;
  float entry = w0;
  for (;;) {
    const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
    const float exit = std::min(next_x, next_y);
    // The heights the ray passes at inside this cell, up to the nearest hit so far.
    const float za = origin.z + entry * direction.z;
    float zb = origin.z + std::min(exit, best) * direction.z;
    for (std::uint32_t k = cell_start_[c], end = cell_start_[c + 1]; k < end; ++k) {
      const Block& b = blocks_[k];
      if (b.z_high < std::min(za, zb)) break;  // every later block lies lower still
      if (b.z_low > std::max(za, zb)) continue;
      if (exact_ ? test_block_exact<kAny>(b, origin, direction, t_min, best, out)
                 : test_block<kAny>(b, lanes, t_min, best, out)) {
        if constexpr (kAny) return true;
        found = true;
        zb = origin.z + std::min(exit, best) * direction.z;
      }
    }
    if (exit >= best || exit >= w1) break;  // a later cell's hits lie beyond this cell's exit
    entry = exit;
    // Branch-free: which way the walk steps is a coin toss the predictor cannot learn.
    const bool along_x = next_x < next_y;
    ix += along_x ? step_x : 0;
    iy += along_x ? 0 : step_y;
    next_x = along_x ? next_x + delta_x : next_x;
    next_y = along_x ? next_y : next_y + delta_y;
    if (static_cast<unsigned>(ix) >= static_cast<unsigned>(nx_) ||
        static_cast<unsigned>(iy) >= static_cast<unsigned>(ny_))
      break;
  }
  return found;
}

bool FlakeField::intersect(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max,
                           FlakeFieldHit& hit) const {
  return walk<false>(origin, direction, t_min, t_max, &hit);
}

bool FlakeField::occluded(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max) const {
  return walk<true>(origin, direction, t_min, t_max, nullptr);
}

}  // namespace urushi
