#include "core/image/plot.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/image/png.h"
#include "core/image/text.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

constexpr Rgba8 kClear{0, 0, 0, 0};
constexpr Rgba8 kWhite{255, 255, 255, 255};
constexpr Rgba8 kInk{10, 20, 30, 255};

std::string printable_ascii() {
  std::string text;
  for (int c = 32; c <= 126; ++c) text += static_cast<char>(c);
  return text;
}

struct InkBox {
  int left = INT_MAX, top = INT_MAX, right = INT_MIN, bottom = INT_MIN;  // inclusive
  long pixels = 0;
};

// Where a picture differs from `background`.
InkBox ink_box(const ImageRgba8& image, Rgba8 background) {
  InkBox box;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) == background) continue;
      box.left = std::min(box.left, x), box.right = std::max(box.right, x);
      box.top = std::min(box.top, y), box.bottom = std::max(box.bottom, y);
      ++box.pixels;
    }
  }
  return box;
}

long count_colour(const ImageRgba8& image, Rgba8 colour) {
  long n = 0;
  for (Rgba8 p : image.pixels()) n += p == colour;
  return n;
}

ImageRgba8 crop(const ImageRgba8& image, int x, int y, int width, int height) {
  ImageRgba8 out(width, height);
  for (int row = 0; row < height; ++row) {
    for (int column = 0; column < width; ++column) out.at(column, row) = image.at(x + column, y + row);
  }
  return out;
}

// ---- Text ----

TEST(Text, InkFillsExactlyTheReportedBox) {
  const std::string text = printable_ascii();
  for (int scale = 1; scale <= 3; ++scale) {
    const int width = text_width(text, scale), height = text_height(scale);
    ASSERT_EQ(width, (95 * kGlyphAdvance - 1) * scale);
    ASSERT_EQ(height, kGlyphHeight * scale);
    ImageRgba8 image(width + 20, height + 20);
    draw_text(image, 7, 5, text, kInk, scale);
    const InkBox box = ink_box(image, kClear);
    // The first cell is a space, so the ink starts later; but capitals reach the top row and descenders
    // the bottom one.
    EXPECT_GE(box.left, 7) << "scale " << scale;
    EXPECT_LE(box.right, 7 + width - 1) << "scale " << scale;
    EXPECT_EQ(box.top, 5) << "scale " << scale;
    EXPECT_EQ(box.bottom, 5 + height - 1) << "scale " << scale;
    // A string inked in its first and last columns fills the width exactly.
    ImageRgba8 bars(width + 20, height + 20);
    draw_text(bars, 7, 5, "H_H", kInk, scale);
    const InkBox bars_box = ink_box(bars, kClear);
    EXPECT_EQ(bars_box.left, 7);
    EXPECT_EQ(bars_box.right, 7 + text_width("H_H", scale) - 1);
    // Every inked pixel is exactly the colour: no partial coverage in a bitmap font.
    EXPECT_EQ(count_colour(image, kInk), box.pixels);
  }
  EXPECT_EQ(text_width(""), 0);
  EXPECT_EQ(text_width("a", 2), kGlyphWidth * 2);
}

TEST(Text, EveryPrintableGlyphIsInkedAndDistinct) {
  std::vector<ImageRgba8> glyphs;
  for (int c = 32; c <= 126; ++c) {
    ImageRgba8 cell(kGlyphAdvance, kGlyphCellHeight);
    draw_text(cell, 0, 0, std::string(1, static_cast<char>(c)), kInk, 1);
    const long inked = count_colour(cell, kInk);
    if (c == ' ') {
      EXPECT_EQ(inked, 0);
    } else {
      EXPECT_GT(inked, 0) << "'" << static_cast<char>(c) << "' draws nothing";
    }
    // The blank column and row that keep neighbours apart stay blank.
    for (int y = 0; y < kGlyphCellHeight; ++y) EXPECT_EQ(cell.at(kGlyphAdvance - 1, y), kClear);
    for (int x = 0; x < kGlyphAdvance; ++x) EXPECT_EQ(cell.at(x, kGlyphCellHeight - 1), kClear);
    // glyph_pixel() describes what draw_text() draws.
    for (int y = 0; y < kGlyphHeight; ++y) {
      for (int x = 0; x < kGlyphWidth; ++x) {
        EXPECT_EQ(glyph_pixel(static_cast<char>(c), x, y), cell.at(x, y) == kInk) << static_cast<char>(c);
      }
    }
    for (std::size_t other = 0; other < glyphs.size(); ++other) {
      EXPECT_NE(glyphs[other], cell) << "'" << static_cast<char>(c) << "' looks like '" << static_cast<char>(32 + other)
                                     << "'";
    }
    glyphs.push_back(cell);
  }
}

