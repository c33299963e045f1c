#include "core/hdr/merge.h"

#include <cmath>
#include <limits>
#include <vector>

namespace urushi {
namespace {

// g(z) − ln Δt_j and w(z) tabulated per shot, so the per-pixel loop is lookups and additions only.
struct MergeTables {
  int levels = 0;
  std::size_t shots = 0;
  std::array<std::vector<float>, 3> log_exposure;  // [channel][shot · levels + z]
  std::vector<float> weight;                       // [z]
  std::array<float, 3> bright_bound{}, dark_bound{};

  MergeTables(const Bracket& br, const CameraResponse& r) : levels(r.levels), shots(br.shots()) {
    weight.resize(levels);
    for (int z = 0; z < levels; ++z) weight[z] = static_cast<float>(hat_weight(z, levels));
    for (int c = 0; c < 3; ++c) {
      log_exposure[c].resize(shots * levels);
      for (std::size_t j = 0; j < shots; ++j)
        for (int z = 0; z < levels; ++z)
          log_exposure[c][j * levels + z] = static_cast<float>(r.g[c][z] - std::log(br.exposures[j]));
      bright_bound[c] = log_exposure[c][levels - 1];              // top code of the shortest shot
      dark_bound[c] = log_exposure[c][(shots - 1) * levels + 0];  // code 0 of the longest shot
    }
  }

  // ln E of one channel at one pixel; `flag` is 0 (measured), 1 (bright bound) or 2 (dark bound).
  float log_radiance(const Bracket& br, std::size_t pixel, int c, int& flag) const {
    float sum = 0, total = 0;
    const std::size_t at = pixel * 3 + c;
    for (std::size_t j = 0; j < shots; ++j) {
      const std::uint16_t z = br.codes[j][at];
      const float w = weight[z];
      sum += w * log_exposure[c][j * levels + z];
      total += w;
    }
    if (total > 0) {
      flag = 0;
      return sum / total;
    }
    const bool bright = br.codes[0][at] != 0;  // all codes are 0 or top; top in the shortest shot means too bright
    flag = bright ? 1 : 2;
    return bright ? bright_bound[c] : dark_bound[c];
  }
};

}  // namespace

Result<MergedRadiance> merge_bracket(const Bracket& br, const CameraResponse& response, ThreadPool& pool) {
  if (Status s = validate_bracket(br); !s) return s.error();
  if (response.levels != br.levels)
    return error_at(br.source, "the response has " + std::to_string(response.levels) + " levels but the shots have " +
                                   std::to_string(br.levels) + " codes (8-bit shots: 256, 16-bit: 1024)");
  if (Status s = validate_response(br.source, response); !s) return s.error();
  const MergeTables tables(br, response);
  MergedRadiance out;
  out.radiance = ImageRgbaF(br.width, br.height);
  out.mask = ImageRgba8(br.width, br.height, Rgba8{0, 0, 0, 255});
  std::vector<std::array<std::size_t, 3>> counts(br.height);  // per row: flagged pixels, bright, dark
  pool.parallel_for(static_cast<std::size_t>(br.height), [&](std::size_t y, unsigned) {
    auto row = out.radiance.row(static_cast<int>(y));
    auto mask = out.mask.row(static_cast<int>(y));
    std::array<std::size_t, 3> n{};
    for (int x = 0; x < br.width; ++x) {
      const std::size_t pixel = y * static_cast<std::size_t>(br.width) + x;
      float e[3];
      std::uint8_t m[3];
      bool flagged = false;
      for (int c = 0; c < 3; ++c) {
        int flag = 0;
        e[c] = std::exp(tables.log_radiance(br, pixel, c, flag));
        m[c] = flag ? 255 : 0;
        flagged |= flag != 0;
        n[1] += flag == 1;
        n[2] += flag == 2;
      }
      n[0] += flagged;
      row[x] = RgbaF{e[0], e[1], e[2], flagged ? 0.0f : 1.0f};
      mask[x] = Rgba8{m[0], m[1], m[2], 255};
    }
    counts[y] = n;
  });
  for (const auto& n : counts) {
    out.flagged_pixels += n[0];
    out.bright_flags += n[1];
    out.dark_flags += n[2];
  }
  return out;
}

std::array<double, 3> mean_log_radiance(const Bracket& br, const CameraResponse& response, const FrameRect& rect) {
  const MergeTables tables(br, response);
  std::array<double, 3> sum{}, count{};
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int flag = 0;
        const float v = tables.log_radiance(br, static_cast<std::size_t>(y) * br.width + x, c, flag);
        if (flag) continue;
        sum[c] += v;
        count[c] += 1;
      }
  std::array<double, 3> mean;
  for (int c = 0; c < 3; ++c) mean[c] = count[c] > 0 ? sum[c] / count[c] : std::numeric_limits<double>::quiet_NaN();
  return mean;
}

}  // namespace urushi
