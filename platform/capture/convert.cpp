#include "platform/capture/convert.h"

#include <csetjmp>
#include <cstdio>
// jpeglib.h needs FILE and size_t declared first.
#include <jerror.h>
#include <jpeglib.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/image/jpeg.h"

namespace urushi::capture {
namespace {

// Kr and Kb of ITU-R BT.601 and BT.709; the rest of each matrix follows from them.
struct LumaWeights {
  double kr, kb;
};
LumaWeights weights(YcbcrMatrix matrix) {
  return matrix == YcbcrMatrix::kBt709 ? LumaWeights{0.2126, 0.0722} : LumaWeights{0.299, 0.114};
}

// R' = s_y (Y' - y0) + cr_r C'r,  G' = s_y (Y' - y0) - cb_g C'b - cr_g C'r,  B' = s_y (Y' - y0) + cb_b C'b,
// with C' = C - 128 and the range's scales folded into the coefficients.
struct Matrix {
  double y_offset, y_scale, cr_r, cb_g, cr_g, cb_b;
};
Matrix matrix_of(Colorimetry c) {
  const LumaWeights w = weights(c.matrix);
  const double kg = 1 - w.kr - w.kb;
  const double y_scale = c.full_range ? 1.0 : 255.0 / 219.0;
  const double c_scale = c.full_range ? 1.0 : 255.0 / 224.0;
  return {c.full_range ? 0.0 : 16.0,
          y_scale,
          2 * (1 - w.kr) * c_scale,
          2 * w.kb * (1 - w.kb) / kg * c_scale,
          2 * w.kr * (1 - w.kr) / kg * c_scale,
          2 * (1 - w.kb) * c_scale};
}

// 16 fractional bits: the coefficients' rounding then moves a result by well under 1/100 of a code, and
// the largest sum (255 · 1.17 + 128 · 2.1 in 16.16) stays far inside int32.
constexpr int kFractionBits = 16;
struct FixedMatrix {
  std::int32_t y_offset, y_scale, cr_r, cb_g, cr_g, cb_b;
};
FixedMatrix fixed(Colorimetry c) {
  const Matrix m = matrix_of(c);
  auto q = [](double v) { return static_cast<std::int32_t>(std::lround(v * (1 << kFractionBits))); };
  return {static_cast<std::int32_t>(m.y_offset), q(m.y_scale), q(m.cr_r), q(m.cb_g), q(m.cr_g), q(m.cb_b)};
}

inline std::uint8_t clamp_code(std::int32_t fixed_value) {
  const std::int32_t v = (fixed_value + (1 << (kFractionBits - 1))) >> kFractionBits;
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// One row of pixels sharing chroma in pairs: y holds 2n luma samples, cb/cr n each (with a stride, so the
// same loop reads YUYV's interleaved bytes and NV12's CbCr pairs). Kept free of branches and aliasing
// (__restrict) so the compiler can vectorise it.
inline void convert_pairs(int pairs, const std::uint8_t* __restrict y, int y_step, const std::uint8_t* __restrict cb,
                          const std::uint8_t* __restrict cr, int c_step, const FixedMatrix& m, Rgba8* __restrict out) {
  for (int i = 0; i < pairs; ++i) {
    const std::int32_t u = cb[i * c_step] - 128;
    const std::int32_t v = cr[i * c_step] - 128;
    const std::int32_t r_add = m.cr_r * v;
    const std::int32_t g_add = -m.cb_g * u - m.cr_g * v;
    const std::int32_t b_add = m.cb_b * u;
    const std::int32_t l0 = (y[2 * i * y_step] - m.y_offset) * m.y_scale;
    const std::int32_t l1 = (y[(2 * i + 1) * y_step] - m.y_offset) * m.y_scale;
    out[2 * i] = {clamp_code(l0 + r_add), clamp_code(l0 + g_add), clamp_code(l0 + b_add), 255};
    out[2 * i + 1] = {clamp_code(l1 + r_add), clamp_code(l1 + g_add), clamp_code(l1 + b_add), 255};
  }
}

}  // namespace

RgbF ycbcr_to_rgb_reference(int y, int cb, int cr, Colorimetry colorimetry) {
  const Matrix m = matrix_of(colorimetry);
  const double l = (y - m.y_offset) * m.y_scale;
  const double u = cb - 128.0, v = cr - 128.0;
  return {static_cast<float>(l + m.cr_r * v), static_cast<float>(l - m.cb_g * u - m.cr_g * v),
          static_cast<float>(l + m.cb_b * u)};
}

void yuyv_to_rgba(const std::uint8_t* yuyv, std::size_t stride, Colorimetry colorimetry, ImageRgba8& out) {
  assert(out.width() % 2 == 0);
  const FixedMatrix m = fixed(colorimetry);
  for (int row = 0; row < out.height(); ++row) {
    const std::uint8_t* p = yuyv + row * stride;
    convert_pairs(out.width() / 2, p, 2, p + 1, p + 3, 4, m, out.row(row).data());
  }
}

void nv12_to_rgba(const std::uint8_t* luma, std::size_t luma_stride, const std::uint8_t* chroma,
                  std::size_t chroma_stride, Colorimetry colorimetry, ImageRgba8& out) {
  assert(out.width() % 2 == 0 && out.height() % 2 == 0);
  const FixedMatrix m = fixed(colorimetry);
  for (int row = 0; row < out.height(); ++row) {
    const std::uint8_t* c = chroma + (row / 2) * chroma_stride;
    convert_pairs(out.width() / 2, luma + row * luma_stride, 1, c, c + 1, 2, m, out.row(row).data());
  }
}

// --- MJPEG ---------------------------------------------------------------------------------------------

namespace {

// For the encoder: libjpeg's default error handling prints and exit()s; ours longjmps back with the message.
struct JpegErrors {
  jpeg_error_mgr manager;  // first: libjpeg hands the callbacks a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

[[noreturn]] void jpeg_fail(j_common_ptr cinfo) {
  auto& errors = *reinterpret_cast<JpegErrors*>(cinfo->err);
  (*errors.manager.format_message)(cinfo, errors.message);
  std::longjmp(errors.jump, 1);
}
void jpeg_message(j_common_ptr cinfo, int level) {
  if (level < 0) jpeg_fail(cinfo);
}

// encode() calls setjmp and creates no C++ objects, so the longjmp skips no destructor.
bool encode(jpeg_compress_struct& cinfo, JpegErrors& errors, const ImageRgba8& image, int quality,
            unsigned char** buffer, unsigned long* size) {
  if (setjmp(errors.jump)) return false;
  jpeg_mem_dest(&cinfo, buffer, size);
  cinfo.image_width = static_cast<JDIMENSION>(image.width());
  cinfo.image_height = static_cast<JDIMENSION>(image.height());
  cinfo.input_components = 4;
  cinfo.in_color_space = JCS_EXT_RGBA;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    auto row =
        const_cast<JSAMPROW>(reinterpret_cast<const JSAMPLE*>(image.row(static_cast<int>(cinfo.next_scanline)).data()));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  return true;
}

}  // namespace

// Decoded by core/image's JPEG reader: the same libjpeg-turbo path, error handling and size checks as JPEG
// files. (UVC cameras often leave the Huffman tables out of their frames; libjpeg-turbo then uses the standard
// ones.)
Status mjpeg_to_rgba(std::span<const std::uint8_t> jpeg, ImageRgba8& out) {
  return decode_jpeg(std::as_bytes(jpeg), "MJPEG frame", out);
}

// --- Encoders, for the emulated device and the benchmark ----------------------------------------------

namespace {
struct YcbcrF {
  double y, cb, cr;
};
// The inverse of Matrix: codes in 0–255 → Y'CbCr codes (unrounded).
YcbcrF rgb_to_ycbcr(const Rgba8& p, Colorimetry c) {
  const LumaWeights w = weights(c.matrix);
  const double kg = 1 - w.kr - w.kb;
  const double l = w.kr * p.r + kg * p.g + w.kb * p.b;
  const double pb = (p.b - l) / (2 * (1 - w.kb)), pr = (p.r - l) / (2 * (1 - w.kr));
  if (c.full_range) return {l, 128 + pb, 128 + pr};
  return {16 + l * 219.0 / 255.0, 128 + pb * 224.0 / 255.0, 128 + pr * 224.0 / 255.0};
}
std::uint8_t code(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}
}  // namespace

std::vector<std::uint8_t> rgba_to_yuyv(const ImageRgba8& image, Colorimetry colorimetry) {
  std::vector<std::uint8_t> out(std::size_t(image.width()) * image.height() * 2);
  std::size_t i = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x + 1 < image.width(); x += 2) {
      const YcbcrF a = rgb_to_ycbcr(image.at(x, y), colorimetry), b = rgb_to_ycbcr(image.at(x + 1, y), colorimetry);
      out[i++] = code(a.y);
      out[i++] = code((a.cb + b.cb) / 2);
      out[i++] = code(b.y);
      out[i++] = code((a.cr + b.cr) / 2);
    }
  return out;
}

std::vector<std::uint8_t> rgba_to_nv12(const ImageRgba8& image, Colorimetry colorimetry) {
  const std::size_t w = image.width(), h = image.height();
  std::vector<std::uint8_t> out(w * h + w * (h / 2));
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) out[y * w + x] = code(rgb_to_ycbcr(image.at(int(x), int(y)), colorimetry).y);
  for (std::size_t y = 0; y + 1 < h; y += 2)
    for (std::size_t x = 0; x + 1 < w; x += 2) {
      double cb = 0, cr = 0;
      for (int k = 0; k < 4; ++k) {
        const YcbcrF c = rgb_to_ycbcr(image.at(int(x + k % 2), int(y + k / 2)), colorimetry);
        cb += c.cb / 4;
        cr += c.cr / 4;
      }
      out[w * h + (y / 2) * w + x] = code(cb);
      out[w * h + (y / 2) * w + x + 1] = code(cr);
    }
  return out;
}

Result<std::vector<std::uint8_t>> rgba_to_mjpeg(const ImageRgba8& image, int quality) {
  JpegErrors errors;
  jpeg_compress_struct cinfo;
  std::memset(&cinfo, 0, sizeof cinfo);
  cinfo.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_fail;
  errors.manager.emit_message = jpeg_message;
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = encode(cinfo, errors, image, quality, &buffer, &size);
  jpeg_destroy_compress(&cinfo);
  std::vector<std::uint8_t> bytes;
  if (ok) bytes.assign(buffer, buffer + size);
  std::free(buffer);
  if (!ok) return Error{std::string("cannot encode MJPEG: ") + errors.message};
  return bytes;
}

}  // namespace urushi::capture