TEST(Text, OtherBytesDrawOneBoxPerCharacter) {
  // "é" is two bytes of UTF-8 but one character, so one cell; a control byte is one cell too.
  EXPECT_EQ(text_width("\xC3\xA9"), text_width("e"));
  EXPECT_EQ(text_width("a\tb"), text_width("abc"));
  ImageRgba8 unknown(kGlyphAdvance, kGlyphCellHeight), letter = unknown;
  draw_text(unknown, 0, 0, "\xC3\xA9", kInk);
  draw_text(letter, 0, 0, "e", kInk);
  EXPECT_GT(count_colour(unknown, kInk), 0);
  EXPECT_NE(unknown, letter);
}

TEST(Text, ClipsAtEveryEdgeLikeACropOfTheWhole) {
  const std::string text = "Hg|_(W)";
  const int scale = 2, margin = 40;
  ImageRgba8 whole(200, 100);
  draw_text(whole, margin, margin, text, kInk, scale);
  // Small pictures that the text overhangs on the left and top, the right and bottom, and every side.
  ASSERT_GT(text_width(text, scale), 30);
  struct Case {
    int width, height, x, y;
  };
  for (const Case& c : {Case{20, 10, -7, -5}, Case{30, 12, 10, 3}, Case{8, 6, -11, -3}}) {
    ImageRgba8 small(c.width, c.height);
    draw_text(small, c.x, c.y, text, kInk, scale);
    EXPECT_EQ(small, crop(whole, margin - c.x, margin - c.y, c.width, c.height))
        << "at (" << c.x << ", " << c.y << ") in " << c.width << "×" << c.height;
  }
  // Far outside, and near the ends of int: nothing drawn, nothing written out of bounds.
  ImageRgba8 image(16, 16);
  for (int x : {INT_MIN, INT_MIN / 2, -1000, 1000, INT_MAX / 2, INT_MAX}) {
    for (int y : {INT_MIN, -1000, 1000, INT_MAX}) draw_text(image, x, y, text, kInk, 3);
  }
  draw_text(image, INT_MAX - 3, 0, text, kInk, 1000);
  EXPECT_EQ(count_colour(image, kInk), 0);
}

TEST(Text, BlendsWithTheColoursAlpha) {
  ImageRgba8 image(kGlyphAdvance, kGlyphCellHeight, kWhite);
  draw_text(image, 0, 0, "H", Rgba8{0, 0, 0, 128});
  EXPECT_EQ(image.at(0, 0), (Rgba8{127, 127, 127, 255}));  // 255 × (1 - 128/255), rounded
  EXPECT_EQ(image.at(1, 0), kWhite);

  ImageRgba8 clear(kGlyphAdvance, kGlyphCellHeight);
  draw_text(clear, 0, 0, "H", Rgba8{200, 100, 50, 128});
  EXPECT_EQ(clear.at(0, 0), (Rgba8{200, 100, 50, 128}));  // over nothing: the colour as given

  draw_text(clear, 0, 0, "H", Rgba8{200, 100, 50, 0});  // fully transparent: no change
  EXPECT_EQ(clear.at(0, 0), (Rgba8{200, 100, 50, 128}));
}

// ---- Shapes ----

TEST(Text, FillRectClipsAndIgnoresEmptySizes) {
  ImageRgba8 image(10, 10);
  fill_rect(image, -5, 8, 7, 100, kInk);  // columns 0–1, rows 8–9
  EXPECT_EQ(count_colour(image, kInk), 4);
  EXPECT_EQ(image.at(1, 9), kInk);
  fill_rect(image, 3, 3, 0, 5, kWhite);
  fill_rect(image, 3, 3, 5, -1, kWhite);
  fill_rect(image, INT_MAX - 1, INT_MAX - 1, INT_MAX, INT_MAX, kWhite);
  fill_rect(image, INT_MIN, INT_MIN, INT_MAX, INT_MAX, kWhite);
  EXPECT_EQ(count_colour(image, kWhite), 0);
}

