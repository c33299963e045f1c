#include "core/brdf/table_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "core/base/fast_math.h"

namespace urushi {
namespace {

// One axis of a lookup: up to four nodes and their weights; `pole` marks nodes reached across a pole.
struct Taps {
  int count = 0;
  int index[4] = {0, 0, 0, 0};
  float weight[4] = {0, 0, 0, 0};
  bool pole[4] = {false, false, false, false};
};

// A node index past an end of an axis, as the node it equals. An axis with nodes on its ends mirrors about
// the end node (−1 → 1); a centred axis, whose end lies half a cell beyond its first node, about the end
// itself (−1 → 0).
int resolve(int r, int n, bool centred, AxisEnd lower, AxisEnd upper, bool& pole) {
  const int half = centred ? 1 : 0;
  if (r < 0) {
    if (lower == AxisEnd::kPole) pole = true;
    r = lower == AxisEnd::kClamp ? 0 : -r - half;
  }
  if (r > n - 1) r = upper == AxisEnd::kMirror ? 2 * (n - 1) - r + half : n - 1;
  return std::clamp(r, 0, n - 1);  // a mirror of a one- or two-node axis can still fall outside
}

Taps taps(const GradedAxis& axis, AxisEnd lower, AxisEnd upper, float x, Interpolation interpolation) {
  Taps t;
  const int n = axis.count;
  if (n == 1) {
    t.count = 1;
    t.weight[0] = 1.0f;
    return t;
  }
  const float p = axis.position(x);  // from −½ on a centred axis: the half cell before its first node
  const int i = std::min(static_cast<int>(std::floor(p)), n - 2);
  const float u = p - static_cast<float>(i);
  if (interpolation == Interpolation::kMultilinear) {
    t.count = 2;
    for (int m = 0; m < 2; ++m) t.index[m] = resolve(i + m, n, axis.centred, lower, upper, t.pole[m]);
    t.weight[0] = 1.0f - u;
    t.weight[1] = u;
    return t;
  }
  // Catmull–Rom: the cubic through nodes i and i+1 whose slopes there are the central differences.
  const float u2 = u * u, u3 = u2 * u;
  t.count = 4;
  t.weight[0] = 0.5f * (-u3 + 2.0f * u2 - u);
  t.weight[1] = 0.5f * (3.0f * u3 - 5.0f * u2 + 2.0f);
  t.weight[2] = 0.5f * (-3.0f * u3 + 4.0f * u2 + u);
  t.weight[3] = 0.5f * (u3 - u2);
  if (i >= 1 && i + 2 <= n - 1) {  // all four nodes inside the axis: nothing to resolve
    for (int m = 0; m < 4; ++m) t.index[m] = i - 1 + m;
    return t;
  }
  for (int m = 0; m < 4; ++m) t.index[m] = resolve(i - 1 + m, n, axis.centred, lower, upper, t.pole[m]);
  return t;
}

template <typename V, typename T>
V load_lanes(const T (&a)[4]) {
  V v;
  std::memcpy(&v, a, sizeof v);
  return v;
}

// The Catmull–Rom taps of the three axes of a padded table at once (lane a: axis a), each as taps() finds and
// weighs them — GradedAxis::position, the cell, the cubic's weights, the same operations lane by lane, so the
// same bits — with the four nodes given as the first one's index in the axis padded with `ghosts` nodes.
struct CubicTapLanes {
  simd::i32x4 first;
  simd::f32x4 weight[4];  // weight[m], lane a: that of axis a's node first + m
};

template <typename Axes>
[[gnu::always_inline]] inline CubicTapLanes cubic_taps(const Axes& axes, simd::f32x4 x, int ghosts) {
  const simd::f32x4 zero{}, one = zero + 1.0f;
  simd::f32x4 u = (x - load_lanes<simd::f32x4>(axes.lo)) / load_lanes<simd::f32x4>(axes.span);
  u = u > zero ? (u < one ? u : one) : zero;  // NaN → 0
  simd::f32x4 g = u;
  if (axes.any_graded)
    for (int a = 0; a < 3; ++a)
      if (axes.graded[a]) g[a] = std::pow(u[a], axes.inverse_grading[a]);
  const simd::f32x4 last = load_lanes<simd::f32x4>(axes.last);
  // Centred: half a cell at each end lies outside the nodes (GradedAxis::position).
  simd::f32x4 centred = g * load_lanes<simd::f32x4>(axes.count) - 0.5f;
  centred = centred < zero - 0.5f ? zero - 0.5f : (last < centred ? last : centred);
  const simd::f32x4 p = load_lanes<simd::i32x4>(axes.centred) ? centred : g * last;
  // Conversion rounds toward zero; p ≥ −½, so below 0 the floor is one less (a true comparison is −1).
  simd::i32x4 i = __builtin_convertvector(p, simd::i32x4);
  i += __builtin_convertvector(i, simd::f32x4) > p;
  const simd::i32x4 last_cell = load_lanes<simd::i32x4>(axes.last_cell);
  i = i < last_cell ? i : last_cell;
  const simd::f32x4 f = p - __builtin_convertvector(i, simd::f32x4);
  const simd::f32x4 f2 = f * f, f3 = f2 * f;
  CubicTapLanes t;
  t.first = i - 1 + ghosts;
  t.weight[0] = 0.5f * (-f3 + 2.0f * f2 - f);
  t.weight[1] = 0.5f * (3.0f * f3 - 5.0f * f2 + 2.0f);
  t.weight[2] = 0.5f * (-3.0f * f3 + 4.0f * f2 + f);
  t.weight[3] = 0.5f * (f3 - f2);
  return t;
}

// The lookup's sum Σa Σb (w0a·w1b)·(Σc w2c·row_ab[k_c]) over the taps of the three axes, always in this order
// of operations (TableGrid::lookup sums its padded block in the same order).
simd::f32x4 sum_taps(const Taps& t0, const Taps& t1, const Taps& t2, const simd::f32x4* stored, int n1, int n2) {
  const int count0 = t0.count, count1 = t1.count, count2 = t2.count;
  int flipped[4];  // axis 2's taps seen across one pole, where the azimuth turns by π
  for (int c = 0; c < count2; ++c) flipped[c] = n2 - 1 - t2.index[c];
  simd::f32x4 sum{0.0f, 0.0f, 0.0f, 0.0f};
  for (int a = 0; a < count0; ++a) {
    for (int b = 0; b < count1; ++b) {
      const bool flip = t0.pole[a] != t1.pole[b];  // crossing two poles turns the azimuth by 2π
      const simd::f32x4* row = &stored[(static_cast<std::size_t>(t0.index[a]) * static_cast<std::size_t>(n1) +
                                        static_cast<std::size_t>(t1.index[b])) *
                                       static_cast<std::size_t>(n2)];
      const int* k = flip ? flipped : t2.index;
      simd::f32x4 along{0.0f, 0.0f, 0.0f, 0.0f};
      for (int c = 0; c < count2; ++c) along += t2.weight[c] * row[k[c]];
      sum += (t0.weight[a] * t1.weight[b]) * along;
    }
  }
  return sum;
}

Rgb sanitize(const Rgb& f) {
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = std::isfinite(f[c]) && f[c] > 0.0f ? f[c] : 0.0f;
  return out;
}

}  // namespace

float GradedAxis::node(int k) const {
  if (count <= 1 && !centred) return lo;
  const float u = centred ? (static_cast<float>(k) + 0.5f) / static_cast<float>(count)
                          : static_cast<float>(k) / static_cast<float>(count - 1);
  return lo + (hi - lo) * (grading == 1.0f ? u : std::pow(u, grading));
}

float GradedAxis::position(float x) const {
  if (count <= 1) return 0.0f;
  float u = (x - lo) / (hi - lo);
  u = u > 0.0f ? (u < 1.0f ? u : 1.0f) : 0.0f;  // NaN → 0
  const float g = grading == 1.0f ? u : std::pow(u, 1.0f / grading);
  if (!centred) return g * static_cast<float>(count - 1);
  // Half a cell at each end lies outside the nodes: the lower half cell is interpolated towards the mirror or
  // pole image of the first node (resolve()), the upper one is constant.
  return std::clamp(g * static_cast<float>(count) - 0.5f, -0.5f, static_cast<float>(count - 1));
}

TableGrid::TableGrid(const GridShape& shape, TableOptions options, std::vector<Rgb> entries)
    : shape_(shape), options_(options), entries_(std::move(entries)) {
  if (options_.values == ValueSpace::kLog) {
    Rgb top(0.0f);
    for (const Rgb& e : entries_) top = glm::max(top, e);
    epsilon_ = glm::max(1e-6f * top, Rgb(1e-30f));
  }
  stored_.reserve(entries_.size());
  for (const Rgb& e : entries_) {
    const Rgb v = options_.values == ValueSpace::kLog ? glm::log(e + epsilon_) : e;
    stored_.push_back(simd::f32x4{v.r, v.g, v.b, 0.0f});
  }
  const auto& axes = shape_.axes;
  if (options_.interpolation != Interpolation::kCubic ||
      std::any_of(axes.begin(), axes.end(), [](const GradedAxis& a) { return a.count < 2; }))
    return;
  // Every node index a cubic lookup can ask for: from −2 (a centred axis's lower half cell) to count.
  std::array<std::vector<std::pair<int, bool>>, 3> resolved;  // (node, reached across a pole)
  for (int a = 0; a < 3; ++a) {
    for (int r = -kGhosts; r < axes[a].count + kGhosts; ++r) {
      bool pole = false;
      const int node = resolve(r, axes[a].count, axes[a].centred, shape_.lower[a], shape_.upper[a], pole);
      resolved[a].emplace_back(node, pole);
    }
  }
  for (int a = 0; a < 4; ++a) {
    const GradedAxis& axis = axes[std::min(a, 2)];
    cubic_.lo[a] = axis.lo;
    cubic_.span[a] = axis.hi - axis.lo;
    cubic_.count[a] = static_cast<float>(axis.count);
    cubic_.last[a] = static_cast<float>(axis.count - 1);
    cubic_.inverse_grading[a] = 1.0f / axis.grading;
    cubic_.last_cell[a] = axis.count - 2;
    cubic_.centred[a] = axis.centred ? -1 : 0;
    cubic_.graded[a] = axis.grading == 1.0f ? 0 : -1;
    cubic_.any_graded = cubic_.any_graded || axis.grading != 1.0f;
  }
  padded1_ = static_cast<int>(resolved[1].size());
  padded2_ = static_cast<int>(resolved[2].size());
  padded_.reserve(resolved[0].size() * resolved[1].size() * resolved[2].size());
  const int n2 = axes[2].count;
  for (const auto& [i0, pole0] : resolved[0])
    for (const auto& [i1, pole1] : resolved[1])
      for (const auto& node2 : resolved[2]) {  // as sum_taps(): crossing one pole turns the azimuth by π
        const int i2 = node2.first;
        padded_.push_back(stored_[index(i0, i1, pole0 != pole1 ? n2 - 1 - i2 : i2)]);
      }
  stored_ = {};  // the padded copy holds every value a lookup reads
}

Rgb TableGrid::lookup(float x0, float x1, float x2) const {
  if (!padded_.empty()) {  // the common case, summed in sum_taps()'s order
    const CubicTapLanes t = cubic_taps(cubic_, simd::f32x4{x0, x1, x2, x2}, kGhosts);
    const std::size_t stride0 = static_cast<std::size_t>(padded1_) * static_cast<std::size_t>(padded2_);
    const std::size_t stride1 = static_cast<std::size_t>(padded2_);
    const simd::f32x4* block =
        &padded_[static_cast<std::size_t>(t.first[0]) * stride0 + static_cast<std::size_t>(t.first[1]) * stride1 +
                 static_cast<std::size_t>(t.first[2])];
    simd::f32x4 sum{0.0f, 0.0f, 0.0f, 0.0f};
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        const simd::f32x4* row = block + static_cast<std::size_t>(a) * stride0 + static_cast<std::size_t>(b) * stride1;
        simd::f32x4 along{0.0f, 0.0f, 0.0f, 0.0f};
        for (int c = 0; c < 4; ++c) along += t.weight[c][2] * row[c];
        sum += (t.weight[a][0] * t.weight[b][1]) * along;
      }
    }
    return value_of(sum);
  }
  const Taps t0 = taps(shape_.axes[0], shape_.lower[0], shape_.upper[0], x0, options_.interpolation);
  const Taps t1 = taps(shape_.axes[1], shape_.lower[1], shape_.upper[1], x1, options_.interpolation);
  const Taps t2 = taps(shape_.axes[2], shape_.lower[2], shape_.upper[2], x2, options_.interpolation);
  const int n1 = shape_.axes[1].count, n2 = shape_.axes[2].count;
  const simd::f32x4 sum = sum_taps(t0, t1, t2, stored_.data(), n1, n2);
  return value_of(sum);
}

