#include "core/image/compare.h"

#include <gtest/gtest.h>

#include "tests/image/patterns.h"

namespace urushi {
namespace {

TEST(Compare, IdenticalImagesMatch) {
  ImageRgba8 a = fixtures::checker_pattern();
  ImageDiff diff = compare(a, a, 0);
  EXPECT_TRUE(diff.matches());
  EXPECT_EQ(diff.width, 8);
  EXPECT_EQ(diff.height, 8);
  EXPECT_EQ(diff.pixels_over, 0);
  EXPECT_EQ(diff.max_channel_diff, 0);
  EXPECT_EQ(diff.fraction_within, 1.0);
}

TEST(Compare, CountsPixelsOverTheTolerance) {
  ImageRgba8 a(4, 4, Rgba8{100, 100, 100, 255}), b = a;
  b.at(0, 0).r = 103;                // 3
  b.at(1, 0).a = 250;                // 5, in alpha only
  b.at(2, 0) = {99, 101, 100, 254};  // 1 in three channels: the pixel's difference is the largest, 1
  ImageDiff diff = compare(a, b, 2);
  EXPECT_FALSE(diff.matches());
  EXPECT_EQ(diff.pixels_over, 2);
  EXPECT_EQ(diff.max_channel_diff, 5);
  EXPECT_DOUBLE_EQ(diff.fraction_within, 14.0 / 16.0);
  EXPECT_EQ(diff.summary(), "2 of 16 pixels differ by more than 2 (largest difference 5; 87.50% within)");
  EXPECT_EQ(compare(a, b, 3).pixels_over, 1);
  EXPECT_TRUE(compare(a, b, 5).matches());
  EXPECT_EQ(compare(b, a, 0).pixels_over, 3);  // symmetric
}

TEST(Compare, ReportsSizeMismatch) {
  ImageDiff diff = compare(ImageRgba8(4, 4), ImageRgba8(4, 5), 255);
  EXPECT_FALSE(diff.same_size());
  EXPECT_FALSE(diff.matches());
  EXPECT_EQ(diff.other_height, 5);
  EXPECT_EQ(diff.fraction_within, 0.0);
  EXPECT_EQ(diff.summary(), "sizes differ: 4x4 vs 4x5");
  EXPECT_TRUE(compare(ImageRgba8(), ImageRgba8(), 0).matches());
}

TEST(Compare, DiffImageShowsWhereAndHowMuch) {
  ImageRgba8 a(4, 1, Rgba8{100, 100, 100, 255}), b = a;
  b.at(1, 0).g = 101;  // within tolerance, small
  b.at(2, 0).g = 104;  // within tolerance, at the limit
  b.at(3, 0).b = 200;  // far over
  ImageRgba8 diff = diff_image(a, b, 4);
  ASSERT_EQ(diff.width(), 4);
  EXPECT_EQ(diff.at(0, 0), (Rgba8{0, 0, 0, 255}));
  Rgba8 small = diff.at(1, 0), limit = diff.at(2, 0), over = diff.at(3, 0);
  EXPECT_TRUE(small.r == small.g && small.g == small.b && small.r > 0);  // grey, visible
  EXPECT_TRUE(limit.r == limit.g && limit.r > small.r);                  // brighter for more
  EXPECT_EQ(limit.r, 255);
  EXPECT_GT(over.r, 128);  // red
  EXPECT_EQ(over.g, 0);
  EXPECT_EQ(over.b, 0);
  EXPECT_EQ(over.a, 255);

  ImageRgba8 grown = diff_image(ImageRgba8(2, 1), ImageRgba8(1, 2));
  ASSERT_EQ(grown.width(), 2);
  ASSERT_EQ(grown.height(), 2);
  EXPECT_EQ(grown.at(0, 0), (Rgba8{0, 0, 0, 255}));
  EXPECT_EQ(grown.at(1, 0), (Rgba8{255, 0, 0, 255}));  // only in one image
  EXPECT_EQ(grown.at(1, 1), (Rgba8{255, 0, 0, 255}));  // in neither
}

}  // namespace
}  // namespace urushi
