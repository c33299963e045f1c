#include "core/image/png.h"

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "tests/image/patterns.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::read_bytes;
using testing::test_folder;
using testing::write_bytes;

// A PNG in a layout urushi never writes, built with libpng directly.
struct RawPng {
  int width = 0, height = 0;
  int colour_type = PNG_COLOR_TYPE_RGB_ALPHA;
  int bit_depth = 8;
  bool interlaced = false;
  std::vector<png_color> palette{};
  std::vector<png_byte> palette_alpha{};  // tRNS for palette files
  bool transparent_colour = false;        // tRNS for grey/RGB files
  png_color_16 transparent{};
  double gamma = 0;  // gAMA chunk if non-zero
  std::vector<std::vector<png_byte>> rows{};
};

bool write_raw(png_structp png, png_infop info, std::FILE* file, RawPng& raw, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, raw.width, raw.height, raw.bit_depth, raw.colour_type,
               raw.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!raw.palette.empty()) png_set_PLTE(png, info, raw.palette.data(), static_cast<int>(raw.palette.size()));
  if (!raw.palette_alpha.empty()) {
    png_set_tRNS(png, info, raw.palette_alpha.data(), static_cast<int>(raw.palette_alpha.size()), nullptr);
  }
  if (raw.transparent_colour) png_set_tRNS(png, info, nullptr, 0, &raw.transparent);
  if (raw.gamma > 0) png_set_gAMA(png, info, raw.gamma);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  return true;
}

void write_raw_png(const std::filesystem::path& path, RawPng raw) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows;
  for (auto& row : raw.rows) rows.push_back(row.data());
  bool written = write_raw(png, info, file, raw, rows);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  ASSERT_TRUE(written);
}

ImageRgba8 read_ok(const std::filesystem::path& path) {
  auto image = read_png(path);
  EXPECT_TRUE(image.ok()) << image.error().message;
  return image.ok() ? std::move(image).value() : ImageRgba8();
}

TEST(Png, ReadsTheCheckerFixture) {
  auto image = read_png(testing::fixture("checker.png"));
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(*image, fixtures::checker_pattern());
  EXPECT_EQ(image->at(7, 0), (Rgba8{255, 0, 0, 255}));  // top-right marker: not flipped or mirrored
}

TEST(Png, RoundTripsEightBit) {
  auto folder = test_folder();
  ImageRgba8 image(37, 19);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      image.at(x, y) = {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 13),
                        static_cast<std::uint8_t>(x * y), static_cast<std::uint8_t>(255 - x)};
    }
  }
  ASSERT_TRUE(write_png(folder / "a.png", image).ok());
  EXPECT_EQ(read_ok(folder / "a.png"), image);
  EXPECT_EQ(testing::folder_entries(folder), std::vector<std::string>{"a.png"});  // no temporary left

  auto wide = read_png16(folder / "a.png");
  ASSERT_TRUE(wide.ok());
  EXPECT_EQ(wide->at(3, 2), (Rgba16{21 * 257, 26 * 257, 6 * 257, 252 * 257}));
}

TEST(Png, RoundTripsSixteenBit) {
  auto folder = test_folder();
  ImageRgba16 image(5, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 5; ++x) {
      auto v = static_cast<std::uint16_t>(x * 13107 + y * 251 + 1);
      image.at(x, y) = {v, static_cast<std::uint16_t>(65535 - v), static_cast<std::uint16_t>(v ^ 0x5a5a), 0x8001};
    }
  }
  ASSERT_TRUE(write_png16(folder / "a.png", image).ok());
  auto back = read_png16(folder / "a.png");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, image);
}

TEST(Png, SixteenBitIsRoundedToEightBit) {
  auto folder = test_folder();
  ImageRgba16 image(2, 1);
  image.at(0, 0) = {0, 128, 129, 32767};          // 0.498 -> 0, 0.502 -> 1, 127.498 -> 127
  image.at(1, 0) = {32768, 32896, 65406, 65535};  // 127.502 -> 128, 128 exactly, 254.498 -> 254, 255
  ASSERT_TRUE(write_png16(folder / "a.png", image).ok());
  ImageRgba8 narrow = read_ok(folder / "a.png");
  ASSERT_EQ(narrow.width(), 2);
  EXPECT_EQ(narrow.at(0, 0), (Rgba8{0, 0, 1, 127}));
  EXPECT_EQ(narrow.at(1, 0), (Rgba8{128, 128, 254, 255}));
}

