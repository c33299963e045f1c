#include "core/brdf/specular_frame_table.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <utility>

#include "core/base/fast_math.h"
#include "core/base/simd.h"
#include "core/brdf/grid_search.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kHalfPi = 0.5f * kPi;
constexpr float kGradings[] = {1.0f, 1.5f, 2.0f, 2.5f, 3.0f, 4.0f};

}  // namespace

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
  return SpecularFrameTable(layout, sample_grid(grid_shape(layout), source, specular_frame_node_pair), source.name());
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
  return "specular-frame table " + std::to_string(layout_.n_psi) + "x" + std::to_string(layout_.n_theta) + "x" +
         std::to_string(layout_.n_phi) + " of " + source_name_;
}

SpecularFrameCoordinates SpecularFrameTable::node(int i_psi, int i_theta, int i_phi) const {
  const GridShape& s = grid_.shape();
  return {s.axes[0].node(i_psi), s.axes[1].node(i_theta), s.axes[2].node(i_phi)};
}

DirectionPair SpecularFrameTable::node_directions(int i_psi, int i_theta, int i_phi) const {
  const SpecularFrameCoordinates c = node(i_psi, i_theta, i_phi);
  const DirectionPair p = specular_frame_node_pair(c.psi, c.theta, c.phi);
  return {lift_above_horizon(p.wi), lift_above_horizon(p.wo)};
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
  auto layouts_of = [&](int n_psi, int n_phi, std::span<const float> gradings, std::span<const bool> centrings) {
    std::vector<SpecularFrameLayout> out;
    const int n_theta = budget / (n_psi * n_phi);
    for (bool centred : centrings)
      for (float grading : gradings) out.push_back({n_psi, n_theta, n_phi, kHalfPi, grading, centred, options});
    return out;
  };
  auto shapes_of = [](const std::vector<SpecularFrameLayout>& layouts) {
    std::vector<GridShape> shapes;
    for (const auto& l : layouts) shapes.push_back(SpecularFrameTable::grid_shape(l));
    return shapes;
  };
  // First the split of the budget among ψ and φ (Nθ takes the rest), at two gradings and both ψ placements;
  // then every grading for the kSplits best splits: against trying everything at once, nearly the same
  // choices for a small part of the work.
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

}  // namespace urushi
