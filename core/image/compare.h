// Image comparison for golden-image tests. Rendering on different CPUs and compilers may differ by a code
// value or two (FMA contraction, vector widths), so the measure is per pixel: the largest absolute
// difference over its four channels, counted as "over" when it exceeds a tolerance. ImageDiff carries the
// numbers a test asserts on and a one-line summary for its failure message; diff_image() draws the
// difference so a person can see where and how badly two renders disagree.
#pragma once

#include <string>

#include "core/image/image.h"

namespace urushi {

struct ImageDiff {
  int width = 0, height = 0;              // size of the first image
  int other_width = 0, other_height = 0;  // size of the second; on a mismatch no pixels are compared
  int tolerance = 0;
  long pixels_over = 0;        // pixels whose largest channel difference exceeds the tolerance
  int max_channel_diff = 0;    // largest channel difference anywhere (255 on a size mismatch)
  double fraction_within = 1;  // share of pixels within tolerance (0 on a size mismatch)

  bool same_size() const { return width == other_width && height == other_height; }
  // Same size and no pixel over the tolerance.
  bool matches() const { return same_size() && pixels_over == 0; }
  // e.g. "3 of 4096 pixels differ by more than 2 (largest difference 17; 99.93% within)".
  std::string summary() const;
};

ImageDiff compare(const ImageRgba8& a, const ImageRgba8& b, int tolerance);

// Opaque picture of the difference, the size of the larger image: black where equal; grey for differences
// within the tolerance, brighter for larger ones and visible from 1; red for pixels over it, brighter the
// further over; full red where only one image has a pixel.
ImageRgba8 diff_image(const ImageRgba8& a, const ImageRgba8& b, int tolerance = 0);

}  // namespace urushi
