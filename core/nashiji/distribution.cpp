#include "core/nashiji/distribution.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "core/base/hash.h"

namespace urushi {
namespace {

// Keys are mixed by hash.h's mix64, MurmurHash3's 64-bit finaliser: 64 bits because a flake is keyed by six
// integers (two of them signed 64-bit patch indices) and its uniforms want 53 bits.
// Chaining keys through the finaliser, each offset by the golden-ratio constant so that 0 keys are not fixed
// points; order matters, so (i, j) and (j, i) differ.
std::uint64_t combine(std::uint64_t h, std::uint64_t key) {
  return mix64(h ^ mix64(key + 0x9e3779b97f4a7c15ull));
}

// In (0, 1): the 52 high bits, centred in their interval, so inverse CDFs never see 0 or 1 (with 53 bits the
// top value 1 − 2^−54 would round to 1).
double open_uniform(std::uint64_t h) {
  return (static_cast<double>(h >> 12) + 0.5) * 0x1.0p-52;
}

// Φ⁻¹ of an argument computed from a uniform, which rounding may push onto 0 or 1.
double normal_quantile_of(double u) {
  return standard_normal_quantile(std::clamp(u, 0x1.0p-1022, 1 - 0x1.0p-53));
}

// One stream per quantity of a flake, so that adding a quantity later leaves the others' values alone.
enum Stream : std::uint64_t { kX, kY, kKeep, kDepth, kSize, kTilt, kAzimuth, kSpin, kAlloy };
constexpr std::uint64_t kCountKey = ~0ull;  // the patch's Poisson chunks, apart from every flake index k

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

// Inverse CDF of the Poisson distribution by sequential search (Devroye 1986, §X.3.3), for means ≤
// kPoissonChunkMean where e^−μ is far from underflow. The loop stops if the sum stalls below u in rounding.
std::uint64_t poisson_quantile(double mean, double u) {
  double p = std::exp(-mean), cdf = p;
  std::uint64_t k = 0;
  while (u > cdf && p > 0) {
    ++k;
    p *= mean / static_cast<double>(k);
    cdf += p;
  }
  return k;
}

// (ψ − φ) enters the fit only through |cos| and |sin|: the half-height of the tilted bounding box (coat.h).
double box_half_height(double a, double b, double c, double tilt, double relative_spin) {
  return std::sin(tilt) * (a * std::abs(std::cos(relative_spin)) + b * std::abs(std::sin(relative_spin))) +
         c * std::cos(tilt);
}

Alloy pick_alloy(const AlloyMix& mix, double u) {
  const double x = u * (mix.gold + mix.silver + mix.electrum);
  // u·sum may round up to the sum itself: the last metal with a weight takes that case.
  if (x < mix.gold || (mix.silver == 0 && mix.electrum == 0)) return Alloy::kGold;
  if (x < mix.gold + mix.silver || mix.electrum == 0) return Alloy::kSilver;
  return Alloy::kElectrum;
}

}  // namespace

double standard_normal_quantile(double u) {
  assert(u > 0 && u < 1);
  // Acklam's coefficients: relative error below 1.15e-9 before the refinement step.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (u < kLow || u > 1 - kLow) {
    const double q = std::sqrt(-2 * std::log(u < kLow ? u : 1 - u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (u > 1 - kLow) x = -x;
  } else {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  // Halley's step on Φ(x) − u (cubic convergence: 1e-9 → below double rounding).
  const double e = normal_cdf(x) - u;
  const double step = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - step / (1 + x * step / 2);
}

Result<FlakeDistribution> FlakeDistribution::create(const NashijiCoat& coat, double area_m2, std::size_t flake_budget) {
  if (Status valid = validate(coat, area_m2, flake_budget); !valid) return valid.error();
  FlakeDistribution distribution;
  distribution.coat_ = coat;
  for (std::size_t i = 0; i < coat.layers.size(); ++i) {
    std::optional<DensityMap>& map = distribution.maps_.emplace_back();
    if (!coat.layers[i].density_map) continue;
    Result<DensityMap> loaded =
        load_density_map(*coat.layers[i].density_map, "nashiji layers[" + std::to_string(i) + "].density_map");
    if (!loaded) return loaded.error();  // the file changed since validate read it
    map = std::move(loaded).value();
  }
  return distribution;
}

std::uint64_t FlakeDistribution::patch_count_before_thinning(std::size_t layer, std::int64_t i, std::int64_t j) const {
  assert(layer < coat_.layers.size());
  const NashijiLayer& l = coat_.layers[layer];
  const double side = coat_.patch_side_m;
  const double mean = l.density_per_m2 * (maps_[layer] ? maps_[layer]->max() : 1.0) * side * side;
  if (mean <= 0) return 0;
  const std::uint64_t patch = combine(
      combine(combine(combine(coat_.seed, layer), static_cast<std::uint64_t>(i)), static_cast<std::uint64_t>(j)),
      kCountKey);
  // A sum of independent Poisson variables is Poisson with the summed mean, so equal chunks keep it exact.
  const auto chunks = static_cast<std::uint64_t>(std::ceil(mean / kPoissonChunkMean));
  const double chunk_mean = mean / static_cast<double>(chunks);
  std::uint64_t count = 0;
  for (std::uint64_t c = 0; c < chunks; ++c) count += poisson_quantile(chunk_mean, open_uniform(combine(patch, c)));
  return count;
}

void FlakeDistribution::generate_patch(std::size_t layer, std::int64_t i, std::int64_t j, const glm::dvec4* rectangle,
                                       std::vector<Flake>& out) const {
  const NashijiLayer& l = coat_.layers[layer];
  const std::optional<DensityMap>& map = maps_[layer];
  const double side = coat_.patch_side_m;
  const double thickness = l.thickness_m, bottom = layer_bottom_m(coat_, layer);
  const std::uint64_t n = patch_count_before_thinning(layer, i, j);
  const std::uint64_t patch =
      combine(combine(combine(coat_.seed, layer), static_cast<std::uint64_t>(i)), static_cast<std::uint64_t>(j));
  // The half-normal tilt truncated at 90°: θ = σ Φ⁻¹(½ + ½ u F(90°)), F(θ) = erf(θ / (σ√2)) its CDF.
  const double sigma_tilt = l.tilt.sigma_rad;
  const double tilt_cdf_90 = sigma_tilt > 0 ? std::erf(std::numbers::pi / 2 / (sigma_tilt * std::numbers::sqrt2)) : 0;
  // The truncated normal depth: f = μ + s Φ⁻¹(Φ(α) + u (Φ(β) − Φ(α))), α = −μ/s, β = (1 − μ)/s; μ ∈ [0, 1]
  // keeps α ≤ 0 ≤ β, where Φ is accurate at both ends.
  const DepthDistribution& depth = l.depth;
  const bool normal_depth = depth.model == DepthModel::kTruncatedNormal;
  const double depth_lo = normal_depth ? normal_cdf(-depth.mean / depth.spread) : 0;
  const double depth_hi = normal_depth ? normal_cdf((1 - depth.mean) / depth.spread) : 1;

  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint64_t key = combine(patch, k);
    auto uniform = [key](Stream s) { return open_uniform(combine(key, s)); };
    const double x = (static_cast<double>(i) + uniform(kX)) * side;
    const double y = (static_cast<double>(j) + uniform(kY)) * side;
    if (map && uniform(kKeep) * map->max() >= map->at(x, y)) continue;
    const glm::vec2 centre_xy(static_cast<float>(x), static_cast<float>(y));
    if (rectangle && !(centre_xy.x >= rectangle->x && centre_xy.x < rectangle->z && centre_xy.y >= rectangle->y &&
                       centre_xy.y < rectangle->w))
      continue;

    double a = l.size.median_half_width_m * std::exp(l.size.sigma_ln * standard_normal_quantile(uniform(kSize)));
    double tilt = sigma_tilt > 0 ? sigma_tilt * normal_quantile_of(0.5 + 0.5 * uniform(kTilt) * tilt_cdf_90) : 0;
    const double azimuth = 2 * std::numbers::pi * uniform(kAzimuth);
    const double spin = 2 * std::numbers::pi * uniform(kSpin);

    // Fitting into the layer (coat.h): shrink a flake thicker than the layer, then lay a too-steep one
    // flatter, to the angle where w sin θ + c cos θ = H, i.e. θ = asin(H / √(w² + c²)) − atan2(c, w).
    const double half_layer = thickness / 2;
    if (l.size.thickness_ratio * a > half_layer) a = half_layer / l.size.thickness_ratio;
    const double b = l.size.aspect * a, c = l.size.thickness_ratio * a;
    double half_height = box_half_height(a, b, c, tilt, spin - azimuth);
    if (half_height > half_layer) {
      const double w = a * std::abs(std::cos(spin - azimuth)) + b * std::abs(std::sin(spin - azimuth));
      tilt = std::max(0.0, std::asin(std::min(1.0, half_layer / std::hypot(w, c))) - std::atan2(c, w));
      half_height = std::min(half_layer, box_half_height(a, b, c, tilt, spin - azimuth));
    }

    double f = uniform(kDepth);
    if (normal_depth)
      f = std::clamp(depth.mean + depth.spread * normal_quantile_of(depth_lo + f * (depth_hi - depth_lo)), 0.0, 1.0);
    const double z = bottom + half_height + f * (thickness - 2 * half_height);

    // Tilt about the horizontal axis perpendicular to the azimuth takes the flake's normal to (sin θ cos φ,
    // sin θ sin φ, cos θ); the spin about its own normal comes first.
    const glm::dquat turn = glm::angleAxis(tilt, glm::dvec3(-std::sin(azimuth), std::cos(azimuth), 0.0)) *
                            glm::angleAxis(spin, glm::dvec3(0.0, 0.0, 1.0));
    Flake& flake = out.emplace_back();
    flake.centre = glm::vec3(centre_xy, static_cast<float>(z));
    flake.orientation = glm::quat(turn);
    flake.half_axes = glm::vec3(glm::dvec3(a, b, c));
    flake.alloy = pick_alloy(l.alloy, uniform(kAlloy));
    flake.layer = static_cast<std::uint8_t>(layer);
  }
}

void FlakeDistribution::append_patch(std::size_t layer, std::int64_t i, std::int64_t j, std::vector<Flake>& out) const {
  assert(layer < coat_.layers.size());
  generate_patch(layer, i, j, nullptr, out);
}

void FlakeDistribution::append_flakes_in(std::size_t layer, double x0, double y0, double x1, double y1,
                                         std::vector<Flake>& out) const {
  assert(layer < coat_.layers.size());
  if (!(x1 > x0 && y1 > y0)) return;
  // Membership is decided on the float centre, which may round across a patch border: widen the patch range
  // by a few float ulps of the coordinates so a flake is found from any rectangle that contains it.
  const double slack = 4 * 0x1.0p-24 * std::max({std::abs(x0), std::abs(x1), std::abs(y0), std::abs(y1), 1e-3});
  const double side = coat_.patch_side_m;
  const auto first_i = static_cast<std::int64_t>(std::floor((x0 - slack) / side));
  const auto last_i = static_cast<std::int64_t>(std::floor((x1 + slack) / side));
  const auto first_j = static_cast<std::int64_t>(std::floor((y0 - slack) / side));
  const auto last_j = static_cast<std::int64_t>(std::floor((y1 + slack) / side));
  const glm::dvec4 rectangle(x0, y0, x1, y1);
  for (std::int64_t j = first_j; j <= last_j; ++j)
    for (std::int64_t i = first_i; i <= last_i; ++i) generate_patch(layer, i, j, &rectangle, out);
}

std::vector<Flake> FlakeDistribution::flakes_in(std::size_t layer, double x0, double y0, double x1, double y1) const {
  std::vector<Flake> flakes;
  append_flakes_in(layer, x0, y0, x1, y1, flakes);
  return flakes;
}

Result<PieceFlakes> flakes_of_rectangle(const NashijiCoat& coat, glm::dvec2 size_m, std::size_t flake_budget,
                                        ThreadPool* pool) {
  if (!(size_m.x > 0 && size_m.y > 0 && std::isfinite(size_m.x * size_m.y)))
    return error_at("nashiji piece size", "must be > 0 in both directions");
  Result<FlakeDistribution> distribution = FlakeDistribution::create(coat, size_m.x * size_m.y, flake_budget);
  if (!distribution) return distribution.error();
  // Rows [rP, (r+1)P) ∩ [0, size.y) partition the piece, so each flake falls in exactly one row's answer.
  const double side = coat.patch_side_m;
  const auto rows = static_cast<std::size_t>(std::ceil(size_m.y / side));
  std::vector<std::vector<Flake>> parts(coat.layers.size() * rows);
  auto make_part = [&](std::size_t item, unsigned) {
    const std::size_t layer = item / rows, row = item % rows;
    const double y0 = static_cast<double>(row) * side, y1 = std::min(size_m.y, static_cast<double>(row + 1) * side);
    distribution->append_flakes_in(layer, 0, y0, size_m.x, y1, parts[item]);
  };
  if (pool) {
    pool->parallel_for(parts.size(), make_part);
  } else {
    for (std::size_t item = 0; item < parts.size(); ++item) make_part(item, 0);
  }
  std::size_t total = 0;
  for (const std::vector<Flake>& part : parts) total += part.size();
  PieceFlakes piece;
  piece.flakes.reserve(total);
  for (const std::vector<Flake>& part : parts) piece.flakes.insert(piece.flakes.end(), part.begin(), part.end());
  piece.bytes = piece.flakes.capacity() * sizeof(Flake);
  return piece;
}

}  // namespace urushi
