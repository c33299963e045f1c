#include "core/image/jpeg.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "core/image/compare.h"
#include "core/image/exif.h"
#include "tests/image/patterns.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::fixture;
using testing::read_bytes;
using testing::test_folder;
using testing::write_bytes;

TEST(Jpeg, ReadsTheGradientFixture) {
  auto image = read_jpeg(fixture("gradient.jpg"));
  ASSERT_TRUE(image.ok()) << image.error().message;
  ASSERT_EQ(image->width(), 16);
  ASSERT_EQ(image->height(), 16);
  ImageDiff diff = compare(*image, fixtures::gradient_pattern(), 6);  // lossy, but quality 95 and 4:4:4
  EXPECT_TRUE(diff.matches()) << diff.summary();
  for (const Rgba8& p : image->pixels()) EXPECT_EQ(p.a, 255);
  EXPECT_LT(image->at(0, 0).r, image->at(15, 0).r);  // red grows rightwards, green downwards
  EXPECT_LT(image->at(0, 0).g, image->at(0, 15).g);
}

TEST(Jpeg, ReadsGreyscaleAsRgba) {
  auto image = read_jpeg(fixture("gray.jpg"));
  ASSERT_TRUE(image.ok()) << image.error().message;
  ASSERT_EQ(image->width(), 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      Rgba8 p = image->at(x, y);
      EXPECT_EQ(p.r, p.g);
      EXPECT_EQ(p.g, p.b);
      EXPECT_EQ(p.a, 255);
      EXPECT_NEAR(p.r, fixtures::gray_ramp(x), 6) << x << "," << y;
    }
  }
}

TEST(Jpeg, ReadsAdobeCmykAsRgb) {
  auto image = read_jpeg(fixture("cmyk.jpg"));
  ASSERT_TRUE(image.ok()) << image.error().message;
  ASSERT_EQ(image->width(), 8);
  ImageRgba8 expected(8, 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) expected.at(x, y) = fixtures::cmyk_quadrant_colour(x, y);
  }
  // Hard colour edges ring a little; the middle of each quadrant must be right.
  for (auto [x, y] : {std::pair{1, 1}, {6, 1}, {1, 6}, {6, 6}}) {
    Rgba8 got = image->at(x, y), want = expected.at(x, y);
    EXPECT_NEAR(got.r, want.r, 24) << x << "," << y;
    EXPECT_NEAR(got.g, want.g, 24) << x << "," << y;
    EXPECT_NEAR(got.b, want.b, 24) << x << "," << y;
    EXPECT_EQ(got.a, 255);
  }
}

TEST(Jpeg, ReadsExposureTimeFromTheFixture) {
  auto exposure = read_jpeg_exposure_time(fixture("gradient.jpg"));
  ASSERT_TRUE(exposure.has_value());
  EXPECT_DOUBLE_EQ(*exposure, fixtures::kGradientExposureTime);
  EXPECT_FALSE(read_jpeg_exposure_time(fixture("gray.jpg")).has_value());     // no EXIF at all
  EXPECT_FALSE(read_jpeg_exposure_time(fixture("checker.png")).has_value());  // not a JPEG
  EXPECT_FALSE(read_jpeg_exposure_time(fixture("no-such-file.jpg")).has_value());
}

// Markers only, no image: enough for read_jpeg_exposure_time, which stops at the image data.
std::vector<std::byte> jpeg_with_segments(const std::vector<std::pair<int, std::vector<std::byte>>>& segments) {
  std::vector<std::byte> out = {std::byte{0xFF}, std::byte{0xD8}};
  for (const auto& [marker, payload] : segments) {
    std::size_t length = payload.size() + 2;
    out.insert(out.end(), {std::byte{0xFF}, static_cast<std::byte>(marker), static_cast<std::byte>(length >> 8),
                           static_cast<std::byte>(length & 0xff)});
    out.insert(out.end(), payload.begin(), payload.end());
  }
  out.insert(out.end(), {std::byte{0xFF}, std::byte{0xD9}});
  return out;
}

std::vector<std::byte> app1_exif(const std::vector<std::byte>& tiff) {
  std::vector<std::byte> payload = {std::byte{'E'}, std::byte{'x'}, std::byte{'i'},
                                    std::byte{'f'}, std::byte{0},   std::byte{0}};
  payload.insert(payload.end(), tiff.begin(), tiff.end());
  return payload;
}

std::vector<std::byte> text(const std::string& s) {
  std::vector<std::byte> out;
  for (char c : s) out.push_back(static_cast<std::byte>(c));
  return out;
}

TEST(Exif, ReadsBothByteOrdersAndBothPlaces) {
  for (bool little : {true, false}) {
    for (bool in_exif_ifd : {true, false}) {
      auto exposure = exif_exposure_time(fixtures::exif_tiff(little, 1, 4000, in_exif_ifd));
      ASSERT_TRUE(exposure.has_value()) << little << in_exif_ifd;
      EXPECT_DOUBLE_EQ(*exposure, 1.0 / 4000.0);
    }
  }
  EXPECT_DOUBLE_EQ(exif_exposure_time(fixtures::exif_tiff(true, 30, 1)).value_or(0), 30.0);
}

