#include "core/image/jpeg.h"

#include <csetjmp>
#include <cstdio>
// jpeglib.h needs FILE and size_t declared first.
#include <jerror.h>
#include <jpeglib.h>

#include <algorithm>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "core/base/read_file.h"
#include "core/image/exif.h"
#include "core/image/file_input.h"

namespace urushi {
namespace {

// A progressive file may legally hold thousands of tiny scans, each re-decoding the whole picture; no real
// picture needs more than a few dozen. (libjpeg-turbo's advice for decoders of untrusted files.)
constexpr int kMaxScans = 500;

// Everything libjpeg's callbacks touch. `manager` must stay the first member: libjpeg hands the callbacks a
// pointer to it, which is then also a pointer to the whole struct.
struct JpegErrors {
  jpeg_error_mgr manager;
  jpeg_progress_mgr progress;
  std::jmp_buf jump;
  int code = 0;
  char message[JMSG_LENGTH_MAX] = {};
};

JpegErrors& errors_of(j_common_ptr cinfo) {
  return *reinterpret_cast<JpegErrors*>(cinfo->err);
}

[[noreturn]] void fail(j_common_ptr cinfo) {
  JpegErrors& errors = errors_of(cinfo);
  errors.code = errors.manager.msg_code;
  (*errors.manager.format_message)(cinfo, errors.message);
  std::longjmp(errors.jump, 1);
}

// Warnings that mean libjpeg is about to guess pixels it could not read; the others (an unknown JFIF
// revision, an odd ICC or Adobe marker) leave the picture intact and are ignored.
bool warning_loses_data(int code) {
  switch (code) {
    case JWRN_JFIF_MAJOR:
    case JWRN_ADOBE_XFORM:
    case JWRN_BOGUS_ICC:
      return false;
    default:
      return true;
  }
}

void on_message(j_common_ptr cinfo, int level) {
  if (level < 0 && warning_loses_data(cinfo->err->msg_code)) fail(cinfo);
  // Trace messages and harmless warnings are dropped: the module never prints.
}

void on_output_message(j_common_ptr) {}

void on_progress(j_common_ptr cinfo) {
  if (!cinfo->is_decompressor) return;
  if (reinterpret_cast<j_decompress_ptr>(cinfo)->input_scan_number > kMaxScans) {
    JpegErrors& errors = errors_of(cinfo);
    std::snprintf(errors.message, sizeof errors.message, "more than %d progressive scans", kMaxScans);
    std::longjmp(errors.jump, 1);
  }
}

class JpegDecoder {
 public:
  explicit JpegDecoder(JpegErrors& errors) {
    std::memset(&cinfo_, 0, sizeof cinfo_);  // so destroying after a failed create is safe
    cinfo_.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = fail;
    errors.manager.emit_message = on_message;
    errors.manager.output_message = on_output_message;
    errors.progress = {};
    errors.progress.progress_monitor = on_progress;
  }
  ~JpegDecoder() { jpeg_destroy_decompress(&cinfo_); }
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;
  jpeg_decompress_struct& cinfo() { return cinfo_; }

 private:
  jpeg_decompress_struct cinfo_;
};

// The two functions below are the only ones that call setjmp. They create no C++ objects and everything they
// fill is owned by the caller, so the longjmp from fail() never skips a destructor.

bool read_header(jpeg_decompress_struct& cinfo, JpegErrors& errors, std::span<const std::byte> bytes) {
  if (setjmp(errors.jump)) return false;
  jpeg_create_decompress(&cinfo);
  cinfo.progress = &errors.progress;
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  jpeg_read_header(&cinfo, TRUE);
  bool cmyk = cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK;
  cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_RGBA;
  return true;
}

bool read_scanlines(jpeg_decompress_struct& cinfo, JpegErrors& errors, unsigned char* pixels) {
  if (setjmp(errors.jump)) return false;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_components != 4) {
    std::snprintf(errors.message, sizeof errors.message, "unsupported colour layout");
    return false;
  }
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = pixels + std::size_t{cinfo.output_scanline} * cinfo.output_width * 4;
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);  // reads to EOI, so a file cut after its last scan is caught too
  return true;
}

// Naive CMYK -> RGB. Adobe-written files (the usual source of CMYK JPEGs) store the channels inverted.
void cmyk_to_rgb(ImageRgba8& image, bool inverted) {
  auto product = [](int a, int b) { return static_cast<std::uint8_t>((a * b + 127) / 255); };
  for (Rgba8& p : image.pixels()) {
    int c = p.r, m = p.g, y = p.b, k = p.a;
    if (!inverted) c = 255 - c, m = 255 - m, y = 255 - y, k = 255 - k;
    p = {product(c, k), product(m, k), product(y, k), 255};
  }
}