TEST(Text, LineOfWidthOneOnPixelCentresIsExact) {
  ImageRgba8 image(20, 12);
  draw_line(image, 0, 5, 9, 5, kInk, 1);
  EXPECT_EQ(count_colour(image, kInk), 10);
  for (int x = 0; x <= 9; ++x) EXPECT_EQ(image.at(x, 5), kInk);
  EXPECT_EQ(ink_box(image, kClear).pixels, 10);  // and nothing partly covered around it

  ImageRgba8 column(5, 20);
  draw_line(column, 2, 15, 2, 3, kInk, 3);  // width 3: columns 1–3, plus round ends of half a width
  EXPECT_EQ(column.at(1, 9), kInk);
  EXPECT_EQ(column.at(3, 9), kInk);
  EXPECT_EQ(column.at(0, 9), kClear);
  EXPECT_EQ(column.at(4, 9), kClear);
}

TEST(Text, AntialiasedLinesCoverTheirAreaEvenly) {
  // Summed coverage is the area of the stroke, width × length plus the round ends, at any angle; and every
  // column it crosses gets the same share, so the line does not look beaded or twisted.
  for (double width : {1.0, 2.0, 3.0}) {
    for (double angle : {0.0, 0.3, 0.7854, 0.76, 1.2, 2.5}) {
      SCOPED_TRACE(::testing::Message() << "width " << width << ", angle " << angle);
      ImageRgba8 image(120, 120);
      const double length = 60, cos = std::cos(angle), sin = std::sin(angle);
      const double x0 = 60 - cos * length / 2, y0 = 60.3 - sin * length / 2;
      draw_line(image, x0, y0, x0 + cos * length, y0 + sin * length, Rgba8{0, 0, 0, 255}, width);
      double covered = 0;
      for (Rgba8 p : image.pixels()) covered += p.a / 255.0;
      const double expected = width * length + M_PI * width * width / 4;
      EXPECT_NEAR(covered, expected, 0.01 * expected);
      if (std::abs(cos) < 0.5) continue;  // steep: columns hold too little of the line to compare
      const int first = static_cast<int>(std::min(x0, x0 + cos * length)) + 4;
      const int last = static_cast<int>(std::max(x0, x0 + cos * length)) - 4;
      for (int x = first; x <= last; ++x) {
        double column = 0;
        for (int y = 0; y < image.height(); ++y) column += image.at(x, y).a / 255.0;
        EXPECT_NEAR(column, width / std::abs(cos), 0.01) << "column " << x;
      }
    }
  }
}

TEST(Text, ShapesOutsideOrInvalidDrawNothing) {
  ImageRgba8 image(16, 16);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  draw_line(image, nan, 1, 5, 5, kInk);
  draw_line(image, 1, 1, inf, 5, kInk);
  draw_line(image, 1, 1, 5, 5, kInk, -1);
  draw_line(image, 1, 1, 5, 5, kInk, nan);
  draw_line(image, -1e300, -1e300, -1e299, -1e300, kInk, 3);
  draw_line(image, 1e12, 20, 2e12, 40, kInk, 3);
  draw_line(image, -50, -3, 50, -3, kInk, 2);  // a hair above the picture
  fill_circle(image, nan, 3, 3, kInk);
  fill_circle(image, 3, 3, -2, kInk);
  fill_circle(image, 100, 3, 3, kInk);
  blend_pixel(image, -1, 0, kInk);
  blend_pixel(image, 16, 0, kInk);
  EXPECT_EQ(ink_box(image, kClear).pixels, 0);
  // A line crossing the whole picture from far away is still drawn where it passes.
  draw_line(image, -1e9, 8, 1e9, 8, kInk, 1);
  EXPECT_EQ(count_colour(image, kInk), 16);
}

// ---- Ticks ----

std::vector<std::string> labels(const std::vector<PlotTick>& ticks) {
  std::vector<std::string> out;
  for (const PlotTick& t : ticks) {
    if (t.major()) out.push_back(t.label);
  }
  return out;
}

using Labels = std::vector<std::string>;