TEST(Png, ExpandsGreyToRgba) {
  auto folder = test_folder();
  write_raw_png(folder / "g.png",
                {.width = 3, .height = 1, .colour_type = PNG_COLOR_TYPE_GRAY, .rows = {{0, 100, 255}}});
  ImageRgba8 image = read_ok(folder / "g.png");
  ASSERT_EQ(image.width(), 3);
  EXPECT_EQ(image.at(1, 0), (Rgba8{100, 100, 100, 255}));
  EXPECT_EQ(image.at(2, 0), (Rgba8{255, 255, 255, 255}));
}

TEST(Png, ExpandsOneBitGrey) {
  auto folder = test_folder();
  write_raw_png(folder / "g.png",
                {.width = 10, .height = 1, .colour_type = PNG_COLOR_TYPE_GRAY, .bit_depth = 1, .rows = {{0xA0, 0x40}}});
  ImageRgba8 image = read_ok(folder / "g.png");
  ASSERT_EQ(image.width(), 10);
  EXPECT_EQ(image.at(0, 0), (Rgba8{255, 255, 255, 255}));
  EXPECT_EQ(image.at(1, 0), (Rgba8{0, 0, 0, 255}));
  EXPECT_EQ(image.at(2, 0), (Rgba8{255, 255, 255, 255}));
  EXPECT_EQ(image.at(9, 0), (Rgba8{255, 255, 255, 255}));
  EXPECT_EQ(image.at(8, 0), (Rgba8{0, 0, 0, 255}));
}

TEST(Png, ExpandsGreyWithAlpha) {
  auto folder = test_folder();
  write_raw_png(folder / "ga.png",
                {.width = 2, .height = 1, .colour_type = PNG_COLOR_TYPE_GRAY_ALPHA, .rows = {{10, 20, 30, 40}}});
  ImageRgba8 image = read_ok(folder / "ga.png");
  ASSERT_EQ(image.width(), 2);
  EXPECT_EQ(image.at(0, 0), (Rgba8{10, 10, 10, 20}));
  EXPECT_EQ(image.at(1, 0), (Rgba8{30, 30, 30, 40}));
}