Error decode_failure(const std::string& where, const JpegErrors& errors) {
  if (errors.code == JWRN_JPEG_EOF) {
    return error_at(where, "truncated JPEG (" + one_line(errors.message) + ")");
  }
  return error_at(where, "corrupt JPEG (" + one_line(errors.message) + ")");
}

// Signature of every JPEG: SOI followed by the start of the next marker.
bool has_jpeg_signature(std::span<const std::byte> bytes) {
  const std::byte kStart[3] = {std::byte{0xFF}, std::byte{0xD8}, std::byte{0xFF}};
  return std::memcmp(bytes.data(), kStart, std::min<std::size_t>(bytes.size(), 3)) == 0;
}

}  // namespace

Result<ImageRgba8> read_jpeg(const std::filesystem::path& path, std::int64_t max_pixels) {
  auto bytes = read_input_file(path);
  if (!bytes.ok()) return bytes.error();
  ImageRgba8 image;
  if (Status s = decode_jpeg(*bytes, path.string(), image, max_pixels); !s) return s.error();
  return image;
}

Status decode_jpeg(std::span<const std::byte> bytes, const std::string& where, ImageRgba8& image,
                   std::int64_t max_pixels) {
  if (!has_jpeg_signature(bytes)) return error_at(where, "not a JPEG file (bad signature)");
  if (bytes.size() < 3) return error_at(where, "truncated JPEG (Premature end of JPEG file)");

  try {
    JpegErrors errors;
    JpegDecoder decoder(errors);
    jpeg_decompress_struct& cinfo = decoder.cinfo();
    if (!read_header(cinfo, errors, bytes)) return decode_failure(where, errors);
    if (auto size = check_image_size(where, cinfo.image_width, cinfo.image_height); !size.ok()) {
      return size.error();
    }
    // Before jpeg_start_decompress: a progressive file's coefficient buffers are as large as its claim.
    if (auto size = check_pixel_budget(where, cinfo.image_width, cinfo.image_height, max_pixels); !size.ok()) {
      return size.error();
    }
    // Both output layouts are 4 bytes a pixel, so CMYK is decoded into the image and converted in place.
    if (image.width() != static_cast<int>(cinfo.image_width) || image.height() != static_cast<int>(cinfo.image_height))
      image = ImageRgba8(static_cast<int>(cinfo.image_width), static_cast<int>(cinfo.image_height));
    if (!read_scanlines(cinfo, errors, reinterpret_cast<unsigned char*>(image.data()))) {
      return decode_failure(where, errors);
    }
    if (cinfo.out_color_space == JCS_CMYK) cmyk_to_rgb(image, cinfo.saw_Adobe_marker);
    return {};
  } catch (const std::bad_alloc&) {
    return error_at(where, "not enough memory to decode the JPEG");
  }
}

std::optional<double> read_jpeg_exposure_time(const std::filesystem::path& path) {
  // A FIFO or a device has no EXIF to give and would block the read: refused here, and by read_jpeg in words.
  Result<InputFile> input = open_input_file(path);
  if (!input) return std::nullopt;
  std::FILE* file = input->get();

  if (std::fgetc(file) != 0xFF || std::fgetc(file) != 0xD8) return std::nullopt;
  std::vector<std::byte> segment;
  for (;;) {
    int c = std::fgetc(file);
    if (c != 0xFF) return std::nullopt;
    int marker = std::fgetc(file);
    while (marker == 0xFF) marker = std::fgetc(file);                            // fill bytes
    if (marker == EOF || marker == 0xDA || marker == 0xD9) return std::nullopt;  // image data or end: no EXIF
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;          // markers without a length
    int high = std::fgetc(file), low = std::fgetc(file);
    if (high == EOF || low == EOF) return std::nullopt;
    int length = (high << 8 | low) - 2;
    if (length < 0) return std::nullopt;
    if (marker != 0xE1) {
      if (std::fseek(file, length, SEEK_CUR) != 0) return std::nullopt;
      continue;
    }
    segment.resize(static_cast<std::size_t>(length));
    if (std::fread(segment.data(), 1, segment.size(), file) != segment.size()) return std::nullopt;
    constexpr char kExif[6] = {'E', 'x', 'i', 'f', 0, 0};
    if (segment.size() >= 6 && std::memcmp(segment.data(), kExif, 6) == 0) {
      return exif_exposure_time(std::span<const std::byte>(segment).subspan(6));
    }
    // Another APP1 (XMP, say): keep looking.
  }
}

}  // namespace urushi
