// A test scene for core/hdr, photographed in memory by the project's one simulated camera
// (tools/synth/camera.h: per-channel toe, gamma and shoulder, shot and read noise, clipping, quantisation;
// counter-based noise, so every shot is bit-identical at any thread count). This header only adds what the
// HDR tests need on top: a radiance image with the cases that matter to calibration and merging, and the
// conversion of shots to a Bracket's codes exactly as read_bracket makes them from PNGs (16-bit codes binned
// to their top ten bits). Header-only so that bench/bench_hdr.cpp measures the same bracket.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hdr/bracket.h"
#include "core/hdr/response.h"
#include "core/image/image.h"
#include "tools/synth/camera.h"

namespace urushi::synthetic {

using synth::CameraModel;

// The patches, as fractions of the frame [u0, u1) × [v0, v1).
inline constexpr std::array<double, 4> kBlack{0.05, 0.25, 0.05, 0.25};
inline constexpr std::array<double, 4> kGold{0.70, 0.80, 0.70, 0.85};
inline constexpr std::array<double, 4> kRed{0.40, 0.55, 0.70, 0.90};
inline constexpr std::array<double, 4> kGreyCard{0.375, 0.50, 0.08, 0.18};
inline bool region(double u, double v, const std::array<double, 4>& r) {
  return u >= r[0] && u < r[1] && v >= r[2] && v < r[3];
}
inline bool in_region(int x, int y, int width, int height, const std::array<double, 4>& r) {
  return region((x + 0.5) / width, (y + 0.5) / height, r);
}
// The pixels of a patch, for --neutral.
inline FrameRect patch_rect(const std::array<double, 4>& r, int width, int height) {
  const int x0 = static_cast<int>(std::ceil(r[0] * width - 0.5)), x1 = static_cast<int>(std::ceil(r[1] * width - 0.5));
  const int y0 = static_cast<int>(std::ceil(r[2] * height - 0.5)),
            y1 = static_cast<int>(std::ceil(r[3] * height - 0.5));
  return {x0, y0, x1 - x0, y1 - y0};
}

// Radiance is in the camera's units: CameraModel's wells fill at E·Δt ≈ 0.01 (0.011, 0.010, 0.008 for R, G,
// B), so a radiance of kUnit fills them in about one second.
inline constexpr double kUnit = 0.01;

// A lacquer-ware-like radiance image: a smooth gradient over 2^-8 … 2^7 units (x) with slowly varying colour
// (y), a deep black lacquer patch, a gold highlight clipped even in the shortest shot of `stops()`, a red
// patch whose red channel alone clips in all but the two shortest shots (the per-channel weighting case), and
// a grey card.
inline ImageRgbaF lacquer_scene(int width, int height) {
  ImageRgbaF s(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const double l = std::exp2(-8.0 + 15.0 * u);
      std::array<double, 3> e{l * (0.7 + 0.3 * v), l * (0.8 + 0.1 * std::sin(6 * v)), l * (1.0 - 0.4 * v)};
      if (region(u, v, kBlack)) e = {0.02, 0.02, 0.025};
      if (region(u, v, kGold)) e = {2000, 1500, 600};
      if (region(u, v, kRed)) e = {60.0, 0.06, 0.05};
      if (region(u, v, kGreyCard)) e = {0.5, 0.5, 0.5};
      s.at(x, y) = RgbaF{static_cast<float>(e[0] * kUnit), static_cast<float>(e[1] * kUnit),
                         static_cast<float>(e[2] * kUnit), 1.0f};
    }
  return s;
}

// Nine shots one stop apart, 1/256 s … 1 s (or `count` shots ending at `longest`).
inline std::vector<double> stops(int count = 9, double longest = 1.0) {
  return synth::bracket_exposures(longest * std::exp2(1 - count), count);
}

// One shot's codes as a Bracket holds them: 8-bit codes as they are, 16-bit ones binned to kLevels16 like
// read_bracket does with 16-bit PNGs.
inline std::vector<std::uint16_t> shot_codes(const CameraModel& camera, const ImageRgbaF& scene, double exposure,
                                             std::uint64_t seed, std::uint64_t shot, int levels) {
  std::vector<std::uint16_t> codes;
  codes.reserve(scene.size() * 3);
  if (levels == kLevels8) {
    const ImageRgba8 image = synth::shoot8(camera, scene, exposure, seed, shot);
    for (const Rgba8& p : image.pixels()) codes.insert(codes.end(), {p.r, p.g, p.b});
  } else {
    const int shift = 16 - static_cast<int>(std::log2(levels));
    const ImageRgba16 image = synth::shoot16(camera, scene, exposure, seed, shot);
    for (const Rgba16& p : image.pixels())
      codes.insert(codes.end(), {static_cast<std::uint16_t>(p.r >> shift), static_cast<std::uint16_t>(p.g >> shift),
                                 static_cast<std::uint16_t>(p.b >> shift)});
  }
  return codes;
}

inline Bracket shoot(const ImageRgbaF& scene, const CameraModel& camera, const std::vector<double>& exposures,
                     std::uint64_t seed, int levels = kLevels8) {
  Bracket b;
  b.width = scene.width();
  b.height = scene.height();
  b.levels = levels;
  b.source = "synthetic";
  for (std::size_t j = 0; j < exposures.size(); ++j) {
    b.files.push_back("synthetic shot " + std::to_string(j + 1));
    b.exposures.push_back(exposures[j]);
    b.codes.push_back(shot_codes(camera, scene, exposures[j], seed, j, levels));
  }
  return b;
}

// The camera's own g(z) at `levels` codes: ln(E·Δt) at the middle of what code z stands for. For 8-bit codes
// that is the camera's true_log_response; a binned 16-bit code z covers 16-bit codes 64z … 64z + 63, whose
// middle is half a 16-bit code below (64z + 32) / 65535, not at z / 1023. The end codes stand for ranges of
// exposure (their hat weight is zero) and take the clipping thresholds.
inline CameraResponse true_response(const CameraModel& camera, int levels = kLevels8) {
  CameraResponse truth{levels, {}};
  if (levels == kLevels8) {
    truth.g = camera.true_log_response(kLevels8);
    return truth;
  }
  const double bin = 65536.0 / levels;
  for (int c = 0; c < 3; ++c)
    for (int z = 0; z < levels; ++z) {
      const double code16 = std::clamp(z * bin + (bin - 1) / 2, bin - 0.5, 65535 - bin + 0.5);
      truth.g[c].push_back(std::log(camera.saturation_exposure[c] * camera.response[c].exposure(code16 / 65535.0)));
    }
  return truth;
}

struct ResponseError {
  double rms_stops = 0, worst_stops = 0;
};

// g against the camera's truth over codes whose hat weight is at least a tenth of the peak (below that the
// merge hardly uses them), after the best least-squares offset per channel.
inline ResponseError response_error(const CameraResponse& r, const CameraResponse& truth, int c) {
  const int lo = r.levels / 20, hi = r.levels - 1 - r.levels / 20;
  double offset = 0;
  for (int z = lo; z <= hi; ++z) offset += truth.g[c][z] - r.g[c][z];
  offset /= hi - lo + 1;
  ResponseError e;
  for (int z = lo; z <= hi; ++z) {
    const double d = (r.g[c][z] + offset - truth.g[c][z]) / std::log(2.0);
    e.rms_stops += d * d;
    e.worst_stops = std::max(e.worst_stops, std::abs(d));
  }
  e.rms_stops = std::sqrt(e.rms_stops / (hi - lo + 1));
  return e;
}

}  // namespace urushi::synthetic
