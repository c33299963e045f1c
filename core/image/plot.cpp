#include "core/image/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string_view>

#include "core/image/text.h"

namespace urushi {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr Rgba8 kBackground{255, 255, 255, 255};
constexpr Rgba8 kTitleInk{25, 25, 25, 255};
constexpr Rgba8 kLabelInk{55, 55, 55, 255};
constexpr Rgba8 kFrameInk{110, 110, 110, 255};
constexpr Rgba8 kGrid{224, 224, 224, 255};
constexpr Rgba8 kMinorGrid{242, 242, 242, 255};
constexpr Rgba8 kReferenceInk{80, 80, 80, 255};
constexpr Rgba8 kReferenceLabelBacking{255, 255, 255, 210};
constexpr Rgba8 kLegendFill{255, 255, 255, 232};
constexpr Rgba8 kLegendBorder{200, 200, 200, 255};

// Lengths in font pixels; multiplied by the text scale so a bigger picture is the same plot, larger.
constexpr int kPad = 12;        // picture edge to the outermost text
constexpr int kTickLength = 5;  // major tick marks point out of the frame; minor ones are shorter
constexpr int kMinorTickLength = 3;
constexpr int kTickLabelGap = 4;      // tick mark to its label
constexpr int kAxisLabelGap = 9;      // tick labels to the axis label, and title to the plot area
constexpr int kXLabelSpacing = 70;    // at least this from one x tick label to the next ...
constexpr int kXLabelClearance = 22;  // ... and at least this much blank between them
constexpr int kYLabelSpacing = 36;
constexpr double kSeriesWidth = 2.0;
constexpr double kMarkerRadius = 3.5;
constexpr int kDash = 7, kDashGap = 5;  // reference lines
constexpr int kLegendPad = 7, kLegendRow = 14, kLegendSample = 26, kLegendInset = 8;

// Okabe, M. and Ito, K. (2008), "Color Universal Design": blue, vermillion, bluish green, reddish purple,
// orange, sky blue, black.
constexpr std::array<Rgba8, 7> kPalette = {{{0, 114, 178, 255},
                                            {213, 94, 0, 255},
                                            {0, 158, 115, 255},
                                            {204, 121, 167, 255},
                                            {230, 159, 0, 255},
                                            {86, 180, 233, 255},
                                            {0, 0, 0, 255}}};

bool plottable(double value, bool log) {
  return std::isfinite(value) && (!log || value > 0);
}
double to_axis(double value, bool log) {
  return log ? std::log10(value) : value;
}
double from_axis(double t, bool log) {
  return log ? std::pow(10.0, t) : t;
}

double axis_position(double value, bool log, double lo, double hi, double pixel_lo, double pixel_hi) {
  if (!plottable(value, log)) return kNaN;
  const double t = to_axis(value, log), t_lo = to_axis(lo, log), t_hi = to_axis(hi, log);
  return pixel_lo + (t - t_lo) / (t_hi - t_lo) * (pixel_hi - pixel_lo);
}

// ---- Tick labels ----

std::string printed(const char* format, auto... values) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, values...);
  return buffer;
}

