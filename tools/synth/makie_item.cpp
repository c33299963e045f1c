#include "tools/synth/makie_item.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/base/thread_pool.h"
#include "tools/synth/random.h"

namespace urushi::synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAspect = 4.0 / 3.0;  // item width / height in item units
constexpr int kSubsamples = 4;         // per texel side

// Noise streams: one per colour (urushi 0..2, metal 3), then the sprinkles.
constexpr std::uint64_t kMetalStream = 3;
constexpr std::uint64_t kSprinkleStream = 100;

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double lattice(std::int64_t i, std::int64_t j, std::uint64_t seed, std::uint64_t stream) {
  const std::uint64_t key = random_key(
      seed, stream, mix64(static_cast<std::uint64_t>(i)) ^ static_cast<std::uint64_t>(j) * 0x9e3779b97f4a7c15ull);
  return 2.0 * uniform_open(key) - 1.0;
}

double value_noise(double u, double v, std::uint64_t seed, std::uint64_t stream) {
  const double fu = std::floor(u), fv = std::floor(v);
  const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
  const double su = smoothstep(0.0, 1.0, u - fu), sv = smoothstep(0.0, 1.0, v - fv);
  const double top = lattice(i, j, seed, stream) * (1 - su) + lattice(i + 1, j, seed, stream) * su;
  const double bottom = lattice(i, j + 1, seed, stream) * (1 - su) + lattice(i + 1, j + 1, seed, stream) * su;
  return top * (1 - sv) + bottom * sv;
}

struct Ellipse {
  double cu, cv, a, b, angle;
  bool contains(double u, double v) const {
    const double c = std::cos(angle), s = std::sin(angle);
    const double du = u - cu, dv = v - cv;
    const double x = (c * du + s * dv) / a, y = (-s * du + c * dv) / b;
    return x * x + y * y <= 1.0;
  }
};

// Green urushi leaves: away from the moon, some overlapping the mist band so gold lies on green too.
constexpr Ellipse kLeaves[] = {{0.62, 0.22, 0.075, 0.030, 0.5}, {0.74, 0.30, 0.070, 0.028, -0.4},
                               {0.16, 0.50, 0.065, 0.026, 0.9}, {0.42, 0.58, 0.080, 0.030, -0.7},
                               {1.18, 0.52, 0.075, 0.030, 0.3}, {0.95, 0.60, 0.060, 0.024, 1.2}};

int urushi_at(double u, double v) {
  for (const Ellipse& leaf : kLeaves)
    if (leaf.contains(u, v)) return 2;
  if (v > 0.72 + 0.035 * std::sin(2 * kPi * 1.6 * u + 0.6)) return 1;
  return 0;
}

double disc(double u, double v, double cu, double cv, double r) {
  return (u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r ? 1.0 : 0.0;
}

// Bokashi: a mist band whose coverage rises smoothly along u and falls off smoothly across the band.
double mist(double u, double v) {
  const double centre = 0.42 + 0.07 * std::sin(2 * kPi * 0.8 * u + 1.0);
  const double across = 1.0 - smoothstep(0.04, 0.12, std::abs(v - centre));
  return across * (0.15 + 0.55 * smoothstep(0.0, kAspect, u));
}

// Seigaiha: concentric arcs on the red band, drawn as lines of constant width.
double waves(double u, double v) {
  constexpr double kSpacing = 0.16, kWidth = 0.006;
  if (v < 0.80) return 0.0;
  const double cu = std::round(u / kSpacing) * kSpacing;
  double p = 0.0;
  for (double du : {-kSpacing, 0.0, kSpacing}) {
    const double d = std::hypot(u - (cu + du), v - 1.02);
    for (double r : {0.045, 0.075, 0.105})
      if (std::abs(d - r) < kWidth / 2) p = 0.85;
  }
  return p;
}

// Grass stems on the black ground: thin parabolic strokes (about one texel wide at 240 rows).
double stems(double u, double v) {
  constexpr double kBases[] = {0.28, 0.33, 0.52, 0.86, 1.02, 1.10};
  constexpr double kBends[] = {0.9, -0.6, 1.3, -1.1, 0.7, -0.8};
  constexpr double kHalfWidth = 0.0022;
  if (v < 0.26 || v > 0.76) return 0.0;
  for (int k = 0; k < 6; ++k) {
    const double t = 0.76 - v;
    if (t > 0.40 + 0.02 * k) continue;  // each stem has its own height
    if (std::abs(u - (kBases[k] + kBends[k] * 0.35 * t * t)) < kHalfWidth) return 0.9;
  }
  return 0.0;
}

// Fine sprinkles over the upper left: at most one particle per jittered grid cell, each a solid disc of gold.
double sprinkles(double u, double v, std::uint64_t seed) {
  constexpr double kCell = 0.012;
  const double density = 0.55 * (1.0 - smoothstep(0.25, 0.65, u)) * (1.0 - smoothstep(0.18, 0.34, v));
  if (density <= 0.0) return 0.0;
  const auto ci = static_cast<std::int64_t>(std::floor(u / kCell));
  const auto cj = static_cast<std::int64_t>(std::floor(v / kCell));
  for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i) {
      const std::uint64_t cell = mix64(static_cast<std::uint64_t>(i)) ^ static_cast<std::uint64_t>(j);
      const double pu = (static_cast<double>(i) + uniform_open(random_key(seed, kSprinkleStream, cell))) * kCell;
      const double pv = (static_cast<double>(j) + uniform_open(random_key(seed, kSprinkleStream + 1, cell))) * kCell;
      const double local = 0.55 * (1.0 - smoothstep(0.25, 0.65, pu)) * (1.0 - smoothstep(0.18, 0.34, pv));
      if (uniform_open(random_key(seed, kSprinkleStream + 2, cell)) >= local) continue;
      const double r = 0.0008 + 0.0014 * uniform_open(random_key(seed, kSprinkleStream + 3, cell));
      if (disc(u, v, pu, pv, r) > 0) return 1.0;
    }
  return 0.0;
}

