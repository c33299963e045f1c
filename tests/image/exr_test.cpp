#include "core/image/exr.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/image/patterns.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::read_bytes;
using testing::test_folder;
using testing::write_bytes;

ImageRgbaF read_ok(const std::filesystem::path& path) {
  auto image = read_exr(path);
  EXPECT_TRUE(image.ok()) << image.error().message;
  return image.ok() ? std::move(image).value() : ImageRgbaF();
}

// An EXR with the given float channels (each a plane of the data window), written with OpenEXR directly.
void write_channels(const std::filesystem::path& path, const Imath::Box2i& display, const Imath::Box2i& data,
                    Imf::PixelType type, const std::vector<std::pair<const char*, std::vector<float>>>& planes) {
  Imf::Header header(display, data);
  Imf::FrameBuffer frame;
  const int width = data.max.x - data.min.x + 1;
  std::vector<std::vector<half>> halves;  // OpenEXR writes only slices of the channel's own type
  halves.reserve(planes.size());
  for (const auto& [name, plane] : planes) {
    header.channels().insert(name, Imf::Channel(type));
    if (type == Imf::HALF) {
      halves.emplace_back(plane.begin(), plane.end());
      frame.insert(name, Imf::Slice::Make(type, halves.back().data(), data, sizeof(half), sizeof(half) * width));
    } else {
      frame.insert(name, Imf::Slice::Make(type, plane.data(), data, sizeof(float), sizeof(float) * width));
    }
  }
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(data.max.y - data.min.y + 1);
}

TEST(Exr, ReadsTheRadianceFixture) {
  EXPECT_EQ(read_ok(testing::fixture("radiance.exr")), fixtures::radiance_pattern());
}

TEST(Exr, RoundTripsHalfExactlyForHalfValues) {
  auto folder = test_folder();
  ImageRgbaF image = fixtures::radiance_pattern();
  ASSERT_TRUE(write_exr(folder / "a.exr", image, ExrPixelType::Half).ok());
  EXPECT_EQ(read_ok(folder / "a.exr"), image);
  EXPECT_EQ(testing::folder_entries(folder), std::vector<std::string>{"a.exr"});
}

TEST(Exr, HalfRoundsOtherValuesToNearestHalf) {
  auto folder = test_folder();
  ImageRgbaF image(3, 1);
  image.at(0, 0) = {0.1f, -1e-3f, 3.14159f, 1e5f};  // 1e5 overflows half
  image.at(1, 0) = {1e-7f, 70000.0f, -2.0f / 3.0f, 0.7f};
  image.at(2, 0) = {1e-9f, 1.0f, 2.0f, 3.0f};  // 1e-9 underflows to 0
  ASSERT_TRUE(write_exr(folder / "a.exr", image).ok());
  ImageRgbaF back = read_ok(folder / "a.exr");
  ASSERT_EQ(back.width(), 3);
  EXPECT_NEAR(back.at(0, 0).r, 0.1f, 0.1f / 1024);
  EXPECT_NEAR(back.at(0, 0).g, -1e-3f, 1e-3f / 1024);
  EXPECT_NEAR(back.at(0, 0).b, 3.14159f, 3.14159f / 1024);
  EXPECT_TRUE(std::isinf(back.at(0, 0).a));
  EXPECT_NEAR(back.at(1, 0).r, 1e-7f, 6e-8f);  // subnormal half
  EXPECT_TRUE(std::isinf(back.at(1, 0).g));
  EXPECT_EQ(back.at(2, 0).r, 0.0f);
  EXPECT_EQ(back.at(2, 0).a, 3.0f);
}

TEST(Exr, RoundTripsFloatExactly) {
  auto folder = test_folder();
  ImageRgbaF image(7, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 7; ++x) {
      float v = static_cast<float>(x - 3) * std::pow(10.0f, static_cast<float>(y * 12 - 12)) / 3.0f;
      image.at(x, y) = {v, -v, 1e30f * static_cast<float>(x), std::numeric_limits<float>::denorm_min() * (y + 1)};
    }
  }
  image.at(0, 0).r = std::numeric_limits<float>::infinity();
  ASSERT_TRUE(write_exr(folder / "a.exr", image, ExrPixelType::Float).ok());
  EXPECT_EQ(read_ok(folder / "a.exr"), image);
}

TEST(Exr, MissingAlphaIsOne) {
  auto folder = test_folder();
  Imath::Box2i box({0, 0}, {1, 0});
  write_channels(folder / "rgb.exr", box, box, Imf::HALF, {{"R", {1, 2}}, {"G", {3, 4}}, {"B", {5, 6}}});
  ImageRgbaF image = read_ok(folder / "rgb.exr");
  ASSERT_EQ(image.width(), 2);
  EXPECT_EQ(image.at(0, 0), (RgbaF{1, 3, 5, 1}));
  EXPECT_EQ(image.at(1, 0), (RgbaF{2, 4, 6, 1}));
}

TEST(Exr, LuminanceBecomesGrey) {
  auto folder = test_folder();
  Imath::Box2i box({0, 0}, {0, 1});
  write_channels(folder / "y.exr", box, box, Imf::FLOAT, {{"Y", {0.25f, 8.0f}}, {"A", {0.5f, 1.0f}}});
  ImageRgbaF image = read_ok(folder / "y.exr");
  ASSERT_EQ(image.height(), 2);
  EXPECT_EQ(image.at(0, 0), (RgbaF{0.25f, 0.25f, 0.25f, 0.5f}));
  EXPECT_EQ(image.at(0, 1), (RgbaF{8, 8, 8, 1}));
}