TEST(Plot, TicksAreAtNiceValuesWithCleanLabels) {
  EXPECT_EQ(labels(plot_ticks(0, 1, false, 6)), (Labels{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(labels(plot_ticks(-1, 1, false, 5)), (Labels{"-1.0", "-0.5", "0.0", "0.5", "1.0"}));
  EXPECT_EQ(labels(plot_ticks(-3, 47, false, 6)), (Labels{"0", "10", "20", "30", "40"}));
  EXPECT_EQ(labels(plot_ticks(0, 20000, false, 5)), (Labels{"0", "5k", "10k", "15k", "20k"}));
  EXPECT_EQ(labels(plot_ticks(0, 2.5e6, false, 6)), (Labels{"0", "0.5M", "1.0M", "1.5M", "2.0M", "2.5M"}));
  EXPECT_EQ(labels(plot_ticks(0, 3e-4, false, 4)), (Labels{"0", "1e-4", "2e-4", "3e-4"}));

  EXPECT_EQ(labels(plot_ticks(1, 1e5, true, 10)), (Labels{"1", "10", "100", "1k", "10k", "100k"}));
  EXPECT_EQ(labels(plot_ticks(0.5, 2e3, true, 10)), (Labels{"1", "10", "100", "1k"}));
  EXPECT_EQ(labels(plot_ticks(1e-6, 1e-2, true, 10)), (Labels{"1e-6", "1e-5", "1e-4", "0.001", "0.01"}));
  EXPECT_EQ(labels(plot_ticks(1, 1e12, true, 5)), (Labels{"1", "1k", "1M", "1G", "1T"}));
  EXPECT_EQ(labels(plot_ticks(1, 30, true, 10)), (Labels{"1", "2", "5", "10", "20"}));
  EXPECT_EQ(labels(plot_ticks(150, 450, true, 10)), (Labels{"200", "300", "400"}));
  EXPECT_EQ(labels(plot_ticks(100, 120, true, 5)), (Labels{"100", "105", "110", "115", "120"}));

  // Decades get their 2…9 as minor ticks.
  const std::vector<PlotTick> decades = plot_ticks(1, 100, true, 10);
  ASSERT_EQ(decades.size(), 19u);
  EXPECT_EQ(decades[1].value, 2.0);
  EXPECT_FALSE(decades[1].major());
}

TEST(Plot, TicksStayInRangeIncreasingAndWithinTheLabelBudget) {
  std::mt19937 random(20240611);
  std::uniform_real_distribution<double> exponent(-8, 12), unit(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const bool log = trial % 2 == 1;
    double lo = std::pow(10.0, exponent(random)), hi = lo * (1 + std::pow(10.0, 6 * unit(random) - 3));
    if (!log && trial % 4 == 0) lo = -hi * unit(random);
    const int budget = 2 + trial % 12;
    const std::vector<PlotTick> ticks = plot_ticks(lo, hi, log, budget);
    const std::vector<std::string> shown = labels(ticks);
    SCOPED_TRACE(::testing::Message() << (log ? "log " : "linear ") << lo << " to " << hi << ", " << budget);
    EXPECT_LE(static_cast<int>(shown.size()), budget);
    EXPECT_GE(shown.size(), 1u);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      // Limits count as inside up to rounding, relative to the span (linear) or the value (log).
      const double slack = 1e-8 * (hi - lo) + 1e-9 * std::max(std::abs(lo), std::abs(hi));
      EXPECT_GE(ticks[i].value, lo - slack);
      EXPECT_LE(ticks[i].value, hi + slack);
      if (i > 0) {
        EXPECT_GT(ticks[i].value, ticks[i - 1].value);
      }
    }
    for (std::size_t i = 1; i < shown.size(); ++i) EXPECT_NE(shown[i], shown[i - 1]);
  }
}

// ---- Plots ----

PlotSpec identity_log_log() {
  PlotSpec spec;
  spec.title = "y = x";
  spec.x_label = "x";
  spec.y_label = "y";
  spec.log_x = spec.log_y = true;
  spec.x_min = spec.y_min = 1;
  spec.x_max = spec.y_max = 1000;
  PlotSeries series{"", {}, Rgba8{200, 30, 160, 255}, false};
  for (int i = 0; i <= 30; ++i) {
    const double v = std::pow(10.0, i / 10.0);
    series.points.push_back({v, v});
  }
  spec.series.push_back(series);
  return spec;
}

TEST(Plot, HasTheRequestedSizeAndIsOpaque) {
  PlotSpec full = identity_log_log();
  full.series[0].label = "identity";
  full.hlines = {{10, "ten"}};
  for (const PlotSpec& spec : {PlotSpec{}, full}) {
    for (auto [w, h] :
         std::vector<std::pair<int, int>>{{900, 600}, {320, 200}, {2000, 1400}, {40, 30}, {3, 2}, {1, 1}}) {
      const ImageRgba8 image = plot_lines(spec, w, h);
      ASSERT_EQ(image.width(), w);
      ASSERT_EQ(image.height(), h);
      for (Rgba8 p : image.pixels()) ASSERT_EQ(p.a, 255);
    }
  }
  EXPECT_TRUE(plot_lines(full, 0, 100).empty());
  EXPECT_TRUE(plot_lines(full, 100, -1).empty());
}

TEST(Plot, LogLogIdentityLiesOnTheDiagonal) {
  const PlotSpec spec = identity_log_log();
  const ImageRgba8 image = plot_lines(spec);
  ASSERT_TRUE(write_png(testing::test_folder() / "identity.png", image));
  const PlotFrame frame = plot_frame(spec);
  const Rgba8 colour = spec.series[0].colour;

  // 10 and 100 are a third and two thirds of the way along three decades.
  const double w = frame.right - frame.left, h = frame.bottom - frame.top;
  ASSERT_GT(w, 600);
  ASSERT_GT(h, 400);
  const glm::dvec2 ten = frame.to_pixel({10, 10}), hundred = frame.to_pixel({100, 100});
  EXPECT_NEAR(ten.x, frame.left + w / 3, 1e-9);
  EXPECT_NEAR(ten.y, frame.bottom - h / 3, 1e-9);
  EXPECT_NEAR(hundred.x, frame.left + 2 * w / 3, 1e-9);
  EXPECT_NEAR(hundred.y, frame.bottom - 2 * h / 3, 1e-9);

  // The line passes through every sample point: fully covers a pixel next to it, as a line 2 wide must.
  for (const glm::dvec2& p : spec.series[0].points) {
    const glm::dvec2 pixel = frame.to_pixel(p);
    const int x = static_cast<int>(std::lround(pixel.x)), y = static_cast<int>(std::lround(pixel.y));
    if (x <= frame.left + 1 || x >= frame.right - 1 || y <= frame.top + 1 || y >= frame.bottom - 1) continue;
    bool covered = false;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) covered = covered || image.at(x + dx, y + dy) == colour;
    }
    EXPECT_TRUE(covered) << "at " << p.x;
  }
  // ... and its colour is nowhere but along the frame's diagonal, from one end to the other.
  const InkBox line = [&] {
    InkBox box;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const Rgba8 p = image.at(x, y);
        // Also partly covered pixels: noticeably towards the line's colour from white and grey.
        if (!(p.g < p.r - 40 && p.g < p.b - 40)) continue;
        const double along = (x - frame.left) / w, up = (frame.bottom - y) / h;
        EXPECT_NEAR(along, up, 3.0 / std::min(w, h)) << "(" << x << ", " << y << ")";
        box.left = std::min(box.left, x), box.right = std::max(box.right, x);
        box.top = std::min(box.top, y), box.bottom = std::max(box.bottom, y);
      }
    }
    return box;
  }();
  EXPECT_LE(line.left, frame.left + 2);
  EXPECT_GE(line.right, frame.right - 2);
  EXPECT_LE(line.top, frame.top + 2);
  EXPECT_GE(line.bottom, frame.bottom - 2);
}

