#include "kiosk/common/kiosk_settings.h"

#include <algorithm>

namespace urushi {

std::vector<ZoomButton> zoom_buttons(glm::ivec2 size, const ZoomButtonLayout& layout) {
  const float side = static_cast<float>(std::max(layout.min_side, size.y / layout.frame_height_per_side));
  const float gap = side / layout.side_per_gap;
  const float x = static_cast<float>(size.x) - side - gap, y = static_cast<float>(size.y) / 2;
  return {{x, y - side - gap / 2, side, side, true}, {x, y + gap / 2, side, side, false}};
}

}  // namespace urushi
