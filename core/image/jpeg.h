// JPEG files through libjpeg-turbo, decoded from memory straight into RGBA8 (alpha 255). Grey and YCbCr
// files use libjpeg-turbo's own RGBA output; CMYK/YCCK files (print workflows, some scanners) are turned into
// RGB by the naive formula, which is enough to recognise the picture, not to manage colour. libjpeg's default
// error handling would print and exit(), so errors longjmp back to us, and its warnings about corrupt or
// missing data (for which it would invent grey pixels) are treated as errors: a truncated photograph must
// fail, not show up half grey in the kiosk.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

// A start of frame claiming more than `max_pixels` is an Error before libjpeg allocates (image_limits.h).
Result<ImageRgba8> read_jpeg(const std::filesystem::path& path, std::int64_t max_pixels = kDefaultPixelBudget);

// The same decoding of a JPEG held in memory (a camera's MJPEG frame) into `out`, which is reallocated only when
// its size differs, so that a stream of frames reuses one picture (fresh pages cost more than the decoding on
// a VM). Errors start with `where`; `out` is then unspecified.
Status decode_jpeg(std::span<const std::byte> bytes, const std::string& where, ImageRgba8& out,
                   std::int64_t max_pixels = kDefaultPixelBudget);

// EXIF ExposureTime in seconds from the file's APP1 segment, if the file is a readable JPEG that has one.
// Only the markers before the image data are read, not the whole file.
std::optional<double> read_jpeg_exposure_time(const std::filesystem::path& path);

}  // namespace urushi