// Decimals that show every multiple of `step` (a 1, 2 or 5 × 10^k) exactly.
int decimals_for(double step) {
  return std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

// A multiple of `step` on an axis whose largest label has magnitude `largest`. One axis shares one style, so
// labels line up as 0, 5k, 10k rather than 0, 5000, 10k.
std::string linear_label(double value, double step, double largest) {
  if (std::abs(value) < step * 1e-6) value = 0;
  const bool si = largest >= 1e4 && largest < 1e15;
  const bool exponential = largest < 1e-3 || largest >= 1e15;
  if ((si || exponential) && value == 0) return "0";
  if (si) {
    const int group = std::clamp(static_cast<int>(std::floor(std::log10(largest) / 3)), 1, 4);
    const double unit = std::pow(1000.0, group);
    return printed("%.*f%c", decimals_for(step / unit), value / unit, "kMGT"[group - 1]);
  }
  if (exponential) {
    const int exponent = static_cast<int>(std::floor(std::log10(largest)));
    const double unit = std::pow(10.0, exponent);
    return printed("%.*fe%d", decimals_for(step / unit), value / unit, exponent);
  }
  // Zero too gets the axis' decimals, so that 0.0, 0.5, 1.0 line up.
  return printed("%.*f", decimals_for(step), value);
}

// mantissa × 10^exponent, mantissa 1…9: 20, 5k, 0.002, 3e-5.
std::string power_label(int mantissa, int exponent) {
  if (exponent >= 0 && exponent <= 14) {
    const int group = exponent / 3;
    long long shown = mantissa;
    for (int i = 0; i < exponent - 3 * group; ++i) shown *= 10;
    return group == 0 ? std::to_string(shown) : std::to_string(shown) + "kMGT"[group - 1];
  }
  if (exponent >= -3 && exponent < 0) return "0." + std::string(-exponent - 1, '0') + std::to_string(mantissa);
  return std::to_string(mantissa) + "e" + std::to_string(exponent);
}

std::vector<PlotTick> linear_ticks(double lo, double hi, int max_labels) {
  const double span = hi - lo;
  const double base = std::pow(10.0, std::floor(std::log10(span / max_labels)));
  // Tick values are whole multiples of the step; the slack keeps limits such as exactly 1.0 on the axis.
  constexpr double kSlack = 1e-9;
  double step = base;
  for (double factor : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    step = base * factor;
    const double count = std::floor(hi / step + kSlack) - std::ceil(lo / step - kSlack) + 1;
    if (count <= max_labels) break;
  }
  const double first = std::ceil(lo / step - kSlack), last = std::floor(hi / step + kSlack);
  const double largest = std::max(std::abs(first), std::abs(last)) * step;
  std::vector<PlotTick> ticks;
  // Counted in integers: near 1e16 adding one to a double can leave it unchanged.
  const long long count = static_cast<long long>(std::min(last - first, 1000.0));
  for (long long i = 0; i <= count; ++i) {
    const double value = (first + static_cast<double>(i)) * step;
    ticks.push_back({value, linear_label(value, step, largest)});
  }
  return ticks;
}

std::vector<PlotTick> log_ticks(double lo, double hi, int max_labels) {
  const int first_decade = static_cast<int>(std::floor(std::log10(lo)));
  const int last_decade = static_cast<int>(std::ceil(std::log10(hi)));
  struct Multiple {
    int mantissa, exponent;
    double value;
  };
  std::vector<Multiple> multiples;  // every 1…9 × 10^k inside the range, increasing
  for (int k = first_decade; k <= last_decade; ++k) {
    for (int m = 1; m <= 9; ++m) {
      const double value = m * std::pow(10.0, k);
      if (value >= lo * (1 - 1e-9) && value <= hi * (1 + 1e-9)) multiples.push_back({m, k, value});
    }
  }
  auto count = [&](auto&& labelled) { return std::count_if(multiples.begin(), multiples.end(), labelled); };
  auto ticks_where = [&](auto&& labelled, auto&& minor) {
    std::vector<PlotTick> ticks;
    for (const Multiple& m : multiples) {
      if (labelled(m)) {
        ticks.push_back({m.value, power_label(m.mantissa, m.exponent)});
      } else if (minor(m)) {
        ticks.push_back({m.value, ""});
      }
    }
    return ticks;
  };
  auto decade = [](const Multiple& m) { return m.mantissa == 1; };
  auto one_two_five = [](const Multiple& m) { return m.mantissa == 1 || m.mantissa == 2 || m.mantissa == 5; };
  auto any = [](const Multiple&) { return true; };
  auto none = [](const Multiple&) { return false; };

  const long decades = count(decade);
  if (decades > max_labels) {
    // Every n-th decade, on multiples of n so that thousands line up: 1, 1k, 1M rather than 10, 10k, 10M.
    int every = static_cast<int>((decades + max_labels - 1) / max_labels);
    auto nth = [&](const Multiple& m) { return decade(m) && m.exponent % every == 0; };
    while (count(nth) > max_labels) ++every;
    return ticks_where(nth, decade);
  }
  // The sparsest labelling with three labels; else the densest with two; else linear steps.
  if (decades >= 3) return ticks_where(decade, any);
  const long one_two_fives = count(one_two_five), all = static_cast<long>(multiples.size());
  if (one_two_fives >= 3 && one_two_fives <= max_labels) return ticks_where(one_two_five, any);
  if (all >= 3 && all <= max_labels) return ticks_where(any, none);
  if (all >= 2 && all <= max_labels) return ticks_where(any, none);
  if (one_two_fives >= 2 && one_two_fives <= max_labels) return ticks_where(one_two_five, any);
  if (decades >= 2) return ticks_where(decade, any);
  return linear_ticks(lo, hi, max_labels);
}

// ---- Ranges ----

struct Range {
  double lo, hi;  // in axis units: the value, or its log10
};

// Half the width of a range made around a single value, in axis units.
double degenerate_half_span(double t, bool log) {
  if (log) return 0.5;
  return t != 0 ? std::abs(t) * 0.1 : 1.0;
}

Range choose_range(std::span<const double> values, std::optional<double> min, std::optional<double> max, bool log) {
  std::optional<double> lo, hi;
  if (min && plottable(*min, log)) lo = to_axis(*min, log);
  if (max && plottable(*max, log)) hi = to_axis(*max, log);
  if (lo && hi && *lo > *hi) std::swap(lo, hi);
  if (lo && hi && *lo < *hi) return {*lo, *hi};

  Range range{0, 1};
  if (!values.empty()) {
    const auto [smallest, largest] = std::minmax_element(values.begin(), values.end());
    range = {*smallest, *largest};
    const double span = range.hi - range.lo;
    const double pad = span > 0 ? span * 0.05 : degenerate_half_span(range.lo, log);
    range.lo -= pad;
    range.hi += pad;
  }
  if (lo) range.lo = *lo;
  if (hi) range.hi = *hi;
  if (!(range.lo < range.hi)) {
    // An explicit limit on the far side of all the data, or both limits equal.
    const double anchor = lo ? *lo : *hi;
    const double half = degenerate_half_span(anchor, log);
    if (lo && hi) {
      range = {anchor - half, anchor + half};
    } else if (lo) {
      range = {anchor, anchor + 2 * half};
    } else {
      range = {anchor - 2 * half, anchor};
    }
  }
  return range;
}

// ---- Layout ----

struct Layout {
  PlotFrame frame;
  std::vector<PlotTick> x_ticks, y_ticks;
  int scale = 1, title_scale = 2;
};

int widest_label(const std::vector<PlotTick>& ticks, int scale) {
  int widest = 0;
  for (const PlotTick& tick : ticks) widest = std::max(widest, text_width(tick.label, scale));
  return widest;
}

int label_count(const std::vector<PlotTick>& ticks) {
  return static_cast<int>(std::count_if(ticks.begin(), ticks.end(), [](const PlotTick& t) { return t.major(); }));
}

Layout make_layout(const PlotSpec& spec, int width, int height) {
  Layout layout;
  const int s = std::max(1, static_cast<int>(std::lround(std::min(width / 900.0, height / 600.0))));
  layout.scale = s;
  layout.title_scale = width >= 400 && height >= 250 ? s + 1 : s;

  PlotFrame& frame = layout.frame;
  frame.log_x = spec.log_x;
  frame.log_y = spec.log_y;
  std::vector<double> xs;
  for (const PlotSeries& series : spec.series) {
    for (glm::dvec2 p : series.points) {
      if (plottable(p.x, spec.log_x) && plottable(p.y, spec.log_y)) xs.push_back(to_axis(p.x, spec.log_x));
    }
  }
  const Range x_range = choose_range(xs, spec.x_min, spec.x_max, spec.log_x);
  const bool x_limited =
      (spec.x_min && plottable(*spec.x_min, spec.log_x)) || (spec.x_max && plottable(*spec.x_max, spec.log_x));
  std::vector<double> ys;
  for (const PlotSeries& series : spec.series) {
    for (glm::dvec2 p : series.points) {
      if (!plottable(p.x, spec.log_x) || !plottable(p.y, spec.log_y)) continue;
      const double tx = to_axis(p.x, spec.log_x);
      if (x_limited && (tx < x_range.lo || tx > x_range.hi)) continue;
      ys.push_back(to_axis(p.y, spec.log_y));
    }
  }
  for (const auto& [value, label] : spec.hlines) {
    if (plottable(value, spec.log_y)) ys.push_back(to_axis(value, spec.log_y));
  }
  const Range y_range = choose_range(ys, spec.y_min, spec.y_max, spec.log_y);
  frame.x_lo = from_axis(x_range.lo, spec.log_x);
  frame.x_hi = from_axis(x_range.hi, spec.log_x);
  frame.y_lo = from_axis(y_range.lo, spec.log_y);
  frame.y_hi = from_axis(y_range.hi, spec.log_y);

  const int pad = kPad * s, tick = kTickLength * s, tick_gap = kTickLabelGap * s;
  const int cap = kGlyphCapHeight * s;
  // Half a label above the frame so the top y label is not cut, and a title above that.
  const int top = pad + (spec.title.empty() ? 0 : text_height(layout.title_scale) + kAxisLabelGap * s) + cap;
  const int bottom_margin =
      pad + (spec.x_label.empty() ? 0 : text_height(s) + kAxisLabelGap * s) + cap + tick_gap + tick;
  const int left_of_labels = pad + (spec.y_label.empty() ? 0 : text_height(s) + kAxisLabelGap * s);
  auto place_frame = [&](int y_labels_width, int right_margin) {
    frame.top = top;
    frame.bottom = height - 1 - bottom_margin;
    frame.left = left_of_labels + y_labels_width + tick_gap + tick;
    frame.right = width - 1 - right_margin;
    // Too small a picture for the margins: give the plot the whole of it and let the text clip.
    if (frame.right - frame.left < 2) {
      frame.left = 0;
      frame.right = std::max(width - 1, 2);
    }
    if (frame.bottom - frame.top < 2) {
      frame.top = 0;
      frame.bottom = std::max(height - 1, 2);
    }
  };
  // The margins depend on the labels and the labels on the room the margins leave. The ticks are chosen
  // for the frame of the round before, which only sets how many there are; the final frame is always made
  // from the labels that are drawn, so they fit.
  int y_labels_width = text_width("0.00", s), right_margin = 3 * pad;
  for (int round = 0; round < 4; ++round) {
    place_frame(y_labels_width, right_margin);
    const int area_width = frame.right - frame.left, area_height = frame.bottom - frame.top;
    layout.y_ticks = plot_ticks(frame.y_lo, frame.y_hi, spec.log_y, area_height / (kYLabelSpacing * s));
    int max_x_labels = std::max(2, area_width / (kXLabelSpacing * s));
    for (;;) {
      layout.x_ticks = plot_ticks(frame.x_lo, frame.x_hi, spec.log_x, max_x_labels);
      const int needed = label_count(layout.x_ticks) * (widest_label(layout.x_ticks, s) + kXLabelClearance * s);
      if (needed <= area_width || max_x_labels <= 2) break;
      --max_x_labels;
    }
    const int new_y_labels_width = widest_label(layout.y_ticks, s);
    const int new_right_margin = std::max(2 * pad, widest_label(layout.x_ticks, s) / 2 + pad);
    const bool settled = new_y_labels_width == y_labels_width && new_right_margin == right_margin;
    y_labels_width = new_y_labels_width;
    right_margin = new_right_margin;
    if (settled) break;
  }
  place_frame(y_labels_width, right_margin);
  return layout;
}

// ---- Drawing ----

void blit(ImageRgba8& target, const ImageRgba8& source, int x, int y) {
  for (int row = 0; row < source.height(); ++row) {
    const int ty = y + row;
    if (ty < 0 || ty >= target.height()) continue;
    for (int column = 0; column < source.width(); ++column) {
      const int tx = x + column;
      if (tx >= 0 && tx < target.width()) target.at(tx, ty) = source.at(column, row);
    }
  }
}

// Text read bottom to top, its top-left at (x, y) in the turned picture: the usual way to label a y axis.
void draw_text_upwards(ImageRgba8& image, int x, int y, std::string_view text, Rgba8 colour, int scale) {
  const int w = text_width(text, scale), h = text_height(scale);
  if (w == 0) return;
  ImageRgba8 flat(w, h);
  draw_text(flat, 0, 0, text, {255, 255, 255, 255}, scale);
  for (int row = 0; row < h; ++row) {
    for (int column = 0; column < w; ++column) {
      if (flat.at(column, row).a != 0) blend_pixel(image, x + row, y + (w - 1 - column), colour);
    }
  }
}

enum class Marker { circle, square, diamond, triangle };

Marker marker_for(std::size_t series_index) {
  constexpr std::array<Marker, 4> kCycle = {Marker::circle, Marker::square, Marker::diamond, Marker::triangle};
  return kCycle[series_index % kCycle.size()];
}

// Antialiased from a signed distance (negative inside), as fill_circle is; sizes are matched by eye so that
// every shape looks about as heavy as the circle of radius r.
void draw_marker(ImageRgba8& image, glm::dvec2 centre, Marker marker, double r, Rgba8 colour) {
  if (!std::isfinite(centre.x) || !std::isfinite(centre.y)) return;
  const double reach = 1.6 * r + 1;
  if (centre.x < -reach || centre.y < -reach || centre.x > image.width() + reach || centre.y > image.height() + reach) {
    return;
  }
  const double sqrt3_2 = std::sqrt(3.0) / 2;
  auto distance = [&](double dx, double dy) {
    switch (marker) {
      case Marker::circle:
        return std::hypot(dx, dy) - r;
      case Marker::square:
        return std::max(std::abs(dx), std::abs(dy)) - 0.88 * r;
      case Marker::diamond:
        return (std::abs(dx) + std::abs(dy) - 1.3 * r) / std::sqrt(2.0);
      case Marker::triangle: {
        // Pointing up; the largest of the three edges' outward distances. With its centroid on the point
        // a triangle looks high (its box's middle is above the centroid), so it sits a little lower.
        const double R = 1.35 * r;
        dy -= 0.1 * R;
        return std::max({dy - R / 2, sqrt3_2 * dx - dy / 2 - R / 2, -sqrt3_2 * dx - dy / 2 - R / 2});
      }
    }
    return 0.0;
  };
  const int x0 = static_cast<int>(std::floor(centre.x - reach)), x1 = static_cast<int>(std::ceil(centre.x + reach));
  const int y0 = static_cast<int>(std::floor(centre.y - reach)), y1 = static_cast<int>(std::ceil(centre.y + reach));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double coverage = std::clamp(0.5 - distance(x - centre.x, y - centre.y), 0.0, 1.0);
      if (coverage > 0) blend_pixel(image, x, y, colour, static_cast<float>(coverage));
    }
  }
}

