// Nashiji flakes generated deterministically, patch by patch (paper §5: "distribution, density and
// orientation random according to user defined distribution functions"; the explicit flakes let one "freely
// zoom in and out while the sparkling patterns change smoothly").
//
// How it works. The slab's x–y plane (metres along the surface; for meshes, (u, v) times the piece's UV
// scale) is cut into square patches of side P = coat.patch_side_m. The flakes of patch (i, j) in layer L are
// a function of (seed, L, i, j) alone, so any region can be made on its own and a zoomed view shows the same
// flakes in the same places:
//   1. the count n is Poisson with mean density × max(map) × P², by the inverse CDF of a hashed uniform
//   (means
//      above kPoissonChunkMean are summed from equal Poisson chunks, each exact, so the pmf never
//      underflows);
//   2. flake k < n gets its own hashed uniforms — hash(seed, L, i, j, k, stream) — one per quantity: its
//   position
//      is uniform in the patch, then it is kept with probability map(x, y) / max(map) (thinning a homogeneous
//      Poisson process this way gives exactly the inhomogeneous one of intensity density × map); its size is
//      log-normal, its tilt half-normal with uniform azimuth, its in-plane rotation uniform, its alloy drawn
//      by the mix's weights, its depth fraction uniform or truncated normal (coat.h says how each is defined
//      and how a flake is fitted into its layer).
// Every random number comes from the 64-bit integer hash in distribution.cpp through inverse CDFs of our own
// — no std:: distributions, whose output differs between standard libraries — so the flakes are bit-identical
// on every machine, and the order of any answer is fixed: rows of patches (j, bottom first), patches left to
// right (i), then k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/nashiji/coat.h"
#include "core/nashiji/flake.h"

namespace urushi {

// Poisson counts with larger means are drawn as sums of chunks of at most this mean (see above).
inline constexpr double kPoissonChunkMean = 64.0;

// Bytes of a flake list per million flakes (sizeof(Flake) each; the tracer's index comes on top, coat.h).
inline constexpr std::size_t kFlakeListBytesPerMillion = sizeof(Flake) * 1'000'000;

// A validated coat with its density maps loaded, ready to make flakes.
class FlakeDistribution {
 public:
  // validate(coat, area_m2, flake_budget), then the maps are loaded once.
  static Result<FlakeDistribution> create(const NashijiCoat& coat, double area_m2,
                                          std::size_t flake_budget = kDefaultFlakeBudget);

  const NashijiCoat& coat() const { return coat_; }

  // The flakes of `layer` whose centre (as stored, in float) lies in [x0, x1) × [y0, y1), slab metres, in the
  // order of the header comment. The same flake comes out identical from any rectangle that contains it.
  std::vector<Flake> flakes_in(std::size_t layer, double x0, double y0, double x1, double y1) const;
  void append_flakes_in(std::size_t layer, double x0, double y0, double x1, double y1, std::vector<Flake>& out) const;

  // All flakes of patch (i, j) of `layer` — the square [iP, (i+1)P) × [jP, (j+1)P) — in k order, and the
  // Poisson count before thinning by the map (equal to the flakes' number without a map).
  void append_patch(std::size_t layer, std::int64_t i, std::int64_t j, std::vector<Flake>& out) const;
  std::uint64_t patch_count_before_thinning(std::size_t layer, std::int64_t i, std::int64_t j) const;

 private:
  FlakeDistribution() = default;
  // Appends patch (i, j)'s flakes, keeping only those inside the rectangle when one is given.
  void generate_patch(std::size_t layer, std::int64_t i, std::int64_t j, const glm::dvec4* rectangle,
                      std::vector<Flake>& out) const;

  NashijiCoat coat_;
  std::vector<std::optional<DensityMap>> maps_;  // per layer
};

// The flakes of a whole rectangular piece [0, size.x) × [0, size.y) (a 10 cm × 6 cm box lid is {0.1, 0.06}):
// every layer, bottom first, each as flakes_in over rows of patches in turn; `bytes` is the list's memory
// (capacity × sizeof(Flake)). With a pool, the rows are made in parallel, each into its own list, and joined
// in order: the same flakes in the same order at any thread count.
struct PieceFlakes {
  std::vector<Flake> flakes;
  std::size_t bytes = 0;
};
Result<PieceFlakes> flakes_of_rectangle(const NashijiCoat& coat, glm::dvec2 size_m,
                                        std::size_t flake_budget = kDefaultFlakeBudget, ThreadPool* pool = nullptr);

// Φ⁻¹, the standard normal quantile, to full double precision for u in (0, 1) (Acklam's rational
// approximation refined by one Halley step on erfc); the generation's normals all come from it.
double standard_normal_quantile(double u);

}  // namespace urushi
