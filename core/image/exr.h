// OpenEXR files, the HDR format for environment maps and renderer output, through the OpenEXR 3 library.
// Reading takes RGBA, RGB or luminance-only (Y) files in half or float, always to float RGBA with missing
// alpha = 1. The returned image covers the display window, which is what the picture is; pixels of the
// data window land at their place in it and uncovered pixels are transparent black. Both directions go
// through memory streams: the reader can then tell a truncated file from a corrupt one, and the writer
// can hand the finished file to write_file_atomically. (Writing to a temporary path would not be safe:
// OpenEXR writes its offset table in OutputFile's destructor and swallows any error there, so a full disk
// would yield a broken file that still got renamed into place.) OpenEXR reports errors by exception;
// none leaves this module.
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

enum class ExrPixelType { Half, Float };

// Both windows are checked against `max_pixels` before any pixel is allocated: the data window is decoded
// into a buffer of its own and the display window is the returned image (image_limits.h).
Result<ImageRgbaF> read_exr(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);

// RGBA channels of the given type, ZIP compression. Half overflows to infinity above 65504.
Status write_exr(const std::filesystem::path& path, const ImageRgbaF& image, ExrPixelType type = ExrPixelType::Half);

}  // namespace urushi
