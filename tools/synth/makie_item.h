// A synthetic makie item with known answers for the decomposition of paper section 4.2. The item is drawn
// procedurally in item coordinates (u in [0, 4/3] across, v in [0, 1] down), so every picture size shows the same
// design, and each texel is the average of 4x4 sub-samples. At a sub-sample exactly one coloured urushi lies
// under the gold (the paints are not intermixed) and the gold covers a fraction p of it, so p + q_l = 1 there
// with q_l for that urushi only; averaging keeps p + sum q_l = 1 per texel, and texels where patches or gold
// edges meet get several non-zero q_l, the boundary texels of the paper. The radiance is Eq. 1,
//     T(i,j) = p(i,j) m(i,j) + sum_l q_l(i,j) c_l(i,j),
// where each colour varies over the item by a slight smooth factor (1 + variation * noise), as the paper says
// layer thickness makes it vary; truth.json records the nominal colours.
//
// The design has three urushi (black ground, a red band, green leaves) and gold in:
//   - a bokashi mist band: smooth coverage rising from 0.15 to 0.7 along the band (the "shading off"),
//   - dense motifs: seigaiha wave arcs on the red band and thin grass stems on the black, p = 0.85-0.9,
//   - fine sprinkles: particles of 0.4-1 texel (at 320x240) scattered over the upper left,
//   - two solid-gold discs (moon and sun), p = 1: the brightest 1-2 % of the item, where the gold reflects the
//     lamp straight into the camera (m is some 18x the red urushi and 3000x the black).
// The metal must lie in the convex hull of the three urushi colours for Eq. 4; the default colours satisfy
// A^-1 m = (501, 12.2, 25.1) > 0.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace urushi::synth {

using Rgb = std::array<double, 3>;  // linear RGB radiance under the shoot's illumination

struct Finish {
  std::string name;
  Rgb colour;
};

struct MakieDesign {
  // c_1, c_2, c_3 in the order of truth_q.exr's R, G, B.
  std::vector<Finish> urushi{
      {"black", {0.0012, 0.00115, 0.0011}}, {"red", {0.20, 0.024, 0.012}}, {"green", {0.022, 0.075, 0.030}}};
  Finish metal{"gold", {3.6, 2.75, 1.45}};
  double variation = 0.02;  // relative amplitude of each colour's smooth variation over the item
  std::uint64_t seed = 1;   // sprinkle placement and colour variation
};

struct MakieItem {
  ImageRgbaF radiance;  // T, RGB, A = 1
  ImageRgbaF p;         // metal fraction in R = G = B, A = 1
  ImageRgbaF q;         // q_1, q_2, q_3 in R, G, B, A = 1
};

MakieItem draw_makie_item(const MakieDesign& design, int width, int height, unsigned threads = 0);

// A colour sample (paper 4.1: a board painted with one urushi, or sprinkled with the metal so densely that no
// gap remains): `colour` with the same kind of slight smooth variation, size x size texels. `stream` makes each
// sample's variation its own.
ImageRgbaF draw_colour_sample(const Rgb& colour, double variation, int size, std::uint64_t seed, std::uint64_t stream);

// Smooth value noise in [-1, 1] (two octaves over the item's coordinates); exposed for the tests.
double smooth_noise(double u, double v, std::uint64_t seed, std::uint64_t stream);

}  // namespace urushi::synth
