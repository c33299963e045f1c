#include "core/exhibit/image_header.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "core/base/read_file.h"

namespace urushi {
namespace {

class Bytes {
 public:
  explicit Bytes(InputFile file) : file_(std::move(file)) {}
  // False at the end of the file.
  bool read(std::uint8_t* out, std::size_t count) { return std::fread(out, 1, count, file_.get()) == count; }
  bool skip(std::size_t count) { return std::fseek(file_.get(), static_cast<long>(count), SEEK_CUR) == 0; }

 private:
  InputFile file_;
};

std::uint32_t big_endian(const std::uint8_t* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = v << 8 | p[i];
  return v;
}

Result<glm::ivec2> png_size(Bytes& in, const std::string& where) {
  // Signature (8 bytes, already matched on its first two), then IHDR: length, "IHDR", width, height.
  std::array<std::uint8_t, 22> h{};
  if (!in.read(h.data(), h.size())) return error_at(where, "truncated PNG header");
  static constexpr std::array<std::uint8_t, 6> kRest = {0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A};
  for (std::size_t i = 0; i < kRest.size(); ++i)
    if (h[i] != kRest[i]) return error_at(where, "not a PNG or JPEG file");
  if (h[10] != 'I' || h[11] != 'H' || h[12] != 'D' || h[13] != 'R')
    return error_at(where, "corrupt PNG: the first chunk is not IHDR");
  const std::uint32_t w = big_endian(&h[14], 4), h2 = big_endian(&h[18], 4);
  if (w == 0 || h2 == 0 || w > 0x7fffffffu || h2 > 0x7fffffffu) return error_at(where, "corrupt PNG: bad size");
  return glm::ivec2(static_cast<int>(w), static_cast<int>(h2));
}

bool is_start_of_frame(std::uint8_t marker) {
  // SOF0–SOF15 except DHT (C4), JPG (C8) and DAC (CC), which share the range.
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

Result<glm::ivec2> jpeg_size(Bytes& in, const std::string& where) {
  const Error truncated = error_at(where, "truncated JPEG: no frame header");
  for (int segments = 0; segments < 1000; ++segments) {
    std::uint8_t b = 0;
    if (!in.read(&b, 1)) return truncated;
    if (b != 0xFF) return error_at(where, "corrupt JPEG: expected a marker");
    std::uint8_t marker = 0xFF;
    while (marker == 0xFF)  // fill bytes
      if (!in.read(&marker, 1)) return truncated;
    if (marker == 0xD9 || marker == 0xDA) return error_at(where, "corrupt JPEG: image data before any frame header");
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length field
    std::array<std::uint8_t, 2> length{};
    if (!in.read(length.data(), 2)) return truncated;
    const std::uint32_t size = big_endian(length.data(), 2);
    if (size < 2) return error_at(where, "corrupt JPEG: bad segment length");
    if (is_start_of_frame(marker)) {
      std::array<std::uint8_t, 5> f{};  // precision, height, width
      if (size < 7 || !in.read(f.data(), f.size())) return truncated;
      const int height = static_cast<int>(big_endian(&f[1], 2)), width = static_cast<int>(big_endian(&f[3], 2));
      // Height 0 means "given later by a DNL marker", which no camera or editor writes and libjpeg refuses.
      if (width == 0 || height == 0) return error_at(where, "corrupt JPEG: zero image size");
      return glm::ivec2(width, height);
    }
    if (!in.skip(size - 2)) return truncated;
  }
  return error_at(where, "corrupt JPEG: no frame header in the first 1000 segments");
}

}  // namespace

Result<glm::ivec2> read_image_size(const std::filesystem::path& path) {
  const std::string where = path.string();
  if (Status s = check_input_file(path); !s) return s.error();
  Result<InputFile> file = open_input_file(path);  // looked at again once open, so a FIFO never blocks it
  if (!file) return file.error();
  Bytes in(std::move(*file));
  std::array<std::uint8_t, 2> magic{};
  if (!in.read(magic.data(), 2)) return error_at(where, "not a PNG or JPEG file (too short)");
  if (magic[0] == 0x89 && magic[1] == 'P') return png_size(in, where);
  if (magic[0] == 0xFF && magic[1] == 0xD8) return jpeg_size(in, where);
  return error_at(where, "not a PNG or JPEG file");
}

}  // namespace urushi