TEST(Plot, AutomaticRangesPadTheData) {
  PlotSpec spec;
  spec.series.push_back({"line", {{0, 1}, {10, 21}}, plot_colour(0)});
  const PlotFrame frame = plot_frame(spec);
  EXPECT_DOUBLE_EQ(frame.x_lo, -0.5);
  EXPECT_DOUBLE_EQ(frame.x_hi, 10.5);
  EXPECT_DOUBLE_EQ(frame.y_lo, 0);
  EXPECT_DOUBLE_EQ(frame.y_hi, 22);
  EXPECT_EQ(frame.to_pixel({-0.5, 0}), glm::dvec2(frame.left, frame.bottom));
  EXPECT_EQ(frame.to_pixel({10.5, 22}), glm::dvec2(frame.right, frame.top));

  // A goal line counts for the range; an explicit limit replaces only its own end.
  spec.hlines = {{31, "goal"}};
  spec.x_min = 2;
  const PlotFrame with_goal = plot_frame(spec);
  EXPECT_DOUBLE_EQ(with_goal.x_lo, 2);
  EXPECT_DOUBLE_EQ(with_goal.x_hi, 10.5);
  // With x limited, y looks only at the points inside: (10, 21), and the goal.
  EXPECT_DOUBLE_EQ(with_goal.y_lo, 20.5);
  EXPECT_DOUBLE_EQ(with_goal.y_hi, 31.5);

  // One value, and nothing at all, still give a usable range.
  PlotSpec single;
  single.series.push_back({"", {{3, 3}}, plot_colour(0)});
  const PlotFrame one = plot_frame(single);
  EXPECT_LT(one.x_lo, 3);
  EXPECT_GT(one.x_hi, 3);
  const PlotFrame none = plot_frame(PlotSpec{});
  EXPECT_LT(none.x_lo, none.x_hi);
}

