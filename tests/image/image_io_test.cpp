#include "core/image/image_io.h"

#include <gtest/gtest.h>

#include "core/image/colour.h"
#include "core/image/exr.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"
#include "tests/image/patterns.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::fixture;
using testing::test_folder;

TEST(ImageIo, DetectsFormatsByContent) {
  EXPECT_EQ(detect_image_format(fixture("checker.png")).value(), ImageFormat::Png);
  EXPECT_EQ(detect_image_format(fixture("gradient.jpg")).value(), ImageFormat::Jpeg);
  EXPECT_EQ(detect_image_format(fixture("radiance.exr")).value(), ImageFormat::OpenExr);

  auto folder = test_folder();
  std::filesystem::copy_file(fixture("checker.png"), folder / "really-a-png.jpg");
  auto image = read_image_rgba8(folder / "really-a-png.jpg");
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(*image, fixtures::checker_pattern());
}

TEST(ImageIo, UnknownFormatIsNamed) {
  auto folder = test_folder();
  testing::write_bytes(folder / "x.bin", {std::byte{'h'}, std::byte{'i'}, std::byte{'\n'}});
  auto image = read_image_rgba8(folder / "x.bin");
  ASSERT_TRUE(fails_naming(image, folder / "x.bin"));
  EXPECT_EQ(image.error().message, (folder / "x.bin").string() + ": not a PNG, JPEG or OpenEXR file");
  EXPECT_TRUE(fails_naming(read_image_float(folder / "x.bin"), folder / "x.bin"));
}

TEST(ImageIo, ReadsPngAndJpegAsRgba8) {
  auto png = read_image_rgba8(fixture("checker.png"));
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(*png, fixtures::checker_pattern());
  auto jpeg = read_image_rgba8(fixture("gradient.jpg"));
  ASSERT_TRUE(jpeg.ok());
  EXPECT_EQ(*jpeg, read_jpeg(fixture("gradient.jpg")).value());
}

TEST(ImageIo, RefusesOpenExrAsRgba8) {
  auto image = read_image_rgba8(fixture("radiance.exr"));
  ASSERT_TRUE(fails_naming(image, fixture("radiance.exr")));
  EXPECT_NE(image.error().message.find("OpenEXR"), std::string::npos);
}

TEST(ImageIo, ReadsEverythingAsFloatWithoutTransferCurve) {
  auto exr = read_image_float(fixture("radiance.exr"));
  ASSERT_TRUE(exr.ok());
  EXPECT_EQ(*exr, fixtures::radiance_pattern());

  auto png = read_image_float(fixture("checker.png"));
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(*png, to_float(fixtures::checker_pattern()));  // c / 255 exactly

  auto jpeg = read_image_float(fixture("gradient.jpg"));
  ASSERT_TRUE(jpeg.ok());
  EXPECT_EQ(*jpeg, to_float(read_jpeg(fixture("gradient.jpg")).value()));

  auto folder = test_folder();
  ASSERT_TRUE(write_png16(folder / "w.png", ImageRgba16(1, 1, Rgba16{0, 1, 32768, 65535})).ok());
  auto wide = read_image_float(folder / "w.png");
  ASSERT_TRUE(wide.ok());
  EXPECT_EQ(wide->at(0, 0), (RgbaF{0.0f, 1.0f / 65535.0f, 32768.0f / 65535.0f, 1.0f}));  // full 16-bit precision
}

TEST(ImageIo, WritesPngByExtension) {
  auto folder = test_folder();
  ASSERT_TRUE(write_image(folder / "a.png", fixtures::checker_pattern()).ok());
  ASSERT_TRUE(write_image(folder / "B.PNG", fixtures::checker_pattern()).ok());
  EXPECT_EQ(read_png(folder / "B.PNG").value(), fixtures::checker_pattern());

  Status tga = write_image(folder / "c.tga", fixtures::checker_pattern());
  ASSERT_TRUE(fails_naming(tga, folder / "c.tga"));
  EXPECT_NE(tga.error().message.find("'.tga'"), std::string::npos) << tga.error().message;
  EXPECT_TRUE(fails_naming(write_image(folder / "d.jpg", fixtures::checker_pattern()), folder / "d.jpg"));
  EXPECT_TRUE(fails_naming(write_image(folder / "noext", fixtures::checker_pattern()), folder / "noext"));
  EXPECT_EQ(testing::folder_entries(folder), (std::vector<std::string>{"B.PNG", "a.png"}));
}

}  // namespace
}  // namespace urushi
