#include "core/brdf/specular_frame_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include "core/base/atomic_file.h"
#include "core/base/fast_math.h"
#include "core/base/line_reader.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kHalfPi = 0.5f * kPi;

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
  simd::i32x4 i = __builtin_convertvector(p, simd::i32x4);  // toward zero; p ≥ −½, so the floor is one less below 0
  i += __builtin_convertvector(i, simd::f32x4) > p;        // a true comparison is −1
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
                                  static_cast<std::size_t>(t1.index[b])) * static_cast<std::size_t>(n2)];
      const int* k = flip ? flipped : t2.index;
      simd::f32x4 along{0.0f, 0.0f, 0.0f, 0.0f};
      for (int c = 0; c < count2; ++c) along += t2.weight[c] * row[k[c]];
      sum += (t0.weight[a] * t1.weight[b]) * along;
    }
  }
  return sum;
}

// The direction just above the horizon nearest to ω (ω itself when it is above): what a node below the
// horizon holds instead of the zero of the convention. Nearest in angle, so that interpolation across the
// horizon blends values of neighbouring directions, not of directions far along some coordinate line.
glm::vec3 lift(const glm::vec3& w) {
  if (w.z >= kHorizonZ) return w;
  const float r = std::sqrt(w.x * w.x + w.y * w.y);
  const float scale = std::sqrt(1.0f - kHorizonZ * kHorizonZ);
  if (r < 1e-12f) return {scale, 0.0f, kHorizonZ};
  return {w.x / r * scale, w.y / r * scale, kHorizonZ};
}

Rgb sanitize(const Rgb& f) {
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = std::isfinite(f[c]) && f[c] > 0.0f ? f[c] : 0.0f;
  return out;
}

std::string format_float(float v) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest text that reads back exactly
  return std::string(buffer, end);
}

bool parse_float(std::string_view s, float& out) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parse_int(std::string_view s, int& out) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

const char* interpolation_word(Interpolation i) {
  return i == Interpolation::kCubic ? "cubic" : "multilinear";
}
const char* values_word(ValueSpace v) {
  return v == ValueSpace::kLog ? "log" : "linear";
}

constexpr float kGradings[] = {1.0f, 1.5f, 2.0f, 2.5f, 3.0f, 4.0f};
constexpr int kMaxNodes = 4096;       // per axis, in files
constexpr int kMaxEntries = 1 << 24;  // in files: keeps a corrupt header from asking for gigabytes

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
    const simd::f32x4* block = &padded_[static_cast<std::size_t>(t.first[0]) * stride0 +
                                  static_cast<std::size_t>(t.first[1]) * stride1 + static_cast<std::size_t>(t.first[2])];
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
        const DirectionPair p =
            node_pair(shape.axes[0].node(i), shape.axes[1].node(j), shape.axes[2].node(k));
        out.push_back(sanitize(source.eval(lift(p.wi), lift(p.wo))));
      }
    }
  }
  return out;
}

struct GridSearch::Pass {
  DirectionSet set;
  ErrorReference reference;
  std::vector<glm::vec3> coordinates;
};

GridSearch::GridSearch(const Brdf& source, TableOptions options, TableCoordinates coordinates,
                       NodeDirections node_pair)
    : source_(source), options_(options), node_pair_(std::move(node_pair)) {
  auto make_pass = [&](int per_incidence) {
    auto pass = std::make_unique<Pass>();
    pass->set = training_directions(per_incidence);
    pass->reference = make_reference(source, pass->set);
    for (const DirectionPair& p : pass->set.pairs) pass->coordinates.push_back(coordinates(p));
    return pass;
  };
  coarse_ = make_pass(kCoarseTrainingPairsPerIncidence);
  full_ = make_pass(kTrainingPairsPerIncidence);
}

GridSearch::~GridSearch() = default;

double GridSearch::score(const Pass& pass, const GridShape& shape) const {
  const TableGrid grid(shape, options_, sample_grid(shape, source_, node_pair_));
  std::vector<Rgb> values;
  values.reserve(pass.coordinates.size());
  for (const glm::vec3& c : pass.coordinates) values.push_back(grid.lookup(c.x, c.y, c.z));
  return measure_error(values, pass.reference).rms;
}

