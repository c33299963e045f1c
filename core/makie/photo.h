// The photos the decomposition reads (paper §4.1): the item and the colour samples, as linear radiance.
// OpenEXR files (the HDR merge's output) are linear already; 8- and 16-bit PNG and JPEG files are linearised
// by the sRGB curve or a plain power law (core/hdr/linearise.h) (the paper: "simple gamma transformation is enough"
// when nothing is too bright or too dark). Pixels that carry no trustworthy radiance get alpha 0: in an EXR the HDR
// merge marks them so; in an 8/16-bit file a channel at the top code is clipped and so is flagged, as is a transparent
// PNG pixel; non-finite or negative EXR values are flagged and set to 0 so that they cannot poison Eq. 4.
//
// Colours are taken from samples by a robust mean: per channel, the mean of the middle half of the unflagged
// values (the interquartile mean). It ignores up to a quarter of outliers at either end (dust, a platelet in
// an urushi sample, a specular glint) and, unlike the median, averages the noise of the rest down.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "core/base/result.h"
#include "core/hdr/linearise.h"
#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi {

// Too few pixels make the trimmed mean meaningless.
inline constexpr int kMinSamplePixels = 8;

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// Linear radiance, alpha 1 for good pixels and 0 for flagged ones (an EXR keeps its own alpha, 0 or not).
// `transfer` applies to PNG and JPEG only; errors name the file.
// A header over `max_pixels` is refused before decoding (core/image/image_limits.h).
Result<ImageRgbaF> read_linear_photo(const std::filesystem::path& path, const TransferCurve& transfer = {},
                                     std::int64_t max_pixels = kDefaultPixelBudget);

// The same on codes already in memory (0–65535): core/hdr's apply_transfer, with the flags above.
ImageRgbaF linearise(const ImageRgba16& codes, const TransferCurve& transfer);

// Interquartile mean per channel of the unflagged pixels in `rect` (the whole image if empty). Errors,
// prefixed with `where`: the rectangle not inside the image, fewer than kMinSamplePixels unflagged pixels.
Result<glm::vec3> robust_mean(const ImageRgbaF& image, const std::optional<PixelRect>& rect, const std::string& where);

}  // namespace urushi
