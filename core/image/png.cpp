#include "core/image/png.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <new>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/image/file_input.h"

namespace urushi {
namespace {

// Fast rather than small: screenshots and golden images are written often and read by machines.
constexpr int kZlibLevel = 3;

// Where libpng's error callback leaves its message before longjmp-ing; a fixed buffer because the callback
// runs inside C code and must not allocate or throw.
struct PngErrorState {
  char message[256] = {};
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // the module never prints

// ---- reading ----

struct PngSource {
  std::span<const std::byte> bytes;
  std::size_t offset = 0;
  bool truncated = false;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > source->bytes.size() - source->offset) {
    source->truncated = true;
    png_error(png, "read error");
  }
  std::memcpy(out, source->bytes.data() + source->offset, count);
  source->offset += count;
}

class PngReader {
 public:
  explicit PngReader(PngErrorState* errors) {
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, errors, on_png_error, on_png_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngReader() { png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr); }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0;  // 8 or 16, always 4 channels
  std::size_t file_row_bytes = 0;
};

// The two functions below are the only ones that call setjmp. They create no C++ objects and everything they
// fill is owned by the caller, so libpng's longjmp never skips a destructor. Each libpng call sequence gets
// its own setjmp because the jump buffer must belong to a live frame.

bool read_layout(png_structp png, png_infop info, PngLayout& layout) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  layout.file_row_bytes = png_get_rowbytes(png, info);  // before the transforms: the data as stored
  int colour_type = png_get_color_type(png, info);
  png_set_expand(png);  // palette -> RGB, grey below 8 bits -> 8, tRNS -> alpha
  png_set_gray_to_rgb(png);
  if (!(colour_type & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS)) {
    png_set_filler(png, 0xffff, PNG_FILLER_AFTER);  // libpng uses the low byte for 8-bit files
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  layout.width = png_get_image_width(png, info);
  layout.height = png_get_image_height(png, info);
  layout.bit_depth = png_get_bit_depth(png, info);
  if (png_get_channels(png, info) != 4 || (layout.bit_depth != 8 && layout.bit_depth != 16) ||
      png_get_rowbytes(png, info) != std::size_t{layout.width} * 4 * (layout.bit_depth / 8)) {
    png_error(png, "unsupported pixel layout");
  }
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);  // reads up to IEND, so a file cut after its pixels is still caught
  return true;
}

Error read_failure(const std::string& where, const PngSource& source, const PngErrorState& errors) {
  if (source.truncated) return error_at(where, "truncated PNG (read error)");
  return error_at(where, "corrupt PNG (" + one_line(errors.message) + ")");
}

template <class Pixel>
Pixel pixel_from(const png_byte* p, int bit_depth) {
  if (bit_depth == 8) {
    if constexpr (std::is_same_v<Pixel, Rgba8>) {
      return {p[0], p[1], p[2], p[3]};
    } else {
      auto widen = [](png_byte v) { return static_cast<std::uint16_t>(v * 257); };
      return {widen(p[0]), widen(p[1]), widen(p[2]), widen(p[3])};
    }
  }
  auto big_endian = [](const png_byte* q) { return static_cast<unsigned>(q[0] << 8 | q[1]); };
  if constexpr (std::is_same_v<Pixel, Rgba8>) {
    // v * 255 / 65535 to nearest; never exactly halfway, since 65535 is odd and 2 * v * 255 is even.
    auto narrow = [&](const png_byte* q) { return static_cast<std::uint8_t>((big_endian(q) * 255 + 32767) / 65535); };
    return {narrow(p), narrow(p + 2), narrow(p + 4), narrow(p + 6)};
  } else {
    auto same = [&](const png_byte* q) { return static_cast<std::uint16_t>(big_endian(q)); };
    return {same(p), same(p + 2), same(p + 4), same(p + 6)};
  }
}

template <class Pixel>
Result<Image<Pixel>> read_png_as(const std::filesystem::path& path, std::int64_t max_pixels) {
  const std::string where = path.string();
  auto bytes = read_input_file(path);
  if (!bytes.ok()) return bytes.error();
  std::size_t signature_length = std::min<std::size_t>(bytes->size(), 8);
  if (png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes->data()), 0, signature_length) != 0) {
    return error_at(where, "not a PNG file (bad signature)");
  }
  if (signature_length < 8) return error_at(where, "truncated PNG (read error)");

  try {
    PngErrorState errors;
    PngSource source{*bytes};
    PngReader reader(&errors);
    if (!reader.png() || !reader.info()) return error_at(where, "not enough memory to decode the PNG");
    png_set_read_fn(reader.png(), &source, read_from_memory);
    // Our own size limit below gives a clearer message than libpng's.
    png_set_user_limits(reader.png(), PNG_UINT_31_MAX, PNG_UINT_31_MAX);
    // Every chunk but IHDR, PLTE, tRNS, IDAT and IEND is skipped unread: urushi ignores them (above), and libpng
    // would allocate what a text or ICC chunk's length claims before reading it (a 90-byte file, 600 MB).
    png_set_keep_unknown_chunks(reader.png(), PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
    PngLayout layout;
    if (!read_layout(reader.png(), reader.info(), layout)) return read_failure(where, source, errors);
    if (auto size = check_image_size(where, layout.width, layout.height); !size.ok()) return size.error();
    // Deflate cannot compress better than 1032:1, so a file this short cannot hold its pixels: refuse it
    // before allocating what its header asks for (a forged 100-byte file could otherwise claim gigabytes).
    if ((layout.file_row_bytes + 1) * layout.height / 1032 > bytes->size()) {
      return error_at(where, "truncated PNG (file too short for " + std::to_string(layout.width) + "x" +
                                 std::to_string(layout.height) + " pixels)");
    }
    // A file that can hold its pixels may still inflate past the budget (a bomb of zeros): refused here too.
    if (auto size = check_pixel_budget(where, layout.width, layout.height, max_pixels); !size.ok()) {
      return size.error();
    }

    Image<Pixel> image(static_cast<int>(layout.width), static_cast<int>(layout.height));
    // 8-bit files read into RGBA8 land in the image directly; everything else goes through a byte buffer.
    const bool direct = std::is_same_v<Pixel, Rgba8> && layout.bit_depth == 8;
    const std::size_t row_bytes = std::size_t{layout.width} * 4 * (layout.bit_depth / 8);
    std::vector<png_byte> buffer(direct ? 0 : row_bytes * layout.height);
    png_bytep base = direct ? reinterpret_cast<png_bytep>(image.data()) : buffer.data();
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = base + y * row_bytes;
    if (!read_rows(reader.png(), reader.info(), rows.data())) return read_failure(where, source, errors);

    if (!direct) {
      const int step = 4 * (layout.bit_depth / 8);
      for (int y = 0; y < image.height(); ++y) {
        auto row = image.row(y);
        for (int x = 0; x < image.width(); ++x) {
          row[x] = pixel_from<Pixel>(rows[y] + x * step, layout.bit_depth);
        }
      }
    }
    return image;
  } catch (const std::bad_alloc&) {
    return error_at(where, "not enough memory to decode the PNG");
  }
}

