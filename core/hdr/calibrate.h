// Response recovery after Debevec & Malik 1997 (the method the paper's §4.1 names), per colour channel.
//
// For samples i (pixels) and shots j with codes z_ij and exposure times Δt_j, the unknowns g(0 … n−1) and ln E_i
// minimise  Σ_ij [w(z_ij)(g(z_ij) − ln E_i − ln Δt_j)]² + λ² Σ_z [w(z)(g(z−1) − 2g(z) + g(z+1))]²  with g(mid) = 0,
// w the hat of response.h (zero at both ends, so clipped codes say nothing). The normal equations are built
// directly: ln E_i couples only with the ≤ shots codes sample i shows, so its block is diagonal and is eliminated
// (Schur complement), leaving one dense, symmetric positive definite n × n system in g solved by Cholesky in
// double. That costs O(n³/6) regardless of the sample count, instead of an SVD of an (N·P + n) × (N + n) matrix.
//
// Samples are not a fixed grid: lacquer ware photographs are mostly deep black, and a grid would sample little
// else. Candidates on a sparse grid are ranked by a rough radiance (their best-exposed code over its exposure
// time, as if the camera were linear: monotone, which is all stratification needs) into brightness strata; each
// stratum takes its share from its smoother half (small code spread in a 5 × 5 window of that shot: away from
// edges, where a pixel of misregistration or blur would change the code) and spreads it over the frame cell by
// cell. Everything is sorted with index tie-breaks, so the choice is deterministic.
//
// Balance: each channel's g has its own free constant. Without a grey card, g(mid) = 0 per channel (a code of mid
// in a shot of 1 s is radiance 1 in every channel). With `neutral`, after the solve red and blue are shifted so
// that the card's mean log radiance in the bracket equals green's: the card comes out R = G = B.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/hdr/bracket.h"
#include "core/hdr/response.h"

namespace urushi {

struct CalibrationOptions {
  int samples = 1000;  // pixels; the solve's cost does not grow with them, only the (cheap) system building
  double lambda = 10;  // smoothness λ, as in Debevec & Malik and OpenCV's default, for 70 samples (the
                       // smoothness term is scaled by samples/70, so λ means the same at any sample count)
  std::optional<FrameRect> neutral;  // a grey card in the frame
};

struct Calibration {
  CameraResponse response;
  std::size_t samples = 0;  // pixels chosen
};

// The pixel indices (y·width + x) of at most `count` calibration samples, as described above.
std::vector<std::size_t> select_samples(const Bracket& bracket, int count);

Result<Calibration> calibrate_response(const Bracket& bracket, const CalibrationOptions& options, ThreadPool& pool);

}  // namespace urushi