// Metal coverage at a point: the layers overlap as independent coverages, p = 1 - prod(1 - p_i).
double metal_at(double u, double v, std::uint64_t seed) {
  const double solid = std::max(disc(u, v, 1.05, 0.20, 0.085), disc(u, v, 0.25, 0.87, 0.045));
  if (solid > 0) return 1.0;
  double bare = 1.0;
  for (double layer : {mist(u, v), waves(u, v), stems(u, v), sprinkles(u, v, seed)}) bare *= 1.0 - layer;
  return 1.0 - bare;
}

float varied(double colour, double variation, double noise) {
  return static_cast<float>(colour * (1.0 + variation * noise));
}

}  // namespace

double smooth_noise(double u, double v, std::uint64_t seed, std::uint64_t stream) {
  // Features some 0.15 and 0.07 item units across: slow drifts of layer thickness, no texel-scale grain.
  return 0.65 * value_noise(u * 7.0, v * 7.0, seed, stream) +
         0.35 * value_noise(u * 15.0 + 31.7, v * 15.0 + 11.3, seed, stream);
}

MakieItem draw_makie_item(const MakieDesign& design, int width, int height, unsigned threads) {
  MakieItem item{ImageRgbaF(width, height), ImageRgbaF(width, height), ImageRgbaF(width, height)};
  const std::size_t layers = std::min<std::size_t>(design.urushi.size(), 3);
  ThreadPool pool(threads);
  pool.parallel_for(static_cast<std::size_t>(height), [&](std::size_t row, unsigned) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < width; ++x) {
      double p = 0.0, q[3] = {0.0, 0.0, 0.0};
      for (int sj = 0; sj < kSubsamples; ++sj)
        for (int si = 0; si < kSubsamples; ++si) {
          const double u = (x + (si + 0.5) / kSubsamples) / width * kAspect;
          const double v = (y + (sj + 0.5) / kSubsamples) / height;
          const double metal = metal_at(u, v, design.seed);
          p += metal;
          q[std::min<std::size_t>(static_cast<std::size_t>(urushi_at(u, v)), layers - 1)] += 1.0 - metal;
        }
      constexpr double kWeight = 1.0 / (kSubsamples * kSubsamples);
      p *= kWeight;
      for (double& ql : q) ql *= kWeight;

      // Eq. 1 with the colours as they vary at this texel.
      const double u = (x + 0.5) / width * kAspect, v = (y + 0.5) / height;
      double t[3];
      const double metal_noise = smooth_noise(u, v, design.seed, kMetalStream);
      for (int c = 0; c < 3; ++c) t[c] = p * varied(design.metal.colour[c], design.variation, metal_noise);
      for (std::size_t l = 0; l < layers; ++l) {
        const double noise = smooth_noise(u, v, design.seed, l);
        for (int c = 0; c < 3; ++c) t[c] += q[l] * varied(design.urushi[l].colour[c], design.variation, noise);
      }
      item.radiance.at(x, y) = {float(t[0]), float(t[1]), float(t[2]), 1.0f};
      item.p.at(x, y) = {float(p), float(p), float(p), 1.0f};
      item.q.at(x, y) = {float(q[0]), float(q[1]), float(q[2]), 1.0f};
    }
  });
  return item;
}

ImageRgbaF draw_colour_sample(const Rgb& colour, double variation, int size, std::uint64_t seed, std::uint64_t stream) {
  ImageRgbaF sample(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      // The sample spans about 0.3 item units: a hand-sized board seen at the item's scale.
      const double u = 0.3 * (x + 0.5) / size, v = 0.3 * (y + 0.5) / size;
      const double noise = smooth_noise(u, v, seed, 1000 + stream);
      sample.at(x, y) = {varied(colour[0], variation, noise), varied(colour[1], variation, noise),
                         varied(colour[2], variation, noise), 1.0f};
    }
  return sample;
}

}  // namespace urushi::synth
