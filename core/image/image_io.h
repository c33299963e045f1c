// One entry point for "load this picture" wherever the format is not fixed by context (user-supplied
// textures, golden images). The format is recognised by the file's first bytes, never its name alone, so a
// JPEG saved as ".png" still loads and a text file named ".png" gets a clear error. Reading as 8-bit and as
// float are separate calls because they mean different things: OpenEXR is refused as 8-bit rather than
// silently clamped, and 8-bit files read as float are only rescaled (no sRGB decoding; see colour.h).
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

enum class ImageFormat { Png, Jpeg, OpenExr };

// The format of the file by its magic bytes; an Error for unreadable files and anything else
// ("x.bin: not a PNG, JPEG or OpenEXR file").
Result<ImageFormat> detect_image_format(const std::filesystem::path& path);

// PNG or JPEG as RGBA8; OpenEXR is an Error. Both readers refuse a header over `max_pixels` (image_limits.h).
Result<ImageRgba8> read_image_rgba8(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);

// OpenEXR as stored; PNG (at full 16-bit precision) and JPEG rescaled to [0, 1] with no transfer curve.
Result<ImageRgbaF> read_image_float(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);

// By extension, case-insensitively; only ".png" is supported, anything else is an Error naming it.
Status write_image(const std::filesystem::path& path, const ImageRgba8& image);

}  // namespace urushi