TEST(Exr, PlacesTheDataWindowInTheDisplayWindow) {
  auto folder = test_folder();
  // Display 4x3 at (10, 20); data 2x2 at (11, 21), both offset from the origin.
  Imath::Box2i display({10, 20}, {13, 22}), data({11, 21}, {12, 22});
  write_channels(folder / "dw.exr", display, data, Imf::HALF,
                 {{"R", {1, 2, 3, 4}}, {"G", {0, 0, 0, 0}}, {"B", {0, 0, 0, 0}}, {"A", {1, 1, 1, 1}}});
  ImageRgbaF image = read_ok(folder / "dw.exr");
  ASSERT_EQ(image.width(), 4);
  ASSERT_EQ(image.height(), 3);
  EXPECT_EQ(image.at(0, 0), (RgbaF{0, 0, 0, 0}));  // outside the data window: transparent black
  EXPECT_EQ(image.at(1, 1), (RgbaF{1, 0, 0, 1}));
  EXPECT_EQ(image.at(2, 1), (RgbaF{2, 0, 0, 1}));
  EXPECT_EQ(image.at(1, 2), (RgbaF{3, 0, 0, 1}));
  EXPECT_EQ(image.at(2, 2), (RgbaF{4, 0, 0, 1}));
  EXPECT_EQ(image.at(3, 2), (RgbaF{0, 0, 0, 0}));
}

TEST(Exr, ClipsADataWindowLargerThanTheDisplayWindow) {
  auto folder = test_folder();
  Imath::Box2i display({0, 0}, {1, 0}), data({-1, 0}, {2, 0});
  write_channels(folder / "big.exr", display, data, Imf::FLOAT, {{"R", {1, 2, 3, 4}}});
  ImageRgbaF image = read_ok(folder / "big.exr");
  ASSERT_EQ(image.width(), 2);
  EXPECT_EQ(image.at(0, 0), (RgbaF{2, 0, 0, 1}));
  EXPECT_EQ(image.at(1, 0), (RgbaF{3, 0, 0, 1}));
}

// ---- bad input ----

TEST(ExrBadInput, CommittedCorruptFixture) {
  auto path = testing::fixture("corrupt.exr");
  auto image = read_exr(path);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_NE(image.error().message.find("corrupt OpenEXR file"), std::string::npos) << image.error().message;
}

TEST(ExrBadInput, TruncatedAtManyLengths) {
  auto folder = test_folder();
  ImageRgbaF image(16, 40);  // several ZIP chunks, so some cuts fall between whole chunks
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) image.at(x, y) = {x * 0.1f, y * 0.2f, std::sin(x * y * 1.0f), 1};
  }
  ASSERT_TRUE(write_exr(folder / "good.exr", image).ok());
  auto bytes = read_bytes(folder / "good.exr");
  for (std::size_t length :
       {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{8}, std::size_t{50}, std::size_t{200},
        bytes.size() / 3, bytes.size() / 2, bytes.size() - 10, bytes.size() - 1}) {
    auto path = folder / ("cut" + std::to_string(length) + ".exr");
    write_bytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)});
    auto result = read_exr(path);
    ASSERT_TRUE(fails_naming(result, path)) << "length " << length;
    EXPECT_NE(result.error().message.find("OpenEXR"), std::string::npos) << result.error().message;
  }
}

TEST(ExrBadInput, CorruptHeaderAndData) {
  auto folder = test_folder();
  ASSERT_TRUE(write_exr(folder / "good.exr", fixtures::radiance_pattern()).ok());
  auto bytes = read_bytes(folder / "good.exr");
  auto version = bytes;
  version[4] = std::byte{99};  // unknown file format version
  write_bytes(folder / "version.exr", version);
  EXPECT_TRUE(fails_naming(read_exr(folder / "version.exr"), folder / "version.exr"));

  auto header = bytes;  // attribute names and types turned to junk
  for (std::size_t i = 8; i < 80; ++i) header[i] = std::byte{0xEE};
  write_bytes(folder / "header.exr", header);
  EXPECT_TRUE(fails_naming(read_exr(folder / "header.exr"), folder / "header.exr"));

  // Scribbled pixel data may decode to garbage values rather than fail (tiny chunks are stored
  // uncompressed); either way nothing may crash, and a failure must be a proper Error.
  auto pixels = bytes;
  for (std::size_t i = bytes.size() - 40; i < bytes.size(); ++i) pixels[i] = std::byte{0x7F};
  write_bytes(folder / "chunk.exr", pixels);
  auto chunk = read_exr(folder / "chunk.exr");
  if (!chunk.ok()) {
    EXPECT_TRUE(testing::is_error_naming(chunk.error(), folder / "chunk.exr"));
  }
}

TEST(ExrBadInput, EmptyImageIsNotWritten) {
  auto folder = test_folder();
  EXPECT_TRUE(fails_naming(write_exr(folder / "e.exr", ImageRgbaF()), folder / "e.exr"));
  EXPECT_TRUE(testing::folder_entries(folder).empty());
}

}  // namespace
}  // namespace urushi
