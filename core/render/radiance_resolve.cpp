#include "core/render/radiance_resolve.h"

#include <algorithm>

#include "core/render/shadow_pass.h"

namespace urushi {

void resolve_radiance(const Framebuffer& frame, Framebuffer& out, ThreadPool& pool) {
  if (!out.is_resolve_target_of(frame)) out = Framebuffer(frame.width(), frame.height(), frame.format());
  constexpr int kBand = 32;
  const int height = frame.height(), width = frame.width(), samples = frame.samples();
  const float weight = 1.0f / static_cast<float>(samples);
  pool.parallel_for(static_cast<std::size_t>((height + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(height, y0 + kBand);
    if (samples == 1 || frame.format() != Framebuffer::Format::kRgbaF) {
      frame.resolve_rows(y0, y1, out);
      return;
    }
    frame.resolve_rows(y0, y1, out);  // alpha and depth; r, g and b are redone where a sample is negative
    for (int y = y0; y < y1; ++y) {
      RgbaF* to = out.colourf_row(y);
      for (int x = 0; x < width; ++x) {
        bool negative = false;
        for (int s = 0; s < samples; ++s) {
          const RgbaF& c = frame.sample_plane(s).colourf_row(y)[x];
          negative |= c.r < 0.0f || c.g < 0.0f || c.b < 0.0f;
        }
        if (!negative) continue;
        float r = 0.0f, g = 0.0f, b = 0.0f;
        for (int s = 0; s < samples; ++s) {
          const RgbaF& c = frame.sample_plane(s).colourf_row(y)[x];
          r += std::max(c.r, 0.0f);
          g += std::max(c.g, 0.0f);
          b += std::max(c.b, 0.0f);
        }
        to[x].r = r * weight;
        to[x].g = g * weight;
        to[x].b = b * weight;
      }
    }
  });
}

void add_samples(const Framebuffer& src, Framebuffer& dst, ThreadPool& pool) {
  if (src.samples() == 1) return add_light_pass(src, dst, pool);
  for (int s = 0; s < std::min(src.samples(), dst.samples()); ++s)
    add_light_pass(src.sample_plane(s), dst.sample_plane(s), pool);
}

}  // namespace urushi
