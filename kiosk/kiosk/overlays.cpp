#include "kiosk/kiosk/overlays.h"

#include <algorithm>
#include <cstdio>

#include "core/image/text.h"

namespace urushi::kiosk {

void draw_error_card(ImageRgba8& frame, const std::string& message) {
  fill_rect(frame, 0, 0, frame.width(), frame.height(), Rgba8{24, 16, 14, 255});
  const int scale = std::max(1, frame.width() / 640);
  const int margin = 24 * scale, width = frame.width() - 2 * margin;
  int y = margin;
  draw_text(frame, margin, y, "This exhibit cannot be shown", Rgba8{235, 200, 120, 255}, 2 * scale);
  y += text_height(2 * scale) + 12 * scale;
  // Wrap the message at the card's width.
  const int per_line = std::max(8, width / text_width("M", scale));
  for (std::size_t at = 0; at < message.size(); at += static_cast<std::size_t>(per_line)) {
    draw_text(frame, margin, y, message.substr(at, static_cast<std::size_t>(per_line)), Rgba8{230, 230, 230, 255},
              scale);
    y += text_height(scale) + 4 * scale;
  }
  y += 12 * scale;
  draw_text(frame, margin, y, "The kiosk reads the file again as soon as it changes.", Rgba8{160, 160, 160, 255},
            scale);
}

void draw_overlays(ImageRgba8& frame, const Exhibit& e, const std::vector<ZoomButton>& buttons, bool frame_times,
                   const RenderTimes& times, double frame_ms) {
  const int scale = std::max(1, frame.height() / 360), title_scale = std::max(1, frame.height() / 180);
  const Rgba8 ink{225, 220, 210, 255}, dim{150, 145, 135, 255};
  for (const ZoomButton& b : buttons) {
    const double r = b.width / 2, cx = b.x + r, cy = b.y + r;
    fill_circle(frame, cx, cy, r, Rgba8{60, 56, 50, 255});
    draw_line(frame, cx - r / 2, cy, cx + r / 2, cy, ink, 2.0 * scale);
    if (b.zoom_in) draw_line(frame, cx, cy - r / 2, cx, cy + r / 2, ink, 2.0 * scale);
  }
  int y = frame.height() - 12 * scale;
  std::vector<std::string> lines;
  for (std::size_t at = 0; at <= e.caption.size();) {
    const std::size_t end = std::min(e.caption.find('\n', at), e.caption.size());
    if (end > at) lines.push_back(e.caption.substr(at, end - at));
    at = end + 1;
  }
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    y -= text_height(scale) + 3 * scale;
    draw_text(frame, 12 * scale, y, *it, dim, scale);
  }
  if (!e.title.empty()) {
    y -= text_height(title_scale) + 6 * scale;
    draw_text(frame, 12 * scale, y, e.title, ink, title_scale);
  }
  if (frame_times) {
    char line[160];
    std::snprintf(line, sizeof line, "%.1f ms  (sphere maps %.1f, raster %.1f, tone %.1f)", frame_ms,
                  times.sphere_maps_ms, times.raster_ms, times.tone_ms);
    fill_rect(frame, 0, 0, text_width(line, scale) + 16 * scale, text_height(scale) + 12 * scale, Rgba8{0, 0, 0, 255});
    draw_text(frame, 8 * scale, 6 * scale, line, Rgba8{120, 255, 140, 255}, scale);
  }
}

}  // namespace urushi::kiosk