TEST(Png, ExpandsPaletteWithTransparency) {
  auto folder = test_folder();
  RawPng raw{.width = 3, .height = 2, .colour_type = PNG_COLOR_TYPE_PALETTE, .bit_depth = 4};
  raw.palette = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  raw.palette_alpha = {128};  // only entry 0 is translucent
  raw.rows = {{0x01, 0x20}, {0x22, 0x10}};
  write_raw_png(folder / "p.png", raw);
  ImageRgba8 image = read_ok(folder / "p.png");
  ASSERT_EQ(image.width(), 3);
  ASSERT_EQ(image.height(), 2);
  EXPECT_EQ(image.at(0, 0), (Rgba8{255, 0, 0, 128}));
  EXPECT_EQ(image.at(1, 0), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(image.at(2, 0), (Rgba8{0, 0, 255, 255}));
  EXPECT_EQ(image.at(0, 1), (Rgba8{0, 0, 255, 255}));
  EXPECT_EQ(image.at(2, 1), (Rgba8{0, 255, 0, 255}));
}

TEST(Png, RgbTransparentColourBecomesAlphaZero) {
  auto folder = test_folder();
  RawPng raw{.width = 2, .height = 1, .colour_type = PNG_COLOR_TYPE_RGB, .rows = {{1, 2, 3, 4, 5, 6}}};
  raw.transparent_colour = true;
  raw.transparent.red = 4, raw.transparent.green = 5, raw.transparent.blue = 6;
  write_raw_png(folder / "t.png", raw);
  ImageRgba8 image = read_ok(folder / "t.png");
  ASSERT_EQ(image.width(), 2);
  EXPECT_EQ(image.at(0, 0), (Rgba8{1, 2, 3, 255}));
  EXPECT_EQ(image.at(1, 0), (Rgba8{4, 5, 6, 0}));
}

TEST(Png, SixteenBitRgbWithoutAlphaIsOpaque) {
  auto folder = test_folder();
  write_raw_png(folder / "rgb16.png", {.width = 1,
                                       .height = 1,
                                       .colour_type = PNG_COLOR_TYPE_RGB,
                                       .bit_depth = 16,
                                       .rows = {{0x12, 0x34, 0x00, 0x00, 0xff, 0xff}}});
  auto wide = read_png16(folder / "rgb16.png");
  ASSERT_TRUE(wide.ok()) << wide.error().message;
  EXPECT_EQ(wide->at(0, 0), (Rgba16{0x1234, 0, 0xffff, 0xffff}));
  EXPECT_EQ(read_ok(folder / "rgb16.png").at(0, 0), (Rgba8{18, 0, 255, 255}));  // 0x1234 = 4660 -> 18.13
}

TEST(Png, DeinterlacesAdam7) {
  auto folder = test_folder();
  RawPng raw{.width = 13, .height = 11, .interlaced = true};
  ImageRgba8 expected(13, 11);
  for (int y = 0; y < 11; ++y) {
    std::vector<png_byte> row;
    for (int x = 0; x < 13; ++x) {
      Rgba8 p{static_cast<std::uint8_t>(x * 19), static_cast<std::uint8_t>(y * 23), static_cast<std::uint8_t>(x + y),
              static_cast<std::uint8_t>(200 + x)};
      expected.at(x, y) = p;
      row.insert(row.end(), {p.r, p.g, p.b, p.a});
    }
    raw.rows.push_back(row);
  }
  write_raw_png(folder / "i.png", raw);
  EXPECT_EQ(read_ok(folder / "i.png"), expected);
}

TEST(Png, IgnoresGamma) {
  auto folder = test_folder();
  write_raw_png(folder / "gamma.png",
                {.width = 1, .height = 1, .colour_type = PNG_COLOR_TYPE_RGB, .gamma = 1.0, .rows = {{50, 100, 150}}});
  EXPECT_EQ(read_ok(folder / "gamma.png").at(0, 0), (Rgba8{50, 100, 150, 255}));
}

TEST(Png, WritingReplacesAnExistingFile) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "a.png", ImageRgba8(2, 2, Rgba8{1, 1, 1, 1})).ok());
  ASSERT_TRUE(write_png(folder / "a.png", ImageRgba8(3, 1, Rgba8{2, 2, 2, 2})).ok());
  EXPECT_EQ(read_ok(folder / "a.png"), ImageRgba8(3, 1, Rgba8{2, 2, 2, 2}));
  EXPECT_EQ(testing::folder_entries(folder), std::vector<std::string>{"a.png"});
}

// ---- bad input ----

TEST(PngBadInput, CommittedTruncatedFixture) {
  auto path = testing::fixture("truncated.png");
  auto image = read_png(path);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_EQ(image.error().message, path.string() + ": truncated PNG (read error)");
  EXPECT_TRUE(fails_naming(read_png16(path), path));
}

TEST(PngBadInput, TruncatedAtEveryInterestingLength) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "good.png", fixtures::checker_pattern()).ok());
  auto bytes = read_bytes(folder / "good.png");
  ASSERT_GT(bytes.size(), 60u);
  // Inside the signature, the IHDR, the IDAT, its CRC, and the IEND chunk.
  for (std::size_t length :
       {std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{12}, std::size_t{20}, std::size_t{33},
        std::size_t{41}, bytes.size() / 2, bytes.size() - 14, bytes.size() - 12, bytes.size() - 1}) {
    auto path = folder / ("cut" + std::to_string(length) + ".png");
    write_bytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)});
    auto image = read_png(path);
    ASSERT_TRUE(fails_naming(image, path)) << "length " << length;
    EXPECT_NE(image.error().message.find("truncated PNG"), std::string::npos) << image.error().message;
    EXPECT_TRUE(fails_naming(read_png16(path), path));
  }
}

// Offset of the first chunk of `type` (its length field), or 0.
std::size_t find_chunk(const std::vector<std::byte>& bytes, const char* type) {
  for (std::size_t i = 8; i + 8 <= bytes.size();) {
    auto length = static_cast<std::size_t>(
        std::to_integer<unsigned>(bytes[i]) << 24 | std::to_integer<unsigned>(bytes[i + 1]) << 16 |
        std::to_integer<unsigned>(bytes[i + 2]) << 8 | std::to_integer<unsigned>(bytes[i + 3]));
    if (std::memcmp(bytes.data() + i + 4, type, 4) == 0) return i;
    i += 12 + length;
  }
  return 0;
}