std::vector<std::pair<double, std::size_t>> GridSearch::rank(std::span<const GridShape> shapes) const {
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < shapes.size(); ++i) ranked.emplace_back(score(*coarse_, shapes[i]), i);
  std::sort(ranked.begin(), ranked.end());  // by error, then by index
  return ranked;
}

std::size_t GridSearch::choose(std::span<const GridShape> shapes) const {
  auto ranked = rank(shapes);
  ranked.resize(std::min<std::size_t>(ranked.size(), kFinalists));
  for (auto& [rms, i] : ranked) rms = score(*full_, shapes[i]);
  std::sort(ranked.begin(), ranked.end());
  return ranked.front().second;
}

std::span<const int> candidate_counts() {
  static constexpr int kCounts[] = {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32};
  return kCounts;
}

SpecularFrameCoordinates specular_frame_coordinates(const glm::vec3& wi, const glm::vec3& wo) {
  const float r = std::sqrt(wi.x * wi.x + wi.y * wi.y);
  const float ux = r > 1e-12f ? wi.x / r : 1.0f, uy = r > 1e-12f ? wi.y / r : 0.0f;
  // s = mirror(ωi); t = (n − (n·s)s)/|…| = cos ψ·u + sin ψ·n, u the horizontal direction of ωi; b ⊥ both.
  const float cs = -wi.x * wo.x - wi.y * wo.y + wi.z * wo.z;
  const float ct = wi.z * (ux * wo.x + uy * wo.y) + r * wo.z;
  const float cb = std::abs(-uy * wo.x + ux * wo.y);
  // atan2_poly rather than libm's (libm's three cost as much as the rest of a lookup), the three in one vector.
  const simd::f32x4 angles =
      atan2_lanes(simd::f32x4{r, std::sqrt(ct * ct + cb * cb), cb, 0.0f}, simd::f32x4{wi.z, cs, ct, 1.0f});
  return {angles[0], angles[1], angles[2]};
}

DirectionPair specular_frame_directions(float psi, float theta, float phi) {
  const float sp = std::sin(psi), cp = std::cos(psi), st = std::sin(theta), ct = std::cos(theta);
  const glm::vec3 s(-sp, 0.0f, cp), t(cp, 0.0f, sp), b(0.0f, 1.0f, 0.0f);
  return {glm::vec3(sp, 0.0f, cp), ct * s + st * (std::cos(phi) * t + std::sin(phi) * b)};
}

GridShape SpecularFrameTable::grid_shape(const SpecularFrameLayout& l) {
  GridShape shape;
  shape.axes[0] = {l.n_psi, 0.0f, kHalfPi, 1.0f, l.psi_centred};
  shape.axes[1] = {l.n_theta, 0.0f, l.theta_max, l.theta_grading};
  shape.axes[2] = {l.n_phi, 0.0f, kPi, 1.0f};
  shape.lower = {AxisEnd::kMirror, AxisEnd::kPole, AxisEnd::kMirror};
  shape.upper = {AxisEnd::kClamp, AxisEnd::kClamp, AxisEnd::kMirror};
  return shape;
}

SpecularFrameTable::SpecularFrameTable(const SpecularFrameLayout& layout, std::vector<Rgb> entries,
                                       std::string source_name)
    : layout_(layout),
      grid_(grid_shape(layout), layout.options, std::move(entries)),
      source_name_(std::move(source_name)) {}

SpecularFrameTable SpecularFrameTable::build(const Brdf& source, const SpecularFrameLayout& layout) {
  return SpecularFrameTable(layout, sample_grid(grid_shape(layout), source, specular_frame_node_pair),
                            source.name());
}