// f from the interpolated sum: log(f + ε) back to f by a four-lane exp (within 2 ulp of expf, fast_math.h),
// clamped to ≥ 0 and finite.
Rgb TableGrid::value_of(simd::f32x4 sum) const {
  if (options_.values == ValueSpace::kLog) {
    const simd::f32x4 e = exp_lanes(sum);
    return sanitize(Rgb(e[0], e[1], e[2]) - epsilon_);
  }
  return sanitize(Rgb(sum[0], sum[1], sum[2]));
}

std::vector<Rgb> sample_grid(const GridShape& shape, const Brdf& source,
                             const std::function<DirectionPair(float, float, float)>& node_pair) {
  std::vector<Rgb> out;
  out.reserve(static_cast<std::size_t>(shape.entries()));
  for (int i = 0; i < shape.axes[0].count; ++i) {
    for (int j = 0; j < shape.axes[1].count; ++j) {
      for (int k = 0; k < shape.axes[2].count; ++k) {
        const DirectionPair p = node_pair(shape.axes[0].node(i), shape.axes[1].node(j), shape.axes[2].node(k));
        out.push_back(sanitize(source.eval(lift_above_horizon(p.wi), lift_above_horizon(p.wo))));
      }
    }
  }
  return out;
}

// The direction just above the horizon nearest to ω (ω itself when it is above): what a node below the
// horizon holds instead of the zero of the convention. Nearest in angle, so that interpolation across the
// horizon blends values of neighbouring directions, not of directions far along some coordinate line.
glm::vec3 lift_above_horizon(const glm::vec3& w) {
  if (w.z >= kHorizonZ) return w;
  const float r = std::sqrt(w.x * w.x + w.y * w.y);
  const float scale = std::sqrt(1.0f - kHorizonZ * kHorizonZ);
  if (r < 1e-12f) return {scale, 0.0f, kHorizonZ};
  return {w.x / r * scale, w.y / r * scale, kHorizonZ};
}

}  // namespace urushi