TEST(Exif, RefusesMalformedData) {
  EXPECT_FALSE(exif_exposure_time({}).has_value());
  EXPECT_FALSE(exif_exposure_time(fixtures::exif_tiff(true, 1, 0)).has_value());  // division by zero
  EXPECT_FALSE(exif_exposure_time(fixtures::exif_tiff(true, 0, 1)).has_value());  // zero exposure
  auto good = fixtures::exif_tiff(false, 1, 60);
  // Every truncation of a valid block fails cleanly rather than reading past the end.
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_FALSE(exif_exposure_time(std::span(good).first(n)).has_value()) << n;
  }
  auto bad_magic = good;
  bad_magic[3] = std::byte{43};
  EXPECT_FALSE(exif_exposure_time(bad_magic).has_value());
  auto wild_offset = good;  // the Exif IFD pointer aims far outside the block
  wild_offset[18] = std::byte{0xFF};
  EXPECT_FALSE(exif_exposure_time(wild_offset).has_value());
  auto huge_count = good;  // IFD0 claims 65535 entries
  huge_count[8] = huge_count[9] = std::byte{0xFF};
  EXPECT_FALSE(exif_exposure_time(huge_count).has_value());
  auto wrong_type = good;  // ExposureTime as SHORT instead of RATIONAL
  wrong_type[26 + 2 + 3] = std::byte{3};
  EXPECT_FALSE(exif_exposure_time(wrong_type).has_value());
}

TEST(Exif, FindsTheExifSegmentAmongOthers) {
  auto folder = test_folder();
  write_bytes(folder / "a.jpg", jpeg_with_segments({{0xE0, text("JFIF")},
                                                    {0xE1, text("http://ns.adobe.com/xap/1.0/")},
                                                    {0xE1, app1_exif(fixtures::exif_tiff(true, 1, 8))}}));
  EXPECT_DOUBLE_EQ(read_jpeg_exposure_time(folder / "a.jpg").value_or(0), 0.125);

  auto cut = read_bytes(folder / "a.jpg");
  for (std::size_t n = 0; n + 2 < cut.size(); ++n) {
    write_bytes(folder / "cut.jpg", {cut.begin(), cut.begin() + static_cast<std::ptrdiff_t>(n)});
    EXPECT_FALSE(read_jpeg_exposure_time(folder / "cut.jpg").has_value()) << n;
  }
  EXPECT_FALSE(read_jpeg_exposure_time(folder).has_value());  // a directory
}

// ---- bad input ----

TEST(JpegBadInput, TruncatedAtManyLengths) {
  auto folder = test_folder();
  auto bytes = read_bytes(fixture("gradient.jpg"));
  ASSERT_GT(bytes.size(), 200u);
  for (std::size_t length :
       {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{4}, std::size_t{30}, std::size_t{100},
        bytes.size() / 2, bytes.size() - 40, bytes.size() - 2, bytes.size() - 1}) {
    auto path = folder / ("cut" + std::to_string(length) + ".jpg");
    write_bytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)});
    auto image = read_jpeg(path);
    ASSERT_TRUE(fails_naming(image, path)) << "length " << length;
    EXPECT_NE(image.error().message.find("JPEG"), std::string::npos) << image.error().message;
  }
  auto path = folder / ("cut" + std::to_string(bytes.size() / 2) + ".jpg");
  EXPECT_EQ(read_jpeg(path).error().message, path.string() + ": truncated JPEG (Premature end of JPEG file)");
}

TEST(JpegBadInput, CorruptMarkersAndData) {
  auto folder = test_folder();
  auto bytes = read_bytes(fixture("gradient.jpg"));
  auto bad_length = bytes;
  bad_length[4] = bad_length[5] = std::byte{0};  // APP0 length 0
  write_bytes(folder / "length.jpg", bad_length);
  EXPECT_TRUE(fails_naming(read_jpeg(folder / "length.jpg"), folder / "length.jpg"));

  auto garbage = bytes;  // scribble over the entropy-coded data, inserting markers libjpeg trips on
  for (std::size_t i = garbage.size() - 120; i < garbage.size() - 20; i += 2) {
    garbage[i] = std::byte{0xFF};
    garbage[i + 1] = std::byte{0xD3};
  }
  write_bytes(folder / "garbage.jpg", garbage);
  EXPECT_TRUE(fails_naming(read_jpeg(folder / "garbage.jpg"), folder / "garbage.jpg"));

  auto not_jpeg = bytes;
  not_jpeg[1] = std::byte{0xD9};
  write_bytes(folder / "sig.jpg", not_jpeg);
  auto image = read_jpeg(folder / "sig.jpg");
  ASSERT_TRUE(fails_naming(image, folder / "sig.jpg"));
  EXPECT_EQ(image.error().message, (folder / "sig.jpg").string() + ": not a JPEG file (bad signature)");
}

}  // namespace
}  // namespace urushi