// The plottable runs of a series, in the area's own pixels.
std::vector<std::vector<glm::dvec2>> series_runs(const PlotSeries& series, const PlotFrame& frame) {
  std::vector<std::vector<glm::dvec2>> runs(1);
  const glm::dvec2 origin(frame.left, frame.top);
  for (glm::dvec2 point : series.points) {
    const glm::dvec2 pixel = frame.to_pixel(point);
    if (std::isnan(pixel.x)) {
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    runs.back().push_back(pixel - origin);
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

struct Box {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(glm::dvec2 p, double margin) const {
    return p.x >= x - margin && p.x <= x + width + margin && p.y >= y - margin && p.y <= y + height + margin;
  }
};

// How much of the data a legend at `box` would hide: points along every line, a few pixels apart.
int hidden_data(const Box& box, const std::vector<std::vector<std::vector<glm::dvec2>>>& all_runs) {
  int hidden = 0;
  for (const auto& runs : all_runs) {
    for (const auto& run : runs) {
      for (std::size_t i = 0; i < run.size(); ++i) {
        hidden += box.contains(run[i], 4) ? 4 : 0;  // a marker hides more than a stretch of line
        if (i + 1 == run.size()) continue;
        const glm::dvec2 a = run[i], b = run[i + 1];
        const int steps = static_cast<int>(std::min(2000.0, std::ceil(glm::length(b - a) / 3)));
        for (int k = 1; k < steps; ++k) hidden += box.contains(a + (b - a) * (double(k) / steps), 2) ? 1 : 0;
      }
    }
  }
  return hidden;
}

void draw_legend(ImageRgba8& area, const PlotSpec& spec,
                 const std::vector<std::vector<std::vector<glm::dvec2>>>& all_runs, int s) {
  std::vector<std::size_t> shown;
  int widest = 0;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    if (spec.series[i].label.empty()) continue;
    shown.push_back(i);
    widest = std::max(widest, text_width(spec.series[i].label, s));
  }
  if (shown.empty()) return;
  const int pad = kLegendPad * s, row = kLegendRow * s, sample = kLegendSample * s;
  Box box;
  box.width = pad + sample + pad + widest + pad;
  box.height = pad + static_cast<int>(shown.size()) * row - (row - kGlyphCapHeight * s) + pad;
  const int inset = kLegendInset * s;
  const std::array<glm::ivec2, 4> corners = {{{area.width() - inset - box.width, inset},
                                              {inset, inset},
                                              {area.width() - inset - box.width, area.height() - inset - box.height},
                                              {inset, area.height() - inset - box.height}}};
  int best = std::numeric_limits<int>::max();
  for (glm::ivec2 corner : corners) {
    Box candidate = box;
    candidate.x = corner.x;
    candidate.y = corner.y;
    const int hidden = hidden_data(candidate, all_runs);
    if (hidden < best) best = hidden, box = candidate;
  }

  fill_rect(area, box.x, box.y, box.width, box.height, kLegendFill);
  fill_rect(area, box.x, box.y, box.width, s, kLegendBorder);
  fill_rect(area, box.x, box.y + box.height - s, box.width, s, kLegendBorder);
  fill_rect(area, box.x, box.y + s, s, box.height - 2 * s, kLegendBorder);
  fill_rect(area, box.x + box.width - s, box.y + s, s, box.height - 2 * s, kLegendBorder);
  for (std::size_t n = 0; n < shown.size(); ++n) {
    const PlotSeries& series = spec.series[shown[n]];
    const int top = box.y + pad + static_cast<int>(n) * row;
    // Centred on the capitals, where the eye reads the middle of the label; for an even line width that
    // falls between two pixel rows, which then keeps the sample line crisp.
    const double middle = top + kGlyphCapHeight * s / 2.0;
    const double x0 = box.x + pad, x1 = box.x + pad + sample - 1;
    draw_line(area, x0, middle, x1, middle, series.colour, kSeriesWidth * s);
    if (series.markers) {
      draw_marker(area, {(x0 + x1) / 2, middle}, marker_for(shown[n]), kMarkerRadius * s, series.colour);
    }
    draw_text(area, box.x + pad + sample + pad, top, series.label, kLabelInk, s);
  }
}

}  // namespace

Rgba8 plot_colour(int index) {
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((index % n) + n) % n)];
}