DirectionPair specular_frame_node_pair(float psi, float theta, float phi) {
  const DirectionPair p = specular_frame_directions(psi, theta, phi);
  if (p.wo.z >= kHorizonZ) return p;
  // z of ωo as ψ varies at fixed (θ, φ): cos θ cos ψ + sin θ cos φ sin ψ = R cos(ψ − δ). The node's (θ, φ) is
  // above the horizon for ψ up to δ + acos(kHorizonZ / R); past it, the node takes the value there.
  const float a = std::cos(theta), b = std::sin(theta) * std::cos(phi);
  const float r = std::sqrt(a * a + b * b);
  if (r > kHorizonZ) {
    const float psi_star = std::atan2(b, a) + std::acos(kHorizonZ / r) - 1e-5f;
    if (psi_star >= 0.0f && psi_star < psi) return specular_frame_directions(psi_star, theta, phi);
  }
  return p;  // no incidence shows this (θ, φ) (θ > π/2 on the far side): sample_grid lifts ωo
}

Rgb SpecularFrameTable::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!(wi.z > 0.0f && wo.z > 0.0f)) return Rgb(0.0f);
  const SpecularFrameCoordinates c = specular_frame_coordinates(wi, wo);
  return grid_.lookup(c.psi, c.theta, c.phi);
}

std::string SpecularFrameTable::name() const {
  return "specular-frame table " + std::to_string(layout_.n_psi) + "x" + std::to_string(layout_.n_theta) +
         "x" + std::to_string(layout_.n_phi) + " of " + source_name_;
}

SpecularFrameCoordinates SpecularFrameTable::node(int i_psi, int i_theta, int i_phi) const {
  const GridShape& s = grid_.shape();
  return {s.axes[0].node(i_psi), s.axes[1].node(i_theta), s.axes[2].node(i_phi)};
}

DirectionPair SpecularFrameTable::node_directions(int i_psi, int i_theta, int i_phi) const {
  const SpecularFrameCoordinates c = node(i_psi, i_theta, i_phi);
  const DirectionPair p = specular_frame_node_pair(c.psi, c.theta, c.phi);
  return {lift(p.wi), lift(p.wo)};
}

Result<SpecularFrameTable> tabulate(const Brdf& source, int budget, TableOptions options) {
  if (budget < 16 || budget > 1000000)
    return Error{"table budget " + std::to_string(budget) + " is outside [16, 1000000] entries"};
  const GridSearch search(
      source, options,
      [](const DirectionPair& p) {
        const SpecularFrameCoordinates c = specular_frame_coordinates(p.wi, p.wo);
        return glm::vec3(c.psi, c.theta, c.phi);
      },
      specular_frame_node_pair);
  auto layouts_of = [&](int n_psi, int n_phi, std::span<const float> gradings,
                        std::span<const bool> centrings) {
    std::vector<SpecularFrameLayout> out;
    const int n_theta = budget / (n_psi * n_phi);
    for (bool centred : centrings)
      for (float grading : gradings)
        out.push_back({n_psi, n_theta, n_phi, kHalfPi, grading, centred, options});
    return out;
  };
  auto shapes_of = [](const std::vector<SpecularFrameLayout>& layouts) {
    std::vector<GridShape> shapes;
    for (const auto& l : layouts) shapes.push_back(SpecularFrameTable::grid_shape(l));
    return shapes;
  };
  // First the split of the budget among ψ and φ (Nθ takes the rest), at two gradings and both ψ placements;
  // then every grading for the kSplits best splits. Measured against trying everything at once: the same
  // choices to within 10 % of the error, in a fifth of the time.
  constexpr float kFirstGradings[] = {1.0f, 2.5f};
  constexpr bool kBothCentrings[] = {false, true};
  std::vector<SpecularFrameLayout> first;
  for (int n_psi : candidate_counts()) {
    for (int n_phi : candidate_counts()) {
      if (budget / (n_psi * n_phi) < 3) continue;
      for (const auto& l : layouts_of(n_psi, n_phi, kFirstGradings, kBothCentrings)) first.push_back(l);
    }
  }
  constexpr std::size_t kSplits = 6;
  std::vector<std::pair<int, int>> splits;
  for (const auto& [rms, i] : search.rank(shapes_of(first))) {
    const std::pair<int, int> split{first[i].n_psi, first[i].n_phi};
    if (std::find(splits.begin(), splits.end(), split) == splits.end()) splits.push_back(split);
    if (splits.size() == kSplits) break;
  }
  std::vector<SpecularFrameLayout> second;
  for (const auto& [n_psi, n_phi] : splits)
    for (const auto& l : layouts_of(n_psi, n_phi, kGradings, kBothCentrings)) second.push_back(l);
  return SpecularFrameTable::build(source, second[search.choose(shapes_of(second))]);
}

