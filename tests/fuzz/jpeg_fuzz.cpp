// Fuzz target: JPEG files (core/image/jpeg.h): the in-memory decoder a camera's MJPEG frames go through, the EXIF
// exposure time of bracket shots (core/image/exif.h, reached through the file's APP1 segment), and the
// header-only size read of exhibit textures (core/exhibit/image_header.h).
#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/exhibit/image_header.h"
#include "core/image/jpeg.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  urushi::ImageRgba8 image;
  if (urushi::Status s = urushi::decode_jpeg(urushi::fuzz::bytes_of(data, size), "fuzz.jpg", image); !s)
    urushi::fuzz::check_error(s.error());
  const auto path = urushi::fuzz::write_input("fuzz.jpg", data, size);
  urushi::fuzz::check(urushi::read_image_size(path));
  if (const std::optional<double> t = urushi::read_jpeg_exposure_time(path); t && !(*t > 0)) __builtin_trap();
  return 0;
}
