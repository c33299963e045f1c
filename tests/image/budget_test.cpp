// The pixel budget of image_limits.h: headers that claim more pixels than the budget are refused before
// anything of their size is allocated, with a message naming the file, the size and the budget; the budget is
// an argument that can be raised. Peak memory is read from getrusage: ctest runs every test in its own process.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>

#include "core/image/exr.h"
#include "core/image/image_io.h"
#include "core/image/image_limits.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"
#include "tests/image/patterns.h"
#include "tests/image/test_support.h"
#include "tests/support/png_bomb.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::test_folder;

std::filesystem::path hostile(const char* name) {
  return std::filesystem::path(URUSHI_FIXTURES) / "hostile" / name;
}

// The process's peak resident memory so far, in MB.
long peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

// Far below what any of the hostile headers asks for (1 GB and up), far above what the test itself needs.
constexpr long kTestPeakMb = 256;

TEST(PixelBudget, MessageNamesFileSizeAndBudget) {
  EXPECT_TRUE(check_pixel_budget("a.png", 8192, 8192).ok());  // exactly 2^26
  Status over = check_pixel_budget("a.png", 8193, 8192);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().message, "a.png: 8193x8192 pixels (67.1 MP) is over the budget of 67.1 MP");
  EXPECT_TRUE(check_pixel_budget("a.png", 16384, 16384, std::int64_t{1} << 28).ok());
}

TEST(PixelBudget, PngBombIsRefusedBeforeInflating) {
  const auto path = test_folder() / "bomb.png";
  ASSERT_TRUE(testing::write_png_bomb(path, 16384, 14000));
  EXPECT_LT(std::filesystem::file_size(path), 1'000'000u);
  for (auto read : {+[](const std::filesystem::path& p) { return read_png16(p).ok(); },
                    +[](const std::filesystem::path& p) { return read_png(p).ok(); },
                    +[](const std::filesystem::path& p) { return read_image_float(p).ok(); }}) {
    EXPECT_FALSE(read(path));
  }
  auto image = read_png16(path);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_EQ(image.error().message, path.string() + ": 16384x14000 pixels (229.4 MP) is over the budget of 67.1 MP");
  EXPECT_LT(peak_rss_mb(), kTestPeakMb);
}

TEST(PixelBudget, JpegClaimingGigabytesIsRefusedBeforeLibjpegAllocates) {
  const auto path = hostile("jpeg-16000x16000.jpg");
  ASSERT_EQ(std::filesystem::file_size(path), 800u);
  auto image = read_jpeg(path);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_EQ(image.error().message, path.string() + ": 16000x16000 pixels (256.0 MP) is over the budget of 67.1 MP");
  EXPECT_FALSE(read_image_rgba8(path).ok());
  EXPECT_LT(peak_rss_mb(), kTestPeakMb);
}

TEST(PixelBudget, ExrDisplayWindowCountsNotOnlyTheDataWindow) {
  const auto path = hostile("exr-display-32768.exr");  // a 4x4 data window in a 32768x32768 display window
  auto image = read_exr(path);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_EQ(image.error().message,
            path.string() + ": display window of 32768x32768 pixels (1073.7 MP) is over the budget of 67.1 MP");
  EXPECT_FALSE(read_image_float(path).ok());
  EXPECT_LT(peak_rss_mb(), kTestPeakMb);
}

TEST(PixelBudget, ExrDataWindowIsChecked) {
  const auto path = testing::fixture("radiance.exr");  // 4x4
  auto image = read_exr(path, 15);
  ASSERT_TRUE(fails_naming(image, path));
  EXPECT_EQ(image.error().message,
            path.string() + ": data window of 4x4 pixels (1.6e-05 MP) is over the budget of 1.5e-05 MP");
  EXPECT_TRUE(read_exr(path, 16).ok());
}

TEST(PixelBudget, RaisingTheBudgetAdmitsTheFile) {
  const auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "small.png", fixtures::checker_pattern()).ok());
  auto small = read_png(folder / "small.png");
  ASSERT_TRUE(small.ok());
  const long long pixels = static_cast<long long>(small->width()) * small->height();
  EXPECT_FALSE(read_png(folder / "small.png", pixels - 1).ok());
  EXPECT_FALSE(read_png16(folder / "small.png", pixels - 1).ok());
  EXPECT_FALSE(read_image_rgba8(folder / "small.png", pixels - 1).ok());
  EXPECT_TRUE(read_png(folder / "small.png", pixels).ok());
  EXPECT_FALSE(read_jpeg(testing::fixture("gradient.jpg"), 255).ok());  // 16x16
  EXPECT_TRUE(read_jpeg(testing::fixture("gradient.jpg"), 256).ok());
}

}  // namespace
}  // namespace urushi
