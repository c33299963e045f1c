#include "core/hdr/linearise.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/base/read_file.h"
#include "core/image/colour.h"
#include "core/image/image_io.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"

namespace urushi {
namespace {

// Code → linear value for every code of the depth, so a picture costs one lookup per channel.
std::vector<float> table(int levels, const TransferCurve& t) {
  if (levels == 256 && t.srgb)
    return {srgb8_to_linear_table().begin(), srgb8_to_linear_table().end()};  // the exact one
  std::vector<float> out(levels);
  for (int k = 0; k < levels; ++k) {
    const double v = static_cast<double>(k) / (levels - 1);
    out[k] =
        t.srgb ? srgb_to_linear(static_cast<float>(v)) : static_cast<float>(std::pow(v, static_cast<double>(t.gamma)));
  }
  return out;
}

template <class Pixel>
ImageRgbaF apply(const Image<Pixel>& image, int levels, const TransferCurve& t) {
  const std::vector<float> lut = table(levels, t);
  const float alpha = 1.0f / static_cast<float>(levels - 1);
  ImageRgbaF out(image.width(), image.height());
  auto dst = out.pixels();
  auto src = image.pixels();
  for (std::size_t i = 0; i < src.size(); ++i)
    dst[i] = RgbaF{lut[src[i].r], lut[src[i].g], lut[src[i].b], static_cast<float>(src[i].a) * alpha};
  return out;
}

}  // namespace

Result<TransferCurve> parse_transfer_curve(const std::string& where, const std::string& text) {
  if (text == "srgb" || text == "sRGB") return TransferCurve{};
  float g = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, g);
  if (ec != std::errc() || ptr != end || !(g > 0) || g > 10)
    return error_at(where, "expects 'srgb' or a gamma from 0 to 10 (e.g. 2.2), got '" + text + "'");
  return TransferCurve{false, g};
}

ImageRgbaF apply_transfer(const ImageRgba8& image, const TransferCurve& transfer) {
  return apply(image, 256, transfer);
}
ImageRgbaF apply_transfer(const ImageRgba16& image, const TransferCurve& transfer) {
  return apply(image, 65536, transfer);
}

Result<ImageRgbaF> read_linearised(const std::filesystem::path& path, const TransferCurve& transfer,
                                   std::int64_t max_pixels) {
  auto format = detect_image_format(path);
  if (!format) return format.error();
  if (*format == ImageFormat::OpenExr) return error_at(path.string(), "an OpenEXR file is linear already");
  if (*format == ImageFormat::Jpeg) {
    auto image = read_jpeg(path, max_pixels);
    if (!image) return image.error();
    return apply_transfer(*image, transfer);
  }
  // The IHDR bit depth: 8-bit files go through the 256-entry table, 16-bit ones keep every bit.
  Result<std::vector<std::byte>> header = read_input_prefix(path, 25);
  const bool sixteen = header && header->size() >= 25 && (*header)[24] == std::byte{16};
  if (sixteen) {
    auto image = read_png16(path, max_pixels);
    if (!image) return image.error();
    return apply_transfer(*image, transfer);
  }
  auto image = read_png(path, max_pixels);
  if (!image) return image.error();
  return apply_transfer(*image, transfer);
}

}  // namespace urushi
