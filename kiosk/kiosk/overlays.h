// What the kiosk draws over its pictures, into the 8-bit frame, with core/image's bitmap font and shapes: the
// error card that stands in for an exhibit whose file is broken, and over an exhibit the zoom buttons, its title
// and caption (bottom left) and, when asked for, the frame-time line (top left). Sizes scale with the frame's
// height so that a 4K panel reads as a 720p one does.
#pragma once

#include <string>
#include <vector>

#include "core/exhibit/exhibit.h"
#include "core/image/image.h"
#include "core/interaction/settings.h"
#include "core/render/exhibit_renderer.h"

namespace urushi::kiosk {

// The card shown while the exhibit's file is broken: what is wrong, and that it will be read again. Over the
// exhibit's last picture (`over_exhibit`: `frame` holds it, and it stays behind the card, dimmed) when the file
// broke while the kiosk showed it; on a plain card when there was never a picture.
void draw_error_card(ImageRgba8& frame, const std::string& message, bool over_exhibit);

// The buttons, the exhibit's title and caption, and with `frame_times` the frame's time and its parts.
void draw_overlays(ImageRgba8& frame, const Exhibit& e, const std::vector<ZoomButton>& buttons, bool frame_times,
                   const RenderTimes& times, double frame_ms);

}  // namespace urushi::kiosk