// ---- writing ----

struct PngSink {
  std::vector<std::byte> bytes;
};

void write_to_memory(png_structp png, png_bytep data, png_size_t count) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    auto* first = reinterpret_cast<const std::byte*>(data);
    sink->bytes.insert(sink->bytes.end(), first, first + count);
  } catch (...) {  // an exception must not unwind through libpng
    failed = true;
  }
  if (failed) png_error(png, "out of memory");
}

void flush_nothing(png_structp) {}

class PngWriter {
 public:
  explicit PngWriter(PngErrorState* errors) {
    png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, errors, on_png_error, on_png_warning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngWriter() { png_destroy_write_struct(&png_, info_ ? &info_ : nullptr); }
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

// The only setjmp on the writing side; same rules as read_layout().
bool encode(png_structp png, png_infop info, png_uint_32 width, png_uint_32 height, int bit_depth, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, width, height, bit_depth, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, kZlibLevel);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

template <class Pixel>
Status write_png_as(const std::filesystem::path& path, const Image<Pixel>& image) {
  const std::string where = path.string();
  if (image.empty()) return error_at(where, "cannot write an empty image as PNG");
  try {
    constexpr int kBitDepth = std::is_same_v<Pixel, Rgba8> ? 8 : 16;
    const std::size_t row_bytes = static_cast<std::size_t>(image.width()) * sizeof(Pixel);
    // PNG stores 16-bit samples big-endian; 8-bit pixels are already in file order and are used in place.
    std::vector<png_byte> buffer;
    png_bytep base = const_cast<png_bytep>(reinterpret_cast<const png_byte*>(image.data()));
    if constexpr (kBitDepth == 16) {
      buffer.resize(image.size() * 8);
      png_bytep out = buffer.data();
      for (const Pixel& p : image.pixels()) {
        for (std::uint16_t v : {p.r, p.g, p.b, p.a}) {
          *out++ = static_cast<png_byte>(v >> 8);
          *out++ = static_cast<png_byte>(v & 0xff);
        }
      }
      base = buffer.data();
    }
    std::vector<png_bytep> rows(image.height());
    for (int y = 0; y < image.height(); ++y) rows[y] = base + y * row_bytes;

    PngErrorState errors;
    PngSink sink;
    PngWriter writer(&errors);
    if (!writer.png() || !writer.info()) return error_at(where, "not enough memory to encode the PNG");
    png_set_write_fn(writer.png(), &sink, write_to_memory, flush_nothing);
    if (!encode(writer.png(), writer.info(), image.width(), image.height(), kBitDepth, rows.data())) {
      return error_at(where, "cannot encode PNG (" + one_line(errors.message) + ")");
    }
    return write_file_atomically(path, sink.bytes);
  } catch (const std::bad_alloc&) {
    return error_at(where, "not enough memory to encode the PNG");
  }
}

}  // namespace

Result<ImageRgba8> read_png(const std::filesystem::path& path, std::int64_t max_pixels) {
  return read_png_as<Rgba8>(path, max_pixels);
}
Result<ImageRgba16> read_png16(const std::filesystem::path& path, std::int64_t max_pixels) {
  return read_png_as<Rgba16>(path, max_pixels);
}

Status write_png(const std::filesystem::path& path, const ImageRgba8& image) {
  return write_png_as(path, image);
}
Status write_png16(const std::filesystem::path& path, const ImageRgba16& image) {
  return write_png_as(path, image);
}

}  // namespace urushi