TEST(PngBadInput, CorruptedCrcs) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "good.png", fixtures::checker_pattern()).ok());
  auto bytes = read_bytes(folder / "good.png");
  for (const char* chunk : {"IHDR", "IDAT"}) {
    std::size_t at = find_chunk(bytes, chunk);
    ASSERT_GT(at, 0u) << chunk;
    for (bool in_data : {false, true}) {
      auto corrupt = bytes;
      std::size_t length = std::to_integer<std::size_t>(bytes[at + 3]);      // both chunks are short here
      std::size_t target = in_data ? at + 8 + length / 2 : at + 8 + length;  // a data byte, or the CRC itself
      corrupt[target] ^= std::byte{0x55};
      auto path = folder / (std::string(chunk) + (in_data ? "-data" : "-crc") + ".png");
      write_bytes(path, corrupt);
      auto image = read_png(path);
      ASSERT_TRUE(fails_naming(image, path));
      // A changed data byte may upset zlib before the CRC is checked; a changed CRC is always a CRC error.
      if (!in_data) {
        EXPECT_NE(image.error().message.find("CRC error"), std::string::npos) << image.error().message;
      }
    }
  }
}

TEST(PngBadInput, BadSignature) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "good.png", fixtures::checker_pattern()).ok());
  auto bytes = read_bytes(folder / "good.png");
  bytes[1] = std::byte{'J'};
  write_bytes(folder / "bad.png", bytes);
  auto image = read_png(folder / "bad.png");
  ASSERT_TRUE(fails_naming(image, folder / "bad.png"));
  EXPECT_EQ(image.error().message, (folder / "bad.png").string() + ": not a PNG file (bad signature)");
}

// `bytes` with the IHDR size replaced and its CRC recomputed, so only the size is wrong.
std::vector<std::byte> with_header_size(std::vector<std::byte> bytes, png_uint_32 width, png_uint_32 height) {
  std::size_t at = find_chunk(bytes, "IHDR");
  for (int i = 0; i < 4; ++i) {
    bytes[at + 8 + i] = static_cast<std::byte>(width >> (24 - 8 * i));
    bytes[at + 12 + i] = static_cast<std::byte>(height >> (24 - 8 * i));
  }
  auto crc = static_cast<png_uint_32>(
      ::crc32(::crc32(0, nullptr, 0), reinterpret_cast<const Bytef*>(bytes.data() + at + 4), 17));
  for (int i = 0; i < 4; ++i) bytes[at + 21 + i] = static_cast<std::byte>(crc >> (24 - 8 * i));
  return bytes;
}

TEST(PngBadInput, AbsurdSizeInHeader) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "good.png", fixtures::checker_pattern()).ok());
  auto bytes = read_bytes(folder / "good.png");
  write_bytes(folder / "huge.png", with_header_size(bytes, 40000, 8));
  auto image = read_png(folder / "huge.png");
  ASSERT_TRUE(fails_naming(image, folder / "huge.png"));
  EXPECT_NE(image.error().message.find("too large"), std::string::npos) << image.error().message;
}

TEST(PngBadInput, SizeTheFileCannotHoldIsRefusedBeforeAllocating) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "good.png", fixtures::checker_pattern()).ok());
  auto bytes = read_bytes(folder / "good.png");
  write_bytes(folder / "claims.png", with_header_size(bytes, 30000, 30000));  // 3.6 GB of RGBA in 125 bytes
  auto image = read_png(folder / "claims.png");
  ASSERT_TRUE(fails_naming(image, folder / "claims.png"));
  EXPECT_EQ(image.error().message,
            (folder / "claims.png").string() + ": truncated PNG (file too short for 30000x30000 pixels)");
  write_bytes(folder / "wider.png", with_header_size(bytes, 9, 8));  // plausible size, wrong data: libpng says so
  EXPECT_TRUE(fails_naming(read_png(folder / "wider.png"), folder / "wider.png"));
}

TEST(PngBadInput, EmptyImagesAreNotWritten) {
  auto folder = test_folder();
  EXPECT_TRUE(fails_naming(write_png(folder / "e.png", ImageRgba8()), folder / "e.png"));
  EXPECT_TRUE(fails_naming(write_png16(folder / "e.png", ImageRgba16(0, 3)), folder / "e.png"));
  EXPECT_TRUE(testing::folder_entries(folder).empty());
}

}  // namespace
}  // namespace urushi
