#include "kiosk/urushi/fidelity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/image/colour_difference.h"
#include "core/image/text.h"

namespace urushi::cli {
namespace {

DeltaEStats summarise(std::vector<float> values) {
  DeltaEStats s;
  s.pixels = static_cast<long>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  long over = 0;
  for (float v : values) {
    sum += v;
    over += v > kNoticeableDeltaE;
  }
  s.mean = sum / static_cast<double>(values.size());
  s.share_over = static_cast<double>(over) / static_cast<double>(values.size());
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * values.size())) - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  s.p99 = values[k];
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

struct Stop {
  float at;
  Rgba8 colour;
};
constexpr std::array<Stop, 7> kRamp = {{{0.0f, {16, 18, 48, 255}},
                                        {1.0f, {40, 70, 170, 255}},
                                        {2.0f, {30, 160, 200, 255}},
                                        {3.5f, {70, 190, 80, 255}},
                                        {5.0f, {240, 215, 40, 255}},
                                        {10.0f, {225, 50, 30, 255}},
                                        {20.0f, {255, 255, 255, 255}}}};

Rgba8 ramp(float de) {
  if (de <= kRamp.front().at) return kRamp.front().colour;
  for (std::size_t i = 1; i < kRamp.size(); ++i)
    if (de <= kRamp[i].at) {
      const float t = (de - kRamp[i - 1].at) / (kRamp[i].at - kRamp[i - 1].at);
      const Rgba8 a = kRamp[i - 1].colour, b = kRamp[i].colour;
      auto mix = [t](std::uint8_t x, std::uint8_t y) {
        return static_cast<std::uint8_t>(std::lround(x + t * (static_cast<float>(y) - static_cast<float>(x))));
      };
      return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
    }
  return kRamp.back().colour;
}

void blit(ImageRgba8& dst, const ImageRgba8& src, int x0, int y0) {
  for (int y = 0; y < src.height(); ++y)
    for (int x = 0; x < src.width(); ++x) dst.at(x0 + x, y0 + y) = src.at(x, y);
}

std::string stats_text(const char* name, const DeltaEStats& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%s mean %.2f p99 %.2f >5 %.1f%% (n %ld)", name, s.mean, s.p99, 100 * s.share_over,
                s.pixels);
  return line;
}

}  // namespace

FidelityReport measure_fidelity(const ImageRgba8& kiosk, const ImageRgba8& traced, const ImageRgbaF& surface) {
  FidelityReport report;
  const int w = kiosk.width(), h = kiosk.height();
  const std::vector<float> de = ciede2000_map(kiosk, traced);
  report.delta_e.assign(de.size(), -1.0f);
  if (de.empty() || surface.width() != w || surface.height() != h) return report;
  std::vector<float> all, metal, lacquer;
  auto hit = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && surface.at(x, y).a > 0.5f; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool inside = true;
      for (int dy = -1; dy <= 1 && inside; ++dy)
        for (int dx = -1; dx <= 1 && inside; ++dx) inside = hit(x + dx, y + dy);
      if (!inside) continue;
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      report.delta_e[i] = de[i];
      all.push_back(de[i]);
      (surface.at(x, y).r > 0.5f ? metal : lacquer).push_back(de[i]);
    }
  report.all = summarise(std::move(all));
  report.metal = summarise(std::move(metal));
  report.lacquer = summarise(std::move(lacquer));
  return report;
}

ImageRgba8 delta_e_heat_map(const FidelityReport& report, int width, int height) {
  ImageRgba8 out(width, height, Rgba8{58, 58, 58, 255});
  if (report.delta_e.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) return out;
  const auto px = out.pixels();
  for (std::size_t i = 0; i < px.size(); ++i)
    if (report.delta_e[i] >= 0.0f) px[i] = ramp(report.delta_e[i]);
  return out;
}

ImageRgba8 fidelity_picture(const ImageRgba8& kiosk, const ImageRgba8& traced, const FidelityReport& report,
                            const std::string& traced_title) {
  const int w = kiosk.width(), h = kiosk.height();
  const int scale = std::max(1, w / 640), pad = 8 * scale, title = text_height(2 * scale) + 2 * pad;
  const int bar = 14 * scale, footer = bar + text_height(scale) * 5 + 6 * pad;
  ImageRgba8 out(3 * w + 4 * pad, title + h + footer, Rgba8{24, 24, 26, 255});
  const Rgba8 ink{230, 230, 230, 255};
  const ImageRgba8 heat = delta_e_heat_map(report, w, h);
  const std::array<const ImageRgba8*, 3> panels = {&kiosk, &traced, &heat};
  const std::array<std::string, 3> titles = {"kiosk: sphere maps", traced_title, "CIEDE2000 (inside the pieces)"};
  for (int i = 0; i < 3; ++i) {
    const int x0 = pad + i * (w + pad);
    const std::string& text = titles[static_cast<std::size_t>(i)];
    const int size = text_width(text, 2 * scale) <= w ? 2 * scale : scale;  // long titles in the small font
    draw_text(out, x0, pad + (2 * scale - size) * text_height(1) / 2, text, ink, size);
    blit(out, *panels[static_cast<std::size_t>(i)], x0, title);
  }
  // The colour bar under the heat map, 0 to 20 on a square-root scale so the small values get room.
  const int bx = pad + 2 * (w + pad), by = title + h + pad;
  for (int x = 0; x < w; ++x) {
    const float t = static_cast<float>(x) / static_cast<float>(w - 1);
    fill_rect(out, bx + x, by, 1, bar, ramp(20.0f * t * t));
  }
  for (float v : {0.0f, 1.0f, 2.0f, 5.0f, 10.0f, 20.0f}) {
    const int x = bx + static_cast<int>(std::lround(std::sqrt(v / 20.0f) * static_cast<float>(w - 1)));
    fill_rect(out, x, by + bar, 1, pad / 2 + 1, ink);
    char label[16];
    std::snprintf(label, sizeof label, "%g", v);
    draw_text(out, std::min(x, bx + w - text_width(label, scale)), by + bar + pad, label, ink, scale);
  }
  int ty = by + bar + pad + text_height(scale) + pad;
  for (const std::string& line : {stats_text("metal (p > 0.5):", report.metal), stats_text("lacquer:", report.lacquer),
                                  stats_text("all:", report.all)}) {
    draw_text(out, bx, ty, line, ink, scale);
    ty += text_height(scale) + pad / 2;
  }
  return out;
}

std::string summary_line(const FidelityReport& r) {
  auto part = [](const char* name, const DeltaEStats& s) {
    char text[160];
    std::snprintf(text, sizeof text, "%s mean=%.3f p99=%.3f over5=%.2f%% n=%ld", name, s.mean, s.p99,
                  100 * s.share_over, s.pixels);
    return std::string(text);
  };
  return part("metal", r.metal) + " | " + part("lacquer", r.lacquer) + " | " + part("all", r.all);
}

}  // namespace urushi::cli
