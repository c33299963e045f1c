// How many pixels a decoder may allocate for one picture, decided from the file's header before any pixel
// buffer exists: a PNG's IHDR, a JPEG's start of frame, an OpenEXR's data and display windows. A header is a
// claim, not a proof: 800 bytes of JPEG can claim 16000 x 16000 pixels, and a 0.9 MB PNG of zeros inflates to
// 16384 x 14000, so the size a reader accepts is bounded by a budget and not only by kMaxImageSide.
//
// The default, 2^26 pixels (67.1 megapixels), holds the largest frames of today's full-frame and medium-format
// cameras that a curator photographs an item with (a 45 MP frame is 8192 x 5464) with room to spare, and keeps
// the worst accepted picture at 1 GiB as float RGBA (16 bytes a pixel), the widest layout a reader returns.
// Callers that need more (a 16k texture under a raised kiosk.texture_budget_mb, a stitched scan) pass a larger
// budget; the command-line tool's --max-megapixels does so for the commands that read photos.
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"

namespace urushi {

inline constexpr std::int64_t kDefaultPixelBudget = std::int64_t{1} << 26;

// Error unless width x height <= max_pixels: "<where>: 16384x14000 pixels (229.4 MP) is over the budget of
// 67.1 MP"; `what` ("display window of ") goes before the size. Sizes are assumed already checked by
// check_image_size (positive, at most kMaxImageSide).
Status check_pixel_budget(const std::string& where, long long width, long long height,
                          std::int64_t max_pixels = kDefaultPixelBudget, const std::string& what = "");

// Megapixels with one decimal, as the messages show them ("67.1"); three digits below one ("0.0276").
std::string megapixels(long long pixels);

}  // namespace urushi
