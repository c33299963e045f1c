// The fast YUV conversions against the float formula, for every Y', Cb, Cr code and both matrices and ranges;
// MJPEG through libjpeg-turbo against the picture it was encoded from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/image/png.h"
#include "platform/capture/convert.h"

namespace urushi::capture {
namespace {

const Colorimetry kAll[] = {{YcbcrMatrix::kBt601, false},
                            {YcbcrMatrix::kBt601, true},
                            {YcbcrMatrix::kBt709, false},
                            {YcbcrMatrix::kBt709, true}};

int reference_code(float v) {
  return static_cast<int>(std::lround(std::clamp(v, 0.0f, 255.0f)));
}

TEST(Convert, YuyvIsWithinOneCodeOfTheFloatFormulaForEveryCode) {
  for (const Colorimetry c : kAll) {
    // One row per (Cb, Cr) pair holds all 256 luma codes, so every (Y', Cb, Cr) is converted once.
    ImageRgba8 out(256, 256);
    std::vector<std::uint8_t> yuyv(256 * 2 * 256);
    int worst = 0;
    for (int cb = 0; cb < 256; ++cb) {
      for (int cr = 0; cr < 256; ++cr)
        for (int y = 0; y < 256; y += 2) {
          std::uint8_t* p = &yuyv[(cr * 256 + y) * 2];
          p[0] = std::uint8_t(y), p[1] = std::uint8_t(cb), p[2] = std::uint8_t(y + 1), p[3] = std::uint8_t(cr);
        }
      yuyv_to_rgba(yuyv.data(), 512, c, out);
      for (int cr = 0; cr < 256; ++cr)
        for (int y = 0; y < 256; ++y) {
          const RgbF f = ycbcr_to_rgb_reference(y, cb, cr, c);
          const Rgba8 got = out.at(y, cr);
          worst = std::max({worst, std::abs(got.r - reference_code(f.r)), std::abs(got.g - reference_code(f.g)),
                            std::abs(got.b - reference_code(f.b))});
          ASSERT_EQ(got.a, 255);
        }
    }
    EXPECT_LE(worst, 1) << "matrix " << int(c.matrix) << " full " << c.full_range;
  }
}

TEST(Convert, Nv12SharesChromaOverTwoByTwoAndMatchesTheFormula) {
  const Colorimetry c{YcbcrMatrix::kBt709, false};
  const int w = 8, h = 4;
  std::vector<std::uint8_t> nv12(w * h * 3 / 2);
  for (int i = 0; i < w * h; ++i) nv12[i] = std::uint8_t(16 + i * 6);
  for (int i = 0; i < w * h / 2; ++i) nv12[w * h + i] = std::uint8_t(40 + i * 11);
  ImageRgba8 out(w, h);
  nv12_to_rgba(nv12.data(), w, nv12.data() + w * h, w, c, out);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int cb = nv12[w * h + (y / 2) * w + (x / 2) * 2], cr = nv12[w * h + (y / 2) * w + (x / 2) * 2 + 1];
      const RgbF f = ycbcr_to_rgb_reference(nv12[y * w + x], cb, cr, c);
      EXPECT_NEAR(out.at(x, y).r, reference_code(f.r), 1);
      EXPECT_NEAR(out.at(x, y).g, reference_code(f.g), 1);
      EXPECT_NEAR(out.at(x, y).b, reference_code(f.b), 1);
    }
}

TEST(Convert, LimitedRangeBlackAndWhiteAreZeroAnd255) {
  std::vector<std::uint8_t> yuyv = {16, 128, 235, 128};
  ImageRgba8 out(2, 1);
  yuyv_to_rgba(yuyv.data(), 4, {YcbcrMatrix::kBt601, false}, out);
  EXPECT_EQ(out.at(0, 0), (Rgba8{0, 0, 0, 255}));
  EXPECT_EQ(out.at(1, 0), (Rgba8{255, 255, 255, 255}));
}

TEST(Convert, MjpegRoundTripsTheFixtureAndRefusesBrokenData) {
  auto scene = read_png(URUSHI_FIXTURES "/capture/v4l2/scene.png");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto jpeg = rgba_to_mjpeg(*scene, 95);
  ASSERT_TRUE(jpeg.ok());
  ImageRgba8 out;
  ASSERT_TRUE(mjpeg_to_rgba(*jpeg, out).ok());
  ASSERT_EQ(out.width(), scene->width());
  double total = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Rgba8 a = out.pixels()[i], b = scene->pixels()[i];
    total += std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
  }
  EXPECT_LT(total / (3.0 * out.size()), 3.0);
  std::vector<std::uint8_t> cut(jpeg->begin(), jpeg->begin() + jpeg->size() / 2);
  Status broken = mjpeg_to_rgba(cut, out);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().message.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace urushi::capture
