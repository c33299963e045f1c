#include "core/makie/photo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/image/colour.h"
#include "core/image/exr.h"
#include "core/image/image_io.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"

namespace urushi {

ImageRgbaF linearise(const ImageRgba16& codes, const TransferCurve& transfer) {
  ImageRgbaF out = apply_transfer(codes, transfer);
  const Rgba16* in = codes.data();
  RgbaF* o = out.data();
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const Rgba16 c = in[i];
    const bool clipped = c.r == 65535 || c.g == 65535 || c.b == 65535 || c.a == 0;
    o[i].a = clipped ? 0.0f : 1.0f;
  }
  return out;
}

Result<ImageRgbaF> read_linear_photo(const std::filesystem::path& path, const TransferCurve& transfer,
                                     std::int64_t max_pixels) {
  auto format = detect_image_format(path);
  if (!format) return format.error();
  if (*format == ImageFormat::OpenExr) {
    auto image = read_exr(path, max_pixels);
    if (!image) return image.error();
    for (RgbaF& p : image->pixels()) {
      const bool finite = std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
      if (!finite || p.r < 0 || p.g < 0 || p.b < 0) {
        p.r = std::isfinite(p.r) ? std::max(p.r, 0.0f) : 0.0f;
        p.g = std::isfinite(p.g) ? std::max(p.g, 0.0f) : 0.0f;
        p.b = std::isfinite(p.b) ? std::max(p.b, 0.0f) : 0.0f;
        p.a = 0.0f;
      }
    }
    return image;
  }
  if (*format == ImageFormat::Png) {
    auto codes = read_png16(path, max_pixels);
    if (!codes) return codes.error();
    return linearise(*codes, transfer);
  }
  auto jpeg = read_jpeg(path, max_pixels);
  if (!jpeg) return jpeg.error();
  ImageRgba16 codes(jpeg->width(), jpeg->height());
  for (std::size_t i = 0; i < jpeg->size(); ++i) {
    const Rgba8 c = jpeg->data()[i];
    codes.data()[i] = {static_cast<std::uint16_t>(c.r * 257), static_cast<std::uint16_t>(c.g * 257),
                       static_cast<std::uint16_t>(c.b * 257), static_cast<std::uint16_t>(c.a * 257)};
  }
  return linearise(codes, transfer);
}

Result<glm::vec3> robust_mean(const ImageRgbaF& image, const std::optional<PixelRect>& rect, const std::string& where) {
  const PixelRect r = rect.value_or(PixelRect{0, 0, image.width(), image.height()});
  if (r.width < 1 || r.height < 1 || r.x < 0 || r.y < 0 || static_cast<long long>(r.x) + r.width > image.width() ||
      static_cast<long long>(r.y) + r.height > image.height())
    return error_at(where, "rectangle " + std::to_string(r.x) + "," + std::to_string(r.y) + "," +
                               std::to_string(r.width) + "," + std::to_string(r.height) + " is not inside the " +
                               std::to_string(image.width()) + "x" + std::to_string(image.height()) + " picture");
  std::vector<float> channel[3];
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const RgbaF p = image.at(x, y);
      if (!(p.a > 0.0f)) continue;
      channel[0].push_back(p.r);
      channel[1].push_back(p.g);
      channel[2].push_back(p.b);
    }
  const std::size_t n = channel[0].size();
  if (n < static_cast<std::size_t>(kMinSamplePixels))
    return error_at(where, "only " + std::to_string(n) + " usable pixels (unclipped, unflagged); at least " +
                               std::to_string(kMinSamplePixels) + " are needed");
  glm::vec3 mean;
  for (int c = 0; c < 3; ++c) {
    std::vector<float>& v = channel[c];
    std::sort(v.begin(), v.end());
    // The middle half: drop floor(n/4) values at each end.
    const std::size_t drop = n / 4;
    double sum = 0;
    for (std::size_t i = drop; i < n - drop; ++i) sum += v[i];
    mean[c] = static_cast<float>(sum / static_cast<double>(n - 2 * drop));
  }
  return mean;
}

}  // namespace urushi
