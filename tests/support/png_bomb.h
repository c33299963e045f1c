// A PNG decompression bomb for the tests of the pixel budget: a valid 8-bit RGBA file whose every row is
// zeros, so that deflate squeezes it near its 1032:1 limit (16384 x 14000 pixels, 917 MB of pixels, in 0.89 MB).
// It holds its pixels honestly, so the PNG reader's "file too short" test passes it and only the budget stops
// it. Written with zlib directly, streaming the rows, so making it allocates no more than one row. Link zlib.
#pragma once

#include <zlib.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace urushi::testing {

namespace png_bomb_detail {

inline void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

inline void write_chunk(std::ofstream& file, const char* type, const std::vector<unsigned char>& data) {
  std::vector<unsigned char> chunk;
  put_u32(chunk, static_cast<std::uint32_t>(data.size()));
  chunk.insert(chunk.end(), type, type + 4);
  chunk.insert(chunk.end(), data.begin(), data.end());
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), chunk.data() + 4, static_cast<uInt>(chunk.size() - 4));
  put_u32(chunk, static_cast<std::uint32_t>(crc));
  file.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
}

}  // namespace png_bomb_detail

// False if the file could not be written.
inline bool write_png_bomb(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height) {
  using namespace png_bomb_detail;
  std::ofstream file(path, std::ios::binary);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  file.write(reinterpret_cast<const char*>(signature), 8);
  std::vector<unsigned char> header;
  put_u32(header, width);
  put_u32(header, height);
  header.insert(header.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, adaptive filters, not interlaced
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
