#include "core/brdf/comparison_tables.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/brdf/grid_search.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kHalfPi = 0.5f * kPi;

// Past the specular-frame table's counts: a uniform grid that must resolve a 1° lobe needs hundreds of nodes
// on an axis.
constexpr int kFoilCounts[] = {1,  2,  3,  4,  5,  6,  7,  8,   10,  12,  14,  16,  20,  24,  28,
                               32, 40, 48, 56, 64, 80, 96, 112, 128, 160, 192, 256, 320, 384, 512};

std::string dims(int a, int b, int c) {
  return std::to_string(a) + "x" + std::to_string(b) + "x" + std::to_string(c);
}

Error bad_budget(int budget) {
  return Error{"table budget " + std::to_string(budget) + " is outside [16, 10000000] entries"};
}

GridShape normal_shape(const NormalFrameLayout& l) {
  GridShape s;
  s.axes[0] = {l.n_theta_i, 0.0f, kHalfPi, 1.0f, l.centred};
  s.axes[1] = {l.n_theta_o, 0.0f, kHalfPi, 1.0f, l.centred};
  s.axes[2] = {l.n_phi, 0.0f, kPi, 1.0f};
  // θi → −θi is ωi turned by π about n: the azimuth difference becomes π − Δφ after folding; so for θo.
  s.lower = {AxisEnd::kPole, AxisEnd::kPole, AxisEnd::kMirror};
  s.upper = {AxisEnd::kClamp, AxisEnd::kClamp, AxisEnd::kMirror};
  return s;
}

DirectionPair normal_node_pair(float theta_i, float theta_o, float phi) {
  return {glm::vec3(std::sin(theta_i), 0.0f, std::cos(theta_i)),
          glm::vec3(std::sin(theta_o) * std::cos(phi), std::sin(theta_o) * std::sin(phi), std::cos(theta_o))};
}

// (θi, θo, Δφ) of a pair, Δφ folded to [0, π].
glm::vec3 normal_frame_coordinates(const DirectionPair& p) {
  const glm::vec3& wi = p.wi;
  const glm::vec3& wo = p.wo;
  const float ri = std::sqrt(wi.x * wi.x + wi.y * wi.y), ro = std::sqrt(wo.x * wo.x + wo.y * wo.y);
  const float dot = wi.x * wo.x + wi.y * wo.y, cross = std::abs(wi.x * wo.y - wi.y * wo.x);
  return {std::atan2(ri, wi.z), std::atan2(ro, wo.z), std::atan2(cross, dot)};
}

GridShape half_shape(const HalfDifferenceLayout& l) {
  GridShape s;
  s.axes[0] = {l.n_theta_h, 0.0f, kHalfPi, l.theta_h_grading};
  s.axes[1] = {l.n_theta_d, 0.0f, kHalfPi, 1.0f, l.theta_d_centred};
  s.axes[2] = {l.n_phi_d, 0.0f, kPi, 1.0f};
  // θh → −θh and θd → −θd each turn the configuration by π about n, i.e. φd → φd + π, folded π − φd.
  s.lower = {AxisEnd::kPole, AxisEnd::kPole, AxisEnd::kMirror};
  s.upper = {AxisEnd::kClamp, AxisEnd::kClamp, AxisEnd::kMirror};
  return s;
}

// A node of the half-difference grid below the horizon keeps its h and moves along θd until both directions
// are just above the horizon: z of ωi and ωo is cos θh cos θd ∓ sin θh cos φd sin θd, the lower of the two
// decides, and it falls below the horizon first as θd grows from 0 (where both are h). Measured against
// lifting each direction to its nearest above the horizon (what sample_grid does to any node left below):
// gold-metallic-paint2 at 500 entries, RMS 15 % against 29 %, so the foil gets the treatment it prefers.
DirectionPair half_node_pair(float theta_h, float theta_d, float phi_d) {
  theta_h = std::min(theta_h, std::acos(kHorizonZ));
  const float a = std::cos(theta_h), b = -std::sin(theta_h) * std::abs(std::cos(phi_d));
  if (a * std::cos(theta_d) + b * std::sin(theta_d) < kHorizonZ) {
    // z = R cos(θd − δ) with δ = atan2(b, a) ≤ 0: below kHorizonZ past δ + acos(kHorizonZ / R).
    const float r = std::sqrt(a * a + b * b);
    theta_d = std::min(theta_d, std::atan2(b, a) + std::acos(std::min(1.0f, kHorizonZ / r)));
  }
  return half_difference_directions(theta_h, theta_d, phi_d);
}

// Every split of the budget among the axes: two counts from kFoilCounts, the third what is left (at least 2).
// Above kLargeBudget only splits whose axes differ by at most kMaxRatio in node count are tried — the best
// splits at smaller budgets are all of that kind, and each candidate of 10^5 entries is a whole table to build.
constexpr int kLargeBudget = 20000;
constexpr int kMaxRatio = 16;

