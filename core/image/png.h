// PNG files through libpng. Any PNG comes back as RGBA: palette, grey, grey+alpha and RGB are expanded,
// transparency chunks become alpha, interlaced files are de-interlaced. Gamma, sRGB and ICC chunks are
// deliberately ignored: textures are authored as sRGB, and libpng's gamma handling would silently change
// pixel values between machines and files. Files are decoded from memory, so truncation is reported as
// such instead of as a vague read error; libpng's longjmp is confined to one function holding no C++
// objects. Writers encode into memory and write the file atomically (no half-written PNG, ever).
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

// 16-bit files are reduced to 8 bits by rounding (v * 255 / 65535, nearest). A header claiming more than
// `max_pixels` is an Error before anything is decoded (image_limits.h).
Result<ImageRgba8> read_png(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);
// Full precision; 8-bit files are scaled by 257 so 255 becomes 65535.
Result<ImageRgba16> read_png16(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);

// 8-bit (or 16-bit) RGBA, fast zlib settings; an empty image is an Error.
Status write_png(const std::filesystem::path& path, const ImageRgba8& image);
Status write_png16(const std::filesystem::path& path, const ImageRgba16& image);

}  // namespace urushi
