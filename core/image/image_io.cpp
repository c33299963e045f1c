#include "core/image/image_io.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "core/image/colour.h"
#include "core/image/exr.h"
#include "core/image/file_input.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"

namespace urushi {
namespace {

bool starts_with(const std::vector<std::byte>& head, std::initializer_list<unsigned char> magic) {
  return head.size() >= magic.size() && std::memcmp(head.data(), std::data(magic), magic.size()) == 0;
}

ImageRgbaF png16_to_float(const ImageRgba16& image) {
  ImageRgbaF out(image.width(), image.height());
  auto in = image.pixels();
  auto dst = out.pixels();
  auto unit = [](std::uint16_t v) { return static_cast<float>(v) / 65535.0f; };
  for (std::size_t i = 0; i < in.size(); ++i) {
    dst[i] = {unit(in[i].r), unit(in[i].g), unit(in[i].b), unit(in[i].a)};
  }
  return out;
}

}  // namespace

Result<ImageFormat> detect_image_format(const std::filesystem::path& path) {
  auto head = read_input_head(path, 8);
  if (!head.ok()) return head.error();
  if (starts_with(*head, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return ImageFormat::Png;
  if (starts_with(*head, {0xFF, 0xD8, 0xFF})) return ImageFormat::Jpeg;
  if (starts_with(*head, {0x76, 0x2f, 0x31, 0x01})) return ImageFormat::OpenExr;
  return error_at(path.string(), "not a PNG, JPEG or OpenEXR file");
}

Result<ImageRgba8> read_image_rgba8(const std::filesystem::path& path, std::int64_t max_pixels) {
  auto format = detect_image_format(path);
  if (!format.ok()) return format.error();
  switch (*format) {
    case ImageFormat::Png:
      return read_png(path, max_pixels);
    case ImageFormat::Jpeg:
      return read_jpeg(path, max_pixels);
    case ImageFormat::OpenExr:
      break;
  }
  return error_at(path.string(), "is an OpenEXR (floating-point) image; it cannot be read as 8-bit");
}

Result<ImageRgbaF> read_image_float(const std::filesystem::path& path, std::int64_t max_pixels) {
  auto format = detect_image_format(path);
  if (!format.ok()) return format.error();
  switch (*format) {
    case ImageFormat::Png: {
      auto image = read_png16(path, max_pixels);
      if (!image.ok()) return image.error();
      return png16_to_float(*image);
    }
    case ImageFormat::Jpeg: {
      auto image = read_jpeg(path, max_pixels);
      if (!image.ok()) return image.error();
      return to_float(*image);
    }
    case ImageFormat::OpenExr:
      break;
  }
  return read_exr(path, max_pixels);
}

Status write_image(const std::filesystem::path& path, const ImageRgba8& image) {
  std::string extension = path.extension().string();
  std::string lower = extension;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == ".png") return write_png(path, image);
  if (extension.empty()) {
    return error_at(path.string(), "no file extension; cannot choose an image format (use .png)");
  }
  return error_at(path.string(), "cannot write '" + extension + "' images (only .png)");
}

}  // namespace urushi