TEST(Plot, SkipsNaNAndNonPositiveValuesOnLogAxes) {
  const double nan = std::nan("");
  PlotSpec spec;
  spec.log_x = spec.log_y = true;
  spec.series.push_back({"data", {{-1, 5}, {0, 5}, {1, nan}, {2, 3}, {5, -4}, {10, 30}, {nan, 1}}, plot_colour(0)});
  const PlotFrame frame = plot_frame(spec);
  // Only (2, 3) and (10, 30) count: five percent of the decades beyond them.
  const double x_pad = 0.05 * std::log10(5.0), y_pad = 0.05;
  EXPECT_NEAR(std::log10(frame.x_lo), std::log10(2.0) - x_pad, 1e-12);
  EXPECT_NEAR(std::log10(frame.x_hi), 1 + x_pad, 1e-12);
  EXPECT_NEAR(std::log10(frame.y_lo), std::log10(3.0) - y_pad, 1e-12);
  EXPECT_NEAR(std::log10(frame.y_hi), std::log10(30.0) + y_pad, 1e-12);
  EXPECT_TRUE(std::isnan(frame.to_pixel({-1, 5}).x));
  EXPECT_TRUE(std::isnan(frame.to_pixel({5, 0}).y));
  // A log axis ignores a limit it cannot show.
  spec.x_min = -3;
  EXPECT_EQ(plot_frame(spec).x_lo, frame.x_lo);
  const ImageRgba8 image = plot_lines(spec);
  EXPECT_GT(count_colour(image, plot_colour(0)), 0);
}

TEST(Plot, LinesBreakAtPointsThatCannotBePlotted) {
  const Rgba8 colour{220, 40, 40, 255};
  PlotSpec spec;
  spec.y_min = 0;
  spec.y_max = 2;
  spec.series.push_back({"", {{0, 1}, {1, 1}, {2, std::nan("")}, {3, 1}, {4, 1}}, colour, false});
  const ImageRgba8 image = plot_lines(spec);
  const PlotFrame frame = plot_frame(spec);
  const int y = static_cast<int>(std::lround(frame.to_pixel({0, 1}).y));
  auto coloured_at = [&](double x) {
    return image.at(static_cast<int>(std::lround(frame.to_pixel({x, 1}).x)), y) == colour;
  };
  EXPECT_TRUE(coloured_at(0.5));
  EXPECT_TRUE(coloured_at(3.5));
  EXPECT_FALSE(coloured_at(2.0));  // no segment bridges the NaN
  EXPECT_FALSE(coloured_at(1.5));
}

TEST(Plot, LegendShowsTheColourOfEachLabelledSeries) {
  PlotSpec spec;
  spec.x_min = spec.y_min = 0;
  spec.x_max = spec.y_max = 1;
  // Both series lie outside the axes, so their colours can only come from the legend.
  const Rgba8 labelled{10, 200, 90, 255}, unlabelled{250, 10, 200, 255};
  spec.series.push_back({"in the legend", {{5, 5}, {6, 6}}, labelled});
  spec.series.push_back({"", {{5, 5}, {6, 6}}, unlabelled});
  const ImageRgba8 image = plot_lines(spec);
  const PlotFrame frame = plot_frame(spec);
  EXPECT_GT(count_colour(image, labelled), 20);
  EXPECT_EQ(count_colour(image, unlabelled), 0);
  // The legend is inside the plot area.
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) != labelled) continue;
      EXPECT_GT(x, frame.left);
      EXPECT_LT(x, frame.right);
      EXPECT_GT(y, frame.top);
      EXPECT_LT(y, frame.bottom);
    }
  }
}

