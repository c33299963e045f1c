#include "core/image/image.h"

#include <gtest/gtest.h>

#include "tests/image/test_support.h"

namespace urushi {
namespace {

TEST(Image, StartsFilledAndKnowsItsSize) {
  ImageRgba8 image(3, 2, Rgba8{1, 2, 3, 4});
  EXPECT_EQ(image.width(), 3);
  EXPECT_EQ(image.height(), 2);
  EXPECT_EQ(image.size(), 6u);
  EXPECT_FALSE(image.empty());
  for (const Rgba8& p : image.pixels()) EXPECT_EQ(p, (Rgba8{1, 2, 3, 4}));
  EXPECT_EQ(ImageRgbaF(2, 2).at(1, 1), (RgbaF{0, 0, 0, 0}));
}

TEST(Image, DefaultAndZeroSizedImagesAreEmpty) {
  EXPECT_TRUE(ImageRgba8().empty());
  EXPECT_TRUE(ImageRgba16(0, 5).empty());
  EXPECT_EQ(ImageRgbaF(7, 0).size(), 0u);
}

TEST(Image, RowZeroIsTheTopAndRowsAreContiguous) {
  ImageRgba16 image(4, 3);
  image.at(2, 0) = {10, 0, 0, 0};
  image.at(1, 2) = {20, 0, 0, 0};
  EXPECT_EQ(image.data()[2].r, 10);          // top row first in memory
  EXPECT_EQ(image.data()[2 * 4 + 1].r, 20);  // then row by row
  EXPECT_EQ(image.row(2).size(), 4u);
  EXPECT_EQ(&image.row(2)[1], &image.at(1, 2));
  EXPECT_EQ(image.pixels().size(), 12u);
}

TEST(Image, FlipsVertically) {
  ImageRgba8 image(2, 3);
  for (int y = 0; y < 3; ++y) image.at(0, y).r = static_cast<std::uint8_t>(y);
  ImageRgba8 flipped = image.flipped_vertically();
  ASSERT_EQ(flipped.width(), 2);
  ASSERT_EQ(flipped.height(), 3);
  for (int y = 0; y < 3; ++y) EXPECT_EQ(flipped.at(0, y).r, 2 - y);
  EXPECT_EQ(flipped.flipped_vertically(), image);
  EXPECT_NE(flipped, image);
}

TEST(Image, SizeCheckRefusesNothingAndAbsurdSizes) {
  EXPECT_TRUE(check_image_size("a.png", 1, 1).ok());
  EXPECT_TRUE(check_image_size("a.png", kMaxImageSide, kMaxImageSide).ok());
  for (auto [w, h] : {std::pair{0LL, 5LL}, {5, 0}, {-1, 5}, {5, -3}, {kMaxImageSide + 1, 1}, {1, 1LL << 40}}) {
    Status status = check_image_size("a.png", w, h);
    EXPECT_TRUE(testing::fails_naming(status, "a.png")) << w << "x" << h;
  }
}

}  // namespace
}  // namespace urushi
