// Merging a bracket into radiance with a recovered response (Debevec & Malik 1997, the paper's §4.1):
// per channel, ln E = Σ_j w(z_j)(g(z_j) − ln Δt_j) / Σ_j w(z_j). Each channel is weighted by its own code, so a
// channel that clips in the long shots (a red highlight) does not pull the other channels towards the short,
// noisy shots, and does not get averaged with its own clipped values.
//
// A channel whose codes are black or clipped in every shot has no weight at all: its value is then a bound, not
// a measurement, and the pixel is flagged (alpha 0 in the radiance, counted, and set in the mask). Bright (clipped
// even in the shortest shot): E ≥ exp(g(top) − ln Δt_shortest), written as that lower bound. Dark (black even in
// the longest shot): E ≤ exp(g(0) − ln Δt_longest), written as that upper bound. Unflagged pixels have alpha 1.
//
// Rows are shared out to the thread pool; every pixel depends only on its own codes, so the result is the same
// bits at any thread count.
#pragma once

#include <array>
#include <cstddef>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/hdr/bracket.h"
#include "core/hdr/response.h"
#include "core/image/image.h"

namespace urushi {

struct MergedRadiance {
  ImageRgbaF radiance;             // linear, relative to the response's balance; alpha 0 where flagged
  ImageRgba8 mask;                 // R, G, B = 255 where that channel is flagged (clipped or black in every shot)
  std::size_t flagged_pixels = 0;  // pixels with at least one flagged channel
  std::size_t bright_flags = 0;    // flagged channels, clipped even in the shortest shot
  std::size_t dark_flags = 0;      // flagged channels, black even in the longest shot
};

// Error if the response's levels do not match the bracket's codes.
Result<MergedRadiance> merge_bracket(const Bracket& bracket, const CameraResponse& response, ThreadPool& pool);

// Per channel, the mean merged ln E over the rectangle's unflagged pixels; NaN for a channel with none.
std::array<double, 3> mean_log_radiance(const Bracket& bracket, const CameraResponse& response, const FrameRect& rect);

}  // namespace urushi