TEST(Plot, LegendAvoidsTheData) {
  // Data along the top: the legend goes to a bottom corner.
  PlotSpec spec;
  PlotSeries top{"along the top", {}, plot_colour(0)};
  for (int i = 0; i <= 20; ++i) top.points.push_back({i, i % 2 == 0 ? 10.0 : 9.5});
  top.points.push_back({20, 0});
  spec.series.push_back(top);
  const ImageRgba8 image = plot_lines(spec);
  ASSERT_TRUE(write_png(testing::test_folder() / "legend.png", image));
  const PlotFrame frame = plot_frame(spec);
  // The legend's text is the only dark ink inside the plot area.
  const int middle = (frame.top + frame.bottom) / 2;
  int dark_above = 0, dark_below = 0;
  for (int y = frame.top + 2; y < frame.bottom - 1; ++y) {
    for (int x = frame.left + 2; x < frame.right - 1; ++x) {
      const Rgba8 p = image.at(x, y);
      if (p.r < 90 && p.g < 90 && p.b < 90) (y < middle ? dark_above : dark_below)++;
    }
  }
  EXPECT_EQ(dark_above, 0);
  EXPECT_GT(dark_below, 0);
}

TEST(Plot, ReferenceLineIsDrawnAtItsValue) {
  PlotSpec spec;
  spec.y_min = 0;
  spec.y_max = 10;
  spec.hlines = {{7.5, "goal"}};
  spec.series.push_back({"", {{0, 1}, {1, 2}}, plot_colour(0)});
  const ImageRgba8 image = plot_lines(spec);
  const PlotFrame frame = plot_frame(spec);
  auto dark_in_row = [&](int y) {
    int n = 0;
    for (int x = frame.left + 1; x < frame.right; ++x) n += image.at(x, y).r < 128;
    return n;
  };
  const int y = static_cast<int>(std::lround(frame.to_pixel({0, 7.5}).y));
  const int width = frame.right - frame.left - 1;
  EXPECT_GT(dark_in_row(y), width / 2);  // dashed: more ink than gap
  EXPECT_LT(dark_in_row(y), width);
  EXPECT_LT(dark_in_row(y + 2), width / 20);
  EXPECT_LT(dark_in_row(y - 20), width / 20);
}

TEST(Plot, MarkersAreDrawnAtThePoints) {
  PlotSpec spec;
  spec.y_min = 0;
  spec.y_max = 2;
  const Rgba8 colour{30, 60, 220, 255};
  spec.series.push_back({"", {{0, 1}, {1, 1}, {2, 1}}, colour, true});
  const PlotFrame frame = plot_frame(spec);
  const glm::dvec2 point = frame.to_pixel({1, 1});
  const int x = static_cast<int>(std::lround(point.x)), y = static_cast<int>(std::lround(point.y));
  // Summed coverage by the series around the point, from how far the red falls from white towards it.
  auto near_point = [&](const ImageRgba8& image) {
    double covered = 0;
    for (int dy = -8; dy <= 8; ++dy) {
      for (int dx = -8; dx <= 8; ++dx) covered += (255.0 - image.at(x + dx, y + dy).r) / (255.0 - colour.r);
    }
    return covered;
  };
  const double with_markers = near_point(plot_lines(spec));
  spec.series[0].markers = false;
  const double without = near_point(plot_lines(spec));
  // 17 pixels of a line 2 wide (and faint grid lines), then a disc of radius 3 (28 pixels, half on the line).
  EXPECT_NEAR(without, 17 * 2, 4);
  EXPECT_GT(with_markers, without + 10);
}

TEST(Plot, PaletteCyclesThroughDistinctOpaqueColours) {
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(plot_colour(i).a, 255);
    EXPECT_EQ(plot_colour(i), plot_colour(i + 7));
    EXPECT_EQ(plot_colour(i), plot_colour(i - 7));
    for (int j = 0; j < i; ++j) EXPECT_NE(plot_colour(i), plot_colour(j));
  }
}

}  // namespace
}  // namespace urushi
