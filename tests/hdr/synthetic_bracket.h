// A synthetic camera and scene for testing and benchmarking core/hdr: a known radiance image, a known, different
// non-linear response per channel, photon shot noise and read noise from our own generator (splitmix64 and
// Box–Muller: std::normal_distribution differs between standard libraries, and the tests state numeric bounds),
// quantisation to codes and clipping. Header-only so bench/bench_hdr.cpp builds the same bracket.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hdr/bracket.h"

namespace urushi::synthetic {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  double normal() {  // Box–Muller, one value per call
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::uint64_t state_;
};

// Per channel a shoulder s = (1 + k) X / (X + k) of the sensor exposure X = E·Δt ∈ [0, 1] (clipped above), then a
// gamma with a linear-ish toe, code/top = ((s + t)^(1/γ) − t^(1/γ)) / ((1 + t)^(1/γ) − t^(1/γ)): different per
// channel so that no single transfer curve fits all three, and with a finite slope at black, as real cameras have
// (a pure power law would spread the read noise over dozens of dark codes).
struct Camera {
  std::array<double, 3> gamma{2.2, 1.8, 2.6};
  std::array<double, 3> knee{0.5, 1.0, 0.3};
  double toe = 0.01;
  double shot_noise = 2e-4;  // variance per unit exposure (a full well of 5000 electrons)
  double read_noise = 2e-4;  // standard deviation: one or two codes at black, as in real 8-bit cameras
  int levels = kLevels8;

  double code(double exposure, int c) const {
    const double x = std::max(0.0, exposure);
    const double s = std::min(1.0, (1 + knee[c]) * x / (x + knee[c]));
    const double a = std::pow(toe, 1.0 / gamma[c]), b = std::pow(1 + toe, 1.0 / gamma[c]);
    return (std::pow(s + toe, 1.0 / gamma[c]) - a) / (b - a) * (levels - 1);
  }
  // ln X for the X whose noise-free code is exactly z: the truth for g(z).
  double true_g(int z, int c) const {
    const double a = std::pow(toe, 1.0 / gamma[c]), b = std::pow(1 + toe, 1.0 / gamma[c]);
    const double s = std::pow(static_cast<double>(z) / (levels - 1) * (b - a) + a, gamma[c]) - toe;
    return std::log(knee[c] * s / (1 + knee[c] - s));
  }
};

struct Scene {
  int width = 0, height = 0;
  std::vector<std::array<double, 3>> radiance;  // row-major, top row first
  const std::array<double, 3>& at(int x, int y) const { return radiance[static_cast<std::size_t>(y) * width + x]; }
};

// The patches, as fractions of the frame [u0, u1) × [v0, v1).
inline constexpr std::array<double, 4> kBlack{0.05, 0.25, 0.05, 0.25};
inline constexpr std::array<double, 4> kGold{0.70, 0.80, 0.70, 0.85};
inline constexpr std::array<double, 4> kRed{0.40, 0.55, 0.70, 0.90};
inline bool region(double u, double v, const std::array<double, 4>& r) {
  return u >= r[0] && u < r[1] && v >= r[2] && v < r[3];
}

// A lacquer-ware-like radiance image: a smooth gradient over 2^-8 … 2^7 (x) with slowly varying colour (y),
// a deep black lacquer patch, a gold highlight far beyond the shortest shot, and a red patch whose red channel
// alone clips in the long shots (the per-channel weighting case).
inline Scene lacquer_scene(int width, int height) {
  Scene s{width, height, std::vector<std::array<double, 3>>(static_cast<std::size_t>(width) * height)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const double l = std::exp2(-8.0 + 15.0 * u);
      std::array<double, 3> e{l * (0.7 + 0.3 * v), l * (0.8 + 0.1 * std::sin(6 * v)), l * (1.0 - 0.4 * v)};
      if (region(u, v, kBlack)) e = {0.02, 0.02, 0.025};
      if (region(u, v, kGold)) e = {2000, 1500, 600};
      if (region(u, v, kRed)) e = {60.0, 0.06, 0.05};
      s.radiance[static_cast<std::size_t>(y) * width + x] = e;
    }
  return s;
}

// Nine shots one stop apart, 1/256 s … 1 s.
inline std::vector<double> stops(int count = 9, double longest = 1.0) {
  std::vector<double> t(count);
  for (int j = 0; j < count; ++j) t[j] = longest * std::exp2(j - (count - 1));
  return t;
}

inline Bracket shoot(const Scene& scene, const Camera& camera, const std::vector<double>& exposures,
                     std::uint64_t seed) {
  Bracket b;
  b.width = scene.width;
  b.height = scene.height;
  b.levels = camera.levels;
  b.source = "synthetic";
  Random random(seed);
  for (std::size_t j = 0; j < exposures.size(); ++j) {
    b.files.push_back("synthetic shot " + std::to_string(j + 1));
    b.exposures.push_back(exposures[j]);
    std::vector<std::uint16_t> codes(b.pixels() * 3);
    for (std::size_t i = 0; i < b.pixels(); ++i)
      for (int c = 0; c < 3; ++c) {
        const double x = scene.radiance[i][c] * exposures[j];
        const double noisy = x + std::sqrt(camera.shot_noise * x + camera.read_noise * camera.read_noise) * random.normal();
        const double code = std::round(camera.code(noisy, c));
        codes[i * 3 + c] = static_cast<std::uint16_t>(std::clamp(code, 0.0, camera.levels - 1.0));
      }
    b.codes.push_back(std::move(codes));
  }
  return b;
}

}  // namespace urushi::synthetic
