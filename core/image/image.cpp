#include "core/image/image.h"

namespace urushi {

Status check_image_size(const std::string& where, long long width, long long height) {
  if (width <= 0 || height <= 0) {
    return error_at(where, "image has no pixels (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return error_at(where, "image too large (" + std::to_string(width) + "x" + std::to_string(height) + "; at most " +
                               std::to_string(kMaxImageSide) + " pixels per side)");
  }
  return {};
}

}  // namespace urushi