std::vector<PlotTick> plot_ticks(double lo, double hi, bool log, int max_labels) {
  max_labels = std::max(max_labels, 2);
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) return {};
  if (log && lo > 0) return log_ticks(lo, hi, max_labels);
  return linear_ticks(lo, hi, max_labels);
}

glm::dvec2 PlotFrame::to_pixel(glm::dvec2 point) const {
  const double x = axis_position(point.x, log_x, x_lo, x_hi, left, right);
  const double y = axis_position(point.y, log_y, y_lo, y_hi, bottom, top);
  if (std::isnan(x) || std::isnan(y)) return {kNaN, kNaN};
  return {x, y};
}

PlotFrame plot_frame(const PlotSpec& spec, int width, int height) {
  return make_layout(spec, std::max(width, 1), std::max(height, 1)).frame;
}

ImageRgba8 plot_lines(const PlotSpec& spec, int width, int height) {
  if (width <= 0 || height <= 0) return {};
  ImageRgba8 image(width, height, kBackground);
  const Layout layout = make_layout(spec, width, height);
  const PlotFrame& frame = layout.frame;
  const int s = layout.scale;

  // The plot area is drawn on its own canvas, so lines and markers clip at the frame.
  ImageRgba8 area(frame.right - frame.left + 1, frame.bottom - frame.top + 1, kBackground);
  auto x_at = [&](double value) {
    return std::lround(axis_position(value, frame.log_x, frame.x_lo, frame.x_hi, frame.left, frame.right));
  };
  auto y_at = [&](double value) {
    return std::lround(axis_position(value, frame.log_y, frame.y_lo, frame.y_hi, frame.bottom, frame.top));
  };
  // Minor grid first, so a major line is never painted over by a minor one.
  for (bool major : {false, true}) {
    for (const PlotTick& tick : layout.x_ticks) {
      if (tick.major() != major) continue;
      fill_rect(area, static_cast<int>(x_at(tick.value)) - frame.left, 0, s, area.height(), major ? kGrid : kMinorGrid);
    }
    for (const PlotTick& tick : layout.y_ticks) {
      if (tick.major() != major) continue;
      fill_rect(area, 0, static_cast<int>(y_at(tick.value)) - frame.top, area.width(), s, major ? kGrid : kMinorGrid);
    }
  }

  std::vector<long> reference_rows;
  for (const auto& [value, label] : spec.hlines) {
    if (!plottable(value, spec.log_y)) {
      reference_rows.push_back(-1);
      continue;
    }
    const long y = y_at(value) - frame.top;
    reference_rows.push_back(y);
    for (int x = 0; x < area.width(); x += (kDash + kDashGap) * s) {
      fill_rect(area, x, static_cast<int>(y), kDash * s, s, kReferenceInk);
    }
  }

  std::vector<std::vector<std::vector<glm::dvec2>>> all_runs;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const PlotSeries& series = spec.series[i];
    all_runs.push_back(series_runs(series, frame));
    for (const auto& run : all_runs.back()) {
      for (std::size_t k = 0; k + 1 < run.size(); ++k) {
        draw_line(area, run[k].x, run[k].y, run[k + 1].x, run[k + 1].y, series.colour, kSeriesWidth * s);
      }
      if (run.size() == 1 && !series.markers) {
        fill_circle(area, run[0].x, run[0].y, kSeriesWidth * s / 2, series.colour);  // or it would not show
      }
      if (!series.markers) continue;
      for (glm::dvec2 p : run) draw_marker(area, p, marker_for(i), kMarkerRadius * s, series.colour);
    }
  }

  // Reference labels go over the data (they are few and short) but under the legend.
  for (std::size_t i = 0; i < spec.hlines.size(); ++i) {
    const std::string& label = spec.hlines[i].second;
    const long y = reference_rows[i];
    if (label.empty() || y < 0 || y >= area.height()) continue;
    const int x = kAxisLabelGap * s, h = kGlyphCapHeight * s;
    int top = static_cast<int>(y) - 4 * s - h;  // above the line, unless that leaves the area
    if (top < 2 * s) top = static_cast<int>(y) + 4 * s + s;
    fill_rect(area, x - 2 * s, top - 2 * s, text_width(label, s) + 4 * s, text_height(s) + 2 * s,
              kReferenceLabelBacking);
    draw_text(area, x, top, label, kReferenceInk, s);
  }

  draw_legend(area, spec, all_runs, s);
  blit(image, area, frame.left, frame.top);

  // Frame, ticks and their labels.
  const Rgba8 frame_ink = kFrameInk;
  fill_rect(image, frame.left, frame.top, frame.right - frame.left + s, s, frame_ink);
  fill_rect(image, frame.left, frame.bottom, frame.right - frame.left + s, s, frame_ink);
  fill_rect(image, frame.left, frame.top, s, frame.bottom - frame.top + s, frame_ink);
  fill_rect(image, frame.right, frame.top, s, frame.bottom - frame.top + s, frame_ink);
  const int cap = kGlyphCapHeight * s;
  for (const PlotTick& tick : layout.x_ticks) {
    const int x = static_cast<int>(x_at(tick.value));
    const int length = (tick.major() ? kTickLength : kMinorTickLength) * s;
    fill_rect(image, x, frame.bottom + s, s, length, frame_ink);
    if (!tick.major()) continue;
    draw_text(image, x - (text_width(tick.label, s) - s) / 2, frame.bottom + s + kTickLength * s + kTickLabelGap * s,
              tick.label, kLabelInk, s);
  }
  for (const PlotTick& tick : layout.y_ticks) {
    const int y = static_cast<int>(y_at(tick.value));
    const int length = (tick.major() ? kTickLength : kMinorTickLength) * s;
    fill_rect(image, frame.left - length, y, length, s, frame_ink);
    if (!tick.major()) continue;
    draw_text(image, frame.left - kTickLength * s - kTickLabelGap * s - text_width(tick.label, s), y - (cap - s) / 2,
              tick.label, kLabelInk, s);
  }

  // Titles, centred on the plot area rather than the picture, as the eye takes the frame for the plot.
  const int middle_x = (frame.left + frame.right) / 2, middle_y = (frame.top + frame.bottom) / 2;
  const int pad = kPad * s;
  if (!spec.title.empty()) {
    const int ts = layout.title_scale;
    // A title wider than the plot area moves over the y labels rather than off the picture.
    const int w = text_width(spec.title, ts);
    const int x = std::max(pad, std::min(middle_x - w / 2, width - pad - w));
    draw_text(image, x, pad, spec.title, kTitleInk, ts);
  }
  if (!spec.x_label.empty()) {
    draw_text(image, middle_x - text_width(spec.x_label, s) / 2, height - pad - text_height(s), spec.x_label, kLabelInk,
              s);
  }
  if (!spec.y_label.empty()) {
    draw_text_upwards(image, pad, middle_y - text_width(spec.y_label, s) / 2, spec.y_label, kLabelInk, s);
  }
  return image;
}

}  // namespace urushi
