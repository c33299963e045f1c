#include "core/makie/decompose.h"

#include <algorithm>

namespace urushi {
namespace {

// Rows per work item: big enough that the pool's hand-out is negligible, small enough to balance two cores.
constexpr int kBandRows = 32;

// Ratio given to components Eq. 4 does not use: above 1, so the clamp removes it from the min.
constexpr float kUnusedRatio = 2.0f;

}  // namespace

void decompose_makie(const ImageRgbaF& photo, const MakieBasis& basis, ImageRgbaF& out, ThreadPool& pool,
                     const std::function<void(std::size_t rows)>& rows_done) {
  if (out.width() != photo.width() || out.height() != photo.height()) out = ImageRgbaF(photo.width(), photo.height());
  const int width = photo.width(), height = photo.height();
  const std::size_t bands = static_cast<std::size_t>((height + kBandRows - 1) / kBandRows);
  // Eq. 3 and 4 folded into one matrix: ratio_l = Σ_k (A⁻¹)_lk T_k / m′_l.
  float r[3][3], offset[3];
  for (int l = 0; l < 3; ++l) {
    for (int k = 0; k < 3; ++k) r[l][k] = basis.inverse[k][l] * basis.inverse_metal_prime[l];
    offset[l] = basis.used[l] ? 0.0f : kUnusedRatio;
  }
  const glm::vec3 m = basis.metal;
  pool.parallel_for(bands, [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBandRows, y1 = std::min(height, y0 + kBandRows);
    for (int y = y0; y < y1; ++y) {
      const RgbaF* in = photo.row(y).data();
      RgbaF* o = out.row(y).data();
      for (int x = 0; x < width; ++x) {
        const float tr = in[x].r, tg = in[x].g, tb = in[x].b;
        const float a0 = r[0][0] * tr + r[0][1] * tg + r[0][2] * tb + offset[0];
        const float a1 = r[1][0] * tr + r[1][1] * tg + r[1][2] * tb + offset[1];
        const float a2 = r[2][0] * tr + r[2][1] * tg + r[2][2] * tb + offset[2];
        const float p = std::clamp(std::min(a0, std::min(a1, a2)), 0.0f, 1.0f);
        o[x].r = std::max(tr - p * m.x, 0.0f);
        o[x].g = std::max(tg - p * m.y, 0.0f);
        o[x].b = std::max(tb - p * m.z, 0.0f);
        o[x].a = p;
      }
    }
    if (rows_done) rows_done(static_cast<std::size_t>(y1 - y0));
  });
}

ImageRgbaF decompose_makie(const ImageRgbaF& photo, const MakieBasis& basis, ThreadPool& pool) {
  ImageRgbaF out;
  decompose_makie(photo, basis, out, pool);
  return out;
}

double metal_share(const ImageRgbaF& decomposition, float threshold) {
  std::size_t metal = 0;
  for (const RgbaF& t : decomposition.pixels()) metal += t.a > threshold;
  return decomposition.empty() ? 0.0 : static_cast<double>(metal) / static_cast<double>(decomposition.size());
}

}  // namespace urushi
