// A PNG decompression bomb for the tests of the pixel budget: a valid 8-bit RGBA file whose every row is
// zeros, so that deflate squeezes it near its 1032:1 limit (16384 x 14000 pixels, 917 MB of pixels, in 0.89 MB).
// It holds its pixels honestly, so the PNG reader's "file too short" test passes it and only the budget stops
// it. Written with zlib directly, streaming the rows, so making it allocates no more than one row. Link zlib.
#pragma once

#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace urushi::testing {

namespace png_bomb_detail {

// Big-endian, as PNG stores its numbers. Written into a buffer of known size rather than pushed onto a vector:
// GCC 12 for aarch64 mistakes the growth of a small vector for an overflow (-Wstringop-overflow).
inline void store_u32(unsigned char* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<unsigned char>(v >> (24 - 8 * i));
}

inline void write_chunk(std::ofstream& file, const char* type, const std::vector<unsigned char>& data) {
  std::vector<unsigned char> chunk(4 + 4 + data.size() + 4);
  store_u32(chunk.data(), static_cast<std::uint32_t>(data.size()));
  std::memcpy(chunk.data() + 4, type, 4);
  if (!data.empty()) std::memcpy(chunk.data() + 8, data.data(), data.size());
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), chunk.data() + 4, static_cast<uInt>(4 + data.size()));
  store_u32(chunk.data() + 8 + data.size(), static_cast<std::uint32_t>(crc));
  file.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
}

}  // namespace png_bomb_detail

// False if the file could not be written.
inline bool write_png_bomb(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height) {
  using namespace png_bomb_detail;
  std::ofstream file(path, std::ios::binary);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  file.write(reinterpret_cast<const char*>(signature), 8);
  std::vector<unsigned char> header(13, 0);
  store_u32(header.data(), width);
  store_u32(header.data() + 4, height);
  header[8] = 8;  // bits; then RGBA, deflate, adaptive filters, not interlaced
  header[9] = 6;
  write_chunk(file, "IHDR", header);

  z_stream z{};
  if (deflateInit(&z, Z_BEST_COMPRESSION) != Z_OK) return false;
  const std::vector<unsigned char> row(std::size_t{width} * 4 + 1, 0);  // filter byte 0, then the pixels
  std::vector<unsigned char> compressed;
  std::array<unsigned char, 1 << 16> buffer;
  for (std::uint32_t y = 0; y <= height; ++y) {
    const bool last = y == height;
    z.next_in = const_cast<unsigned char*>(row.data());
    z.avail_in = last ? 0 : static_cast<uInt>(row.size());
    do {
      z.next_out = buffer.data();
      z.avail_out = buffer.size();
      deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
      compressed.insert(compressed.end(), buffer.data(), buffer.data() + (buffer.size() - z.avail_out));
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  write_chunk(file, "IDAT", compressed);
  write_chunk(file, "IEND", {});
  return static_cast<bool>(file);
}

}  // namespace urushi::testing
