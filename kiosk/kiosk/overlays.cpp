#include "kiosk/kiosk/overlays.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "core/base/quote.h"
#include "core/image/text.h"

namespace urushi::kiosk {

void draw_error_card(ImageRgba8& frame, const std::string& message, bool over_exhibit) {
  const Rgba8 card{24, 16, 14, 255};
  const int scale = std::max(1, frame.width() / 640);
  const int margin = 24 * scale, width = frame.width() - 2 * margin;
  const int advance = text_width("MM", scale) - text_width("M", scale);  // a cell with its blank column
  const auto per_line = static_cast<std::size_t>(std::max(8, width / advance));
  auto wrapped = [&](const std::string& text) {
    std::vector<std::string> lines;
    for (std::size_t at = 0; at < text.size(); at += per_line) lines.push_back(text.substr(at, per_line));
    return lines;
  };
  const char* heading = "This exhibit cannot be shown";
  const int heading_scale = text_width(heading, 2 * scale) <= width ? 2 * scale : scale;
  // A message from a file is escaped and cut as any printed one is.
  const std::vector<std::string> lines = wrapped(printable_message(message));
  const std::vector<std::string> hint = wrapped("The kiosk reads the file again as soon as it changes.");
  const int line_height = text_height(scale) + 4 * scale;
  const int height =
      text_height(heading_scale) + 12 * scale + static_cast<int>(lines.size() + hint.size()) * line_height + 12 * scale;
  int y = margin;
  if (over_exhibit) {
    // The exhibit's last picture stays, dimmed, so that the kiosk still shows the piece it showed; the card is a
    // band across its middle.
    for (Rgba8& p : frame.pixels())
      p = Rgba8{std::uint8_t(p.r * 2 / 5), std::uint8_t(p.g * 2 / 5), std::uint8_t(p.b * 2 / 5), 255};
    y = std::max(margin / 2, (frame.height() - height) / 2);
    fill_rect(frame, 0, y - margin / 2, frame.width(), height + margin, card);
  } else {
    fill_rect(frame, 0, 0, frame.width(), frame.height(), card);
  }
  draw_text(frame, margin, y, heading, Rgba8{235, 200, 120, 255}, heading_scale);
  y += text_height(heading_scale) + 12 * scale;
  for (const std::string& line : lines) {
    draw_text(frame, margin, y, line, Rgba8{230, 230, 230, 255}, scale);
    y += line_height;
  }
  y += 12 * scale;
  for (const std::string& line : hint) {
    draw_text(frame, margin, y, line, Rgba8{160, 160, 160, 255}, scale);
    y += line_height;
  }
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
