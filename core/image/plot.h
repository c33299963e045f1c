// Line plots as pictures, for tools whose results a person should see rather than read: error against
// sample count, convergence, frame times. plot_lines() draws a white picture with a framed plot area, a light
// grid at the labelled ticks (fainter at unlabelled minor ones), tick labels, a title, axis labels (the y
// label turned on its side), dashed horizontal reference lines such as a goal, and a legend, in the built-in
// font of text.h.
//
// How the picture is laid out:
// - Axis ranges are the explicit x_min … y_max where given and usable (a log axis ignores limits <= 0),
//   otherwise the plottable data (and, for y, the reference lines) padded by 5% of the span on each side
//   (of the decades, on a log axis). When x is limited explicitly the automatic y range only looks at points
//   inside it. A single value gets a range around it; no data gives 0–1 (1–10 on a log axis).
// - A point is plottable when both coordinates are finite and, on a log axis, positive. Lines connect
//   consecutive plottable points in the order given and break at any point that is not, so a NaN shows as a
//   gap instead of a misleading straight segment. Lines and markers are clipped to the plot area.
// - Ticks (plot_ticks): on a linear axis at 1, 2 or 5 × 10^k steps, as many as fit; on a log axis at whole
//   decades with 2…9 as minor ticks, or at 1–2–5 or every 1…9 multiple when the range spans too few decades
//   for three labels, every n-th decade when it spans too many, and linear steps on the log scale when not
//   even two 1…9 multiples fall inside (100–120). Labels use SI suffixes from ten thousand on a linear axis
//   and from a thousand on a log one (5k, 20k, 1.5M), and plain decimals or e-notation for small numbers
//   (0.02, 2.5e-5).
// - Text scales with the picture: font pixels are 1×1 below 1350×900, 2×2 from there and 3×3 from 2250×1500
//   (the smaller of the two ratios counts); the title is one size larger.
// - The legend lists the series with a non-empty label, with their line and marker, in whichever corner of
//   the plot area hides the fewest data. Series are told apart by colour and by marker shape (circle,
//   square, diamond, triangle, cycling with the series' index).
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image/image.h"

namespace urushi {

struct PlotSeries {
  std::string label;  // empty: not in the legend
  std::vector<glm::dvec2> points;
  Rgba8 colour;
  bool markers = true;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  std::optional<double> x_min, x_max, y_min, y_max;
  std::vector<std::pair<double, std::string>> hlines;  // y value and label, e.g. a goal
};

// Colour `index` (any int, cycling) of a palette that stays distinguishable for colour-blind readers
// (Okabe & Ito's, without its yellow, which is too faint on white).
Rgba8 plot_colour(int index);

struct PlotTick {
  double value = 0;
  std::string label;  // empty for a minor tick
  bool major() const { return !label.empty(); }
};

// The ticks plot_lines() puts on an axis from `lo` to `hi` (lo < hi; both > 0 if `log`), at most
// `max_labels` of them labelled (at least 2 are allowed), in increasing order.
std::vector<PlotTick> plot_ticks(double lo, double hi, bool log, int max_labels);

// Where plot_lines() puts the plot area and how data maps onto it. The frame is drawn along columns `left`
// and `right` and rows `top` and `bottom` (pixel centres, as for draw_line); x_lo and y_lo map to the
// left and bottom, x_hi and y_hi to the right and top, linearly in the value or, on a log axis, its
// logarithm.
struct PlotFrame {
  int left = 0, top = 0, right = 0, bottom = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_x = false, log_y = false;

  // Pixel position of a data point, also outside the area; NaN coordinates if it is not plottable.
  glm::dvec2 to_pixel(glm::dvec2 point) const;
};

PlotFrame plot_frame(const PlotSpec& spec, int width = 900, int height = 600);

// The plot, width × height pixels (an empty image if either is not positive), opaque.
ImageRgba8 plot_lines(const PlotSpec& spec, int width = 900, int height = 600);

}  // namespace urushi
