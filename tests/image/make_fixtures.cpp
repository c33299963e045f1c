// Writes the committed fixtures of fixtures/image/ (described in the README there). Not a test; built only
// on request:
//   cmake --build <build> --target make_image_fixtures
//   <build>/tests/image/make_image_fixtures fixtures/image
// The pictures come from patterns.h, which the tests compare against. The JPEGs need an encoder, which the
// image module does not have (urushi never writes JPEG), so libjpeg is used directly (tests/support/write_jpeg.h).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/read_file.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "tests/image/patterns.h"
#include "tests/support/write_jpeg.h"

namespace {

using namespace urushi;

void check(const Status& status) {
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.error().message.c_str());
    std::exit(1);
  }
}

std::vector<std::byte> contents(const std::filesystem::path& path) {
  auto bytes = read_file(path);
  if (!bytes.ok()) {
    std::fprintf(stderr, "%s\n", bytes.error().message.c_str());
    std::exit(1);
  }
  return std::move(bytes).value();
}

// Quality 95 with 4:4:4 sampling, so the tiny gradient survives closely.
constexpr int kJpegQuality = 95;

void write_jpeg(const std::filesystem::path& path, int width, int height, int components, J_COLOR_SPACE colour_space,
                const std::vector<unsigned char>& samples, const std::vector<std::byte>& exif_tiff) {
  check(urushi::testing::write_jpeg(path, width, height, components, colour_space, samples, kJpegQuality, exif_tiff));
}

void write_gradient_jpeg(const std::filesystem::path& path) {
  ImageRgba8 image = fixtures::gradient_pattern();
  std::vector<unsigned char> samples;
  for (const Rgba8& p : image.pixels()) samples.insert(samples.end(), {p.r, p.g, p.b});
  write_jpeg(path, image.width(), image.height(), 3, JCS_RGB, samples, fixtures::exif_tiff(false, 1, 125));
}

void write_gray_jpeg(const std::filesystem::path& path) {
  std::vector<unsigned char> samples;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) samples.push_back(fixtures::gray_ramp(x));
  }
  write_jpeg(path, 8, 8, 1, JCS_GRAYSCALE, samples, {});
}

// Stored inverted, as Adobe applications write CMYK (libjpeg adds the Adobe marker that says so).
void write_cmyk_jpeg(const std::filesystem::path& path) {
  std::vector<unsigned char> samples;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      Rgba8 p = fixtures::cmyk_quadrant_colour(x, y);
      // Naive RGB -> CMYK for these saturated colours: K = 0, C = 255 - R, and so on; inverted: C' = R.
      samples.insert(samples.end(), {p.r, p.g, p.b, 255});
    }
  }
  write_jpeg(path, 8, 8, 4, JCS_CMYK, samples, {});
}

// radiance.exr with its dataWindow attribute made impossible (xMin > xMax): OpenEXR's header check rejects
// it.
void write_corrupt_exr(const std::filesystem::path& source, const std::filesystem::path& path) {
  std::vector<std::byte> bytes = contents(source);
  const char kName[] = "dataWindow\0box2i";
  auto begin = reinterpret_cast<const char*>(bytes.data());
  const char* found = std::search(begin, begin + bytes.size(), kName, kName + sizeof kName);
  if (found == begin + bytes.size()) {
    std::fprintf(stderr, "no dataWindow attribute in %s\n", source.c_str());
    std::exit(1);
  }
  std::size_t x_min = static_cast<std::size_t>(found - begin) + sizeof kName + 4;  // after name, type, size
  const unsigned char kHuge[4] = {0x00, 0x10, 0x00, 0x00};                         // 4096, little-endian
  std::memcpy(bytes.data() + x_min, kHuge, 4);
  check(write_file_atomically(path, bytes));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <fixtures/image folder>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path folder = argv[1];

  check(write_png(folder / "checker.png", fixtures::checker_pattern()));
  std::vector<std::byte> png = contents(folder / "checker.png");
  png.resize(png.size() * 3 / 5);  // cut inside the IDAT chunk
  check(write_file_atomically(folder / "truncated.png", png));

  write_gradient_jpeg(folder / "gradient.jpg");
  write_gray_jpeg(folder / "gray.jpg");
  write_cmyk_jpeg(folder / "cmyk.jpg");

  check(write_exr(folder / "radiance.exr", fixtures::radiance_pattern(), ExrPixelType::Half));
  write_corrupt_exr(folder / "radiance.exr", folder / "corrupt.exr");

  for (const char* name :
       {"checker.png", "truncated.png", "gradient.jpg", "gray.jpg", "cmyk.jpg", "radiance.exr", "corrupt.exr"}) {
    std::printf("%-14s %6ju bytes\n", name, static_cast<std::uintmax_t>(std::filesystem::file_size(folder / name)));
  }
  return 0;
}
