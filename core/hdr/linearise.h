// One photograph to linear radiance by a transfer curve alone — the paper's §4.1 shortcut: "if there are no too
// bright or too dark pixels on the image, then simple gamma transformation is enough". sRGB uses the exact
// IEC 61966-2-1 curve; a gamma G maps a code v ∈ [0, 1] to v^G. 16-bit PNGs keep their full precision. Alpha is
// carried through linearly. The result is relative radiance: white is 1, whatever the exposure.
#pragma once

#include <filesystem>
#include <string>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

struct TransferCurve {
  bool srgb = true;
  float gamma = 2.2f;  // used when !srgb; v^gamma
};

// "srgb" or a number in (0, 10]; the error names `where` (an option).
Result<TransferCurve> parse_transfer_curve(const std::string& where, const std::string& text);

ImageRgbaF apply_transfer(const ImageRgba8& image, const TransferCurve& transfer);
ImageRgbaF apply_transfer(const ImageRgba16& image, const TransferCurve& transfer);

// A PNG (8 or 16 bits) or JPEG photograph, linearised; OpenEXR is refused (it is linear already).
// A header over `max_pixels` is refused before decoding (core/image/image_limits.h).
Result<ImageRgbaF> read_linearised(const std::filesystem::path& path, const TransferCurve& transfer,
                                   std::int64_t max_pixels = kDefaultPixelBudget);

}  // namespace urushi
