// Writing JPEGs for fixtures and tests. urushi only reads JPEG (photographs come from cameras), so the image
// module has no encoder; tests that need JPEG input (tests/image's fixtures, tests/hdr's EXIF brackets) use
// libjpeg directly through this one function. Link JPEG::JPEG.
#pragma once

#include <cstdio>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/result.h"
#include "core/image/image.h"

namespace urushi::testing {

// `components` bytes per pixel in `colour_space`, rows top first, at libjpeg quality `quality` (1 … 100) with
// 4:4:4 sampling (no chroma subsampling: small test pictures survive closely). A non-empty `exif_tiff` (the
// TIFF structure of tests/image/patterns.h's exif_tiff) is written as an APP1 "Exif" segment. libjpeg's own
// error handler exits on failure, which for a test's writer is acceptable; the file itself is written
// atomically.
inline Status write_jpeg(const std::filesystem::path& path, int width, int height, int components,
                         J_COLOR_SPACE colour_space, const std::vector<unsigned char>& samples, int quality,
                         const std::vector<std::byte>& exif_tiff = {}) {
  jpeg_compress_struct cinfo;
  jpeg_error_mgr errors;
  cinfo.err = jpeg_std_error(&errors);
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &buffer, &size);
  cinfo.image_width = static_cast<JDIMENSION>(width);
  cinfo.image_height = static_cast<JDIMENSION>(height);
  cinfo.input_components = components;
  cinfo.in_color_space = colour_space;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  for (int c = 0; c < cinfo.num_components; ++c) {
    cinfo.comp_info[c].h_samp_factor = cinfo.comp_info[c].v_samp_factor = 1;
  }
  jpeg_start_compress(&cinfo, TRUE);
  if (!exif_tiff.empty()) {
    std::vector<unsigned char> app1 = {'E', 'x', 'i', 'f', 0, 0};
    for (std::byte b : exif_tiff) app1.push_back(static_cast<unsigned char>(b));
    jpeg_write_marker(&cinfo, JPEG_APP0 + 1, app1.data(), static_cast<unsigned>(app1.size()));
  }
  while (cinfo.next_scanline < cinfo.image_height) {
    auto* row = const_cast<unsigned char*>(samples.data()) +
                std::size_t{cinfo.next_scanline} * static_cast<std::size_t>(width) * components;
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  const Status written = write_file_atomically(path, std::span(reinterpret_cast<const std::byte*>(buffer), size));
  std::free(buffer);
  return written;
}

// An RGB JPEG of `image` (alpha dropped).
inline Status write_jpeg(const std::filesystem::path& path, const ImageRgba8& image, int quality,
                         const std::vector<std::byte>& exif_tiff = {}) {
  std::vector<unsigned char> samples;
  samples.reserve(image.size() * 3);
  for (const Rgba8& p : image.pixels()) samples.insert(samples.end(), {p.r, p.g, p.b});
  return write_jpeg(path, image.width(), image.height(), 3, JCS_RGB, samples, quality, exif_tiff);
}

}  // namespace urushi::testing