template <class Layout, class MakeLayout>
std::vector<Layout> splits(int budget, MakeLayout make_layout) {
  std::vector<Layout> out;
  for (int a : kFoilCounts) {
    for (int b : kFoilCounts) {
      if (static_cast<long long>(a) * b * 2 > budget) continue;
      if (budget > kLargeBudget) {
        const int c = budget / (a * b);
        if (std::max({a, b, c}) > kMaxRatio * std::min({a, b, c})) continue;
      }
      for (bool centred : {true, false}) out.push_back(make_layout(a, b, budget / (a * b), centred));
    }
  }
  return out;
}

}  // namespace

NormalFrameGrid NormalFrameGrid::build(const Brdf& source, const NormalFrameLayout& layout) {
  const GridShape shape = normal_shape(layout);
  return NormalFrameGrid(layout, TableGrid(shape, layout.options, sample_grid(shape, source, normal_node_pair)),
                         source.name());
}

Rgb NormalFrameGrid::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!(wi.z > 0.0f && wo.z > 0.0f)) return Rgb(0.0f);
  const glm::vec3 c = normal_frame_coordinates({wi, wo});
  return grid_.lookup(c.x, c.y, c.z);
}

std::string NormalFrameGrid::name() const {
  return "normal-frame grid " + dims(layout_.n_theta_i, layout_.n_theta_o, layout_.n_phi) + " of " + source_name_;
}

HalfDifferenceCoordinates half_difference_coordinates(const glm::vec3& wi, const glm::vec3& wo) {
  const glm::vec3 h = glm::normalize(wi + wo);
  const float theta_h = std::atan2(std::sqrt(h.x * h.x + h.y * h.y), h.z);
  const float phi_h = std::atan2(h.y, h.x);
  // d = Ry(−θh) Rz(−φh) ωi: ωi seen from the frame whose pole is h.
  const float cp = std::cos(phi_h), sp = std::sin(phi_h), ch = std::cos(theta_h), sh = std::sin(theta_h);
  const float x1 = wi.x * cp + wi.y * sp, y1 = -wi.x * sp + wi.y * cp;
  const float x = x1 * ch - wi.z * sh, z = x1 * sh + wi.z * ch;
  return {theta_h, std::atan2(std::sqrt(x * x + y1 * y1), z), std::abs(std::atan2(y1, x))};
}

DirectionPair half_difference_directions(float theta_h, float theta_d, float phi_d) {
  const float sd = std::sin(theta_d);
  const glm::vec3 d(sd * std::cos(phi_d), sd * std::sin(phi_d), std::cos(theta_d));
  const float ch = std::cos(theta_h), sh = std::sin(theta_h);
  const glm::vec3 wi(d.x * ch + d.z * sh, d.y, -d.x * sh + d.z * ch);  // Ry(θh) d
  const glm::vec3 h(sh, 0.0f, ch);
  return {wi, 2.0f * glm::dot(wi, h) * h - wi};
}

HalfDifferenceGrid HalfDifferenceGrid::build(const Brdf& source, const HalfDifferenceLayout& layout) {
  const GridShape shape = half_shape(layout);
  return HalfDifferenceGrid(layout, TableGrid(shape, layout.options, sample_grid(shape, source, half_node_pair)),
                            source.name());
}

Rgb HalfDifferenceGrid::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!(wi.z > 0.0f && wo.z > 0.0f)) return Rgb(0.0f);
  const HalfDifferenceCoordinates c = half_difference_coordinates(wi, wo);
  return grid_.lookup(c.theta_h, c.theta_d, c.phi_d);
}

std::string HalfDifferenceGrid::name() const {
  return "half-difference grid " + dims(layout_.n_theta_h, layout_.n_theta_d, layout_.n_phi_d) +
         (layout_.theta_h_grading == 2.0f ? " (sqrt theta_h)" : "") + " of " + source_name_;
}

Result<NormalFrameGrid> tabulate_normal_frame(const Brdf& source, int budget, TableOptions options) {
  if (budget < 16 || budget > 10000000) return bad_budget(budget);
  const auto layouts = splits<NormalFrameLayout>(budget, [&](int a, int b, int c, bool centred) {
    return NormalFrameLayout{a, b, c, centred, options};
  });
  std::vector<GridShape> shapes;
  for (const auto& l : layouts) shapes.push_back(normal_shape(l));
  const std::size_t best = GridSearch(source, options, normal_frame_coordinates, normal_node_pair).choose(shapes);
  return NormalFrameGrid::build(source, layouts[best]);
}

Result<HalfDifferenceGrid> tabulate_half_difference(const Brdf& source, int budget, float theta_h_grading,
                                                    TableOptions options) {
  if (budget < 16 || budget > 10000000) return bad_budget(budget);
  const auto layouts = splits<HalfDifferenceLayout>(budget, [&](int a, int b, int c, bool centred) {
    return HalfDifferenceLayout{a, b, c, theta_h_grading, centred, options};
  });
  std::vector<GridShape> shapes;
  for (const auto& l : layouts) shapes.push_back(half_shape(l));
  const GridSearch search(
      source, options,
      [](const DirectionPair& p) {
        const HalfDifferenceCoordinates c = half_difference_coordinates(p.wi, p.wo);
        return glm::vec3(c.theta_h, c.theta_d, c.phi_d);
      },
      half_node_pair);
  const std::size_t best = search.choose(shapes);
  return HalfDifferenceGrid::build(source, layouts[best]);
}

}  // namespace urushi