Status write_table(const std::filesystem::path& path, const SpecularFrameTable& table) {
  const SpecularFrameLayout& l = table.layout();
  std::string source = table.source_name();
  std::replace(source.begin(), source.end(), '\n', ' ');
  std::string text = std::string(kTableMagic) + " " + std::to_string(kTableVersion) + "\n";
  text += "source " + source + "\n";
  text += "psi " + std::to_string(l.n_psi) + (l.psi_centred ? " centred" : " ends") + "\n";
  text += "theta " + std::to_string(l.n_theta) + " " + format_float(l.theta_max) + " " +
          format_float(l.theta_grading) + "\n";
  text += "phi " + std::to_string(l.n_phi) + "\n";
  text += std::string("interpolation ") + interpolation_word(l.options.interpolation) + "\n";
  text += std::string("values ") + values_word(l.options.values) + "\n";
  text += "entries " + std::to_string(table.entries().size()) + "\n";
  for (const Rgb& e : table.entries())
    text += format_float(e.r) + " " + format_float(e.g) + " " + format_float(e.b) + "\n";
  text += "end\n";
  return write_file_atomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

bool looks_like_table(std::span<const std::byte> bytes) {
  if (bytes.size() <= kTableMagic.size()) return false;
  if (std::memcmp(bytes.data(), kTableMagic.data(), kTableMagic.size()) != 0) return false;
  const char next = static_cast<char>(bytes[kTableMagic.size()]);
  return next == ' ' || next == '\n' || next == '\r';
}

Result<SpecularFrameTable> read_table(const std::filesystem::path& path) {
  auto bytes = read_file(path);
  if (!bytes) return bytes.error();
  const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  LineReader reader(text, path.string());
  auto fail = [&](const std::string& problem) { return reader.error(problem); };
  std::string_view line;
  // A header line "key values…"; the error names the key that was expected.
  auto header = [&](const char* key, std::vector<std::string_view>& values) -> std::optional<Error> {
    if (!reader.next(line)) return fail(std::string("file ends before the '") + key + "' line");
    std::vector<std::string_view> w = split_words(line);
    if (w.empty() || w[0] != key)
      return fail(std::string("expected '") + key + " ...', got " + quote_token(line));
    values.assign(w.begin() + 1, w.end());
    return std::nullopt;
  };
  auto count = [&](const char* key, std::string_view value, int& out) -> std::optional<Error> {
    if (!parse_int(value, out) || out < 1 || out > kMaxNodes)
      return fail(std::string(key) + " count must be a whole number from 1 to " + std::to_string(kMaxNodes) +
                  ", got " + quote_token(value));
    return std::nullopt;
  };

  if (!reader.next(line)) return reader.error_on(1, "empty file, not a specular-frame table");
  {
    std::vector<std::string_view> w = split_words(line);
    if (w.empty() || w[0] != kTableMagic)
      return fail("not a specular-frame table (the first line must be '" + std::string(kTableMagic) + " " +
                  std::to_string(kTableVersion) + "')");
    int version = 0;
    if (w.size() != 2 || !parse_int(w[1], version)) return fail("bad version line " + quote_token(line));
    if (version != kTableVersion)
      return fail("table version " + std::to_string(version) + ", but this urushi reads version " +
                  std::to_string(kTableVersion));
  }
  SpecularFrameLayout layout;
  std::vector<std::string_view> v;
  if (auto e = header("source", v)) return *e;
  std::string source_name;
  for (std::string_view s : v) source_name += (source_name.empty() ? "" : " ") + std::string(s);
  if (auto e = header("psi", v)) return *e;
  if (v.size() != 2 || (v[1] != "centred" && v[1] != "ends"))
    return fail("expected 'psi COUNT centred|ends', got " + quote_token(line));
  if (auto e = count("psi", v[0], layout.n_psi)) return *e;
  layout.psi_centred = v[1] == "centred";
  if (auto e = header("theta", v)) return *e;
  if (v.size() != 3) return fail("expected 'theta COUNT THETA_MAX GRADING', got " + quote_token(line));
  if (auto e = count("theta", v[0], layout.n_theta)) return *e;
  if (!parse_float(v[1], layout.theta_max) || !(layout.theta_max > 0.0f && layout.theta_max <= kPi))
    return fail("theta_max must be in (0, pi], got " + quote_token(v[1]));
  if (!parse_float(v[2], layout.theta_grading) ||
      !(layout.theta_grading >= 0.25f && layout.theta_grading <= 16.0f))
    return fail("theta grading must be in [0.25, 16], got " + quote_token(v[2]));
  if (auto e = header("phi", v)) return *e;
  if (v.size() != 1) return fail("expected 'phi COUNT', got " + quote_token(line));
  if (auto e = count("phi", v[0], layout.n_phi)) return *e;
  if (auto e = header("interpolation", v)) return *e;
  if (v.size() == 1 && v[0] == "cubic") {
    layout.options.interpolation = Interpolation::kCubic;
  } else if (v.size() == 1 && v[0] == "multilinear") {
    layout.options.interpolation = Interpolation::kMultilinear;
  } else {
    return fail("interpolation must be 'cubic' or 'multilinear', got " + quote_token(line));
  }
  if (auto e = header("values", v)) return *e;
  if (v.size() == 1 && v[0] == "log") {
    layout.options.values = ValueSpace::kLog;
  } else if (v.size() == 1 && v[0] == "linear") {
    layout.options.values = ValueSpace::kLinear;
  } else {
    return fail("values must be 'log' or 'linear', got " + quote_token(line));
  }
  if (auto e = header("entries", v)) return *e;
  const long long grid = static_cast<long long>(layout.n_psi) * layout.n_theta * layout.n_phi;
  const std::string grid_text = std::to_string(layout.n_psi) + "x" + std::to_string(layout.n_theta) + "x" +
                                std::to_string(layout.n_phi) + " = " + std::to_string(grid);
  if (grid > kMaxEntries) return fail("grid " + grid_text + " is larger than " + std::to_string(kMaxEntries));
  int declared = 0;
  if (v.size() != 1 || !parse_int(v[0], declared))
    return fail("expected 'entries COUNT', got " + quote_token(line));
  if (declared != grid)
    return fail("entries " + std::to_string(declared) + ", but the grid has " + grid_text);

  std::vector<Rgb> entries;
  entries.reserve(static_cast<std::size_t>(grid));
  for (long long i = 0; i < grid; ++i) {
    if (!reader.next(line))
      return fail("file ends after " + std::to_string(i) + " of " + std::to_string(grid) + " entries");
    std::vector<std::string_view> w = split_words(line);
    Rgb e;
    if (w.size() != 3) return fail("expected an entry 'R G B', got " + quote_token(line));
    for (int c = 0; c < 3; ++c) {
      if (!parse_float(w[c], e[c])) {
        // from_chars reads "nan" and "inf" too; those are named as what they are, below.
        return fail("entry " + quote_token(w[c]) + " is not a number");
      }
      if (!std::isfinite(e[c])) return fail("entry " + quote_token(w[c]) + " is not finite");
      if (e[c] < 0.0f) return fail("entry " + quote_token(w[c]) + " is negative");
    }
    entries.push_back(e);
  }
  if (!reader.next(line) || split_words(line) != std::vector<std::string_view>{"end"})
    return fail("expected 'end' after " + std::to_string(grid) + " entries");
  while (reader.next(line)) {
    if (!split_words(line).empty()) return fail("unexpected text after 'end': " + quote_token(line));
  }
  return SpecularFrameTable(layout, std::move(entries), source_name);
}

}  // namespace urushi
