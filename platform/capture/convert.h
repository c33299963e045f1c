// Camera frames to RGBA8 (issue 6): the three pixel formats UVC and ISP cameras hand out — YUYV (4:2:2,
// packed), NV12 (4:2:0, a luma plane then interleaved CbCr) and MJPEG — turned into sRGB-encoded RGBA with
// the colorimetry the driver reports. Y'CbCr is already gamma-encoded, so the matrix alone gives R'G'B',
// which we store as sRGB codes (the transfer curves of BT.601/709 and sRGB differ too little to matter for
// a curator's bracket, which is linearised later by the camera response of core/hdr).
//
// The YUV paths work in 16-bit fixed point on whole rows, with no branches in the loop but the final clamp,
// so g++ vectorises them with plain SSE2/NEON (no -march). Their result is within 1 code of the float
// formula (tests/capture/convert_test.cpp checks every Y, Cb, Cr). MJPEG goes through libjpeg-turbo (its
// SIMD IDCT and colour conversion), straight into the RGBA rows; JPEG's own colorimetry (JFIF: BT.601,
// full range) applies whatever the driver says.
//
// The encoders (RGBA8 → YUYV/NV12/MJPEG) are the inverse, for the emulated V4L2 device and the benchmark.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"

namespace urushi::capture {

enum class YcbcrMatrix { kBt601, kBt709 };

struct Colorimetry {
  YcbcrMatrix matrix = YcbcrMatrix::kBt601;
  bool full_range = false;  // false: limited ("video") range, Y' 16–235, Cb/Cr 16–240
};

// `out` must already have the frame's size (width even; height even for NV12). Strides are in bytes.
void yuyv_to_rgba(const std::uint8_t* yuyv, std::size_t stride, Colorimetry colorimetry, ImageRgba8& out);
void nv12_to_rgba(const std::uint8_t* luma, std::size_t luma_stride, const std::uint8_t* chroma,
                  std::size_t chroma_stride, Colorimetry colorimetry, ImageRgba8& out);
// Decodes into `out` (resized to the picture); errors say what is wrong with the data, with no file name:
// the caller knows which device it came from.
Status mjpeg_to_rgba(std::span<const std::uint8_t> jpeg, ImageRgba8& out);

// The float formula the fast paths are held to: one pixel's R'G'B' codes before rounding and clamping.
struct RgbF {
  float r, g, b;
};
RgbF ycbcr_to_rgb_reference(int y, int cb, int cr, Colorimetry colorimetry);

std::vector<std::uint8_t> rgba_to_yuyv(const ImageRgba8& image, Colorimetry colorimetry);
std::vector<std::uint8_t> rgba_to_nv12(const ImageRgba8& image, Colorimetry colorimetry);
Result<std::vector<std::uint8_t>> rgba_to_mjpeg(const ImageRgba8& image, int quality);

}  // namespace urushi::capture
