#include "core/image/exr.h"

#include <Imath/half.h>
#include <OpenEXR/Iex.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfVersion.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/quote.h"
#include "core/image/file_input.h"

namespace urushi {
namespace {

constexpr unsigned char kMagic[4] = {0x76, 0x2f, 0x31, 0x01};

// OpenEXR allocates each header attribute at the size the file claims for it before reading a byte of it (1.6 GB
// for a 500-byte file), so the claims are checked against the bytes that are there first. A header, after the
// magic number and 4 version bytes, is attributes "name\0type\0", a little-endian int32 size and the value, up to
// an empty name; a multi-part file (version bit 12) has one header per part and an empty one after the last.
// Returns the first attribute that runs past the end of the file, described; empty when all fit or the header
// is too broken to walk, which OpenEXR then reports itself.
std::string oversized_attribute(const std::vector<std::byte>& file) {
  const auto byte = [&](std::size_t i) { return std::to_integer<std::uint32_t>(file[i]); };
  std::size_t at = 8;
  const auto c_string = [&](std::string& out) {
    const std::size_t start = at;
    while (at < file.size() && byte(at) != 0) ++at;
    if (at == file.size()) return false;
    out.assign(reinterpret_cast<const char*>(file.data()) + start, at++ - start);
    return true;
  };
  if (file.size() < at) return {};
  const bool multipart = (byte(5) & 0x10) != 0;
  do {
    for (std::string name, type;;) {
      if (!c_string(name)) return {};
      if (name.empty()) break;
      if (!c_string(type) || file.size() - at < 4) return {};
      const std::uint32_t size = byte(at) | byte(at + 1) << 8 | byte(at + 2) << 16 | byte(at + 3) << 24;
      at += 4;
      if (size > file.size() - at)
        return "header attribute " + quote_input(name) + " claims " + std::to_string(size) + " bytes, " +
               std::to_string(file.size() - at) + " remain";
      at += size;
    }
  } while (multipart && at < file.size() && byte(at) != 0);
  return {};
}

// The file's bytes as an OpenEXR input stream; remembers whether OpenEXR asked for bytes past the end, which
// is how a truncated file is told from a corrupt one.
class MemoryInput : public Imf::IStream {
 public:
  MemoryInput(const std::vector<std::byte>& bytes, const std::string& name) : IStream(name.c_str()), bytes_(bytes) {}

  bool isMemoryMapped() const override { return true; }
  bool read(char c[], int n) override {
    std::memcpy(c, take(n), static_cast<std::size_t>(n));
    return position_ < bytes_.size();
  }
  char* readMemoryMapped(int n) override { return const_cast<char*>(take(n)); }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t position) override { position_ = position; }
  bool ran_out() const { return ran_out_; }

 private:
  const char* take(int n) {
    if (n < 0 || position_ > bytes_.size() || bytes_.size() - position_ < static_cast<std::uint64_t>(n)) {
      ran_out_ = true;
      throw Iex::InputExc("Unexpected end of file.");
    }
    const char* start = reinterpret_cast<const char*>(bytes_.data()) + position_;
    position_ += static_cast<std::uint64_t>(n);
    return start;
  }

  const std::vector<std::byte>& bytes_;
  std::uint64_t position_ = 0;
  bool ran_out_ = false;
};

// An output stream into memory. OpenEXR seeks back to fill in its offset table, so this is random access.
class MemoryOutput : public Imf::OStream {
 public:
  explicit MemoryOutput(const std::string& name) : OStream(name.c_str()) {}

  void write(const char c[], int n) override {
    if (n < 0) throw Iex::ArgExc("negative write size");
    std::uint64_t end = position_ + static_cast<std::uint64_t>(n);
    try {
      if (end > bytes_.size()) bytes_.resize(end);
    } catch (...) {
      failed_ = true;  // seen even if the exception is swallowed in ~OutputFile
      throw;
    }
    std::memcpy(bytes_.data() + position_, c, static_cast<std::size_t>(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t position) override { position_ = position; }

  bool failed() const { return failed_; }
  const std::vector<std::byte>& bytes() const { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
  std::uint64_t position_ = 0;
  bool failed_ = false;
};

// OpenEXR's message without its own mention of the file, which the Error names already:
// 'Cannot read image file "x.exr". Unexpected end of file.' -> 'Cannot read image. Unexpected end of file.'
std::string library_message(const std::exception& e, const std::string& where) {
  std::string message = e.what();
  const std::string mention = " file \"" + where + "\"";
  for (auto at = message.find(mention); at != std::string::npos; at = message.find(mention, at)) {
    message.erase(at, mention.size());
  }
  return one_line(message);
}

long long window_width(const Imath::Box2i& box) {
  return static_cast<long long>(box.max.x) - box.min.x + 1;
}
long long window_height(const Imath::Box2i& box) {
  return static_cast<long long>(box.max.y) - box.min.y + 1;
}

// Reads the data window of `file` as float RGBA, or explains why not.
Result<ImageRgbaF> read_data_window(Imf::InputFile& file, const std::string& where) {
  const Imf::Header& header = file.header();
  const Imath::Box2i& data = header.dataWindow();
  const Imf::ChannelList& channels = header.channels();
  if (channels.findChannel("RY") || channels.findChannel("BY")) {
    return error_at(where, "luminance/chroma OpenEXR files are not supported");
  }
  const bool rgb = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
  const bool luminance = !rgb && channels.findChannel("Y");
  if (!rgb && !luminance) return error_at(where, "OpenEXR file has no R, G, B or Y channel");
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
      return error_at(where, std::string("subsampled OpenEXR channels are not supported (") + it.name() + ")");
    }
  }
  if (!file.isComplete()) return error_at(where, "truncated OpenEXR file (pixel data missing)");

  ImageRgbaF image(static_cast<int>(window_width(data)), static_cast<int>(window_height(data)));
  char* base = reinterpret_cast<char*>(image.data());
  auto slice = [&](std::size_t member, double fill) {
    return Imf::Slice::Make(Imf::FLOAT, base + member, data, sizeof(RgbaF),
                            sizeof(RgbaF) * static_cast<std::size_t>(image.width()), 1, 1, fill);
  };
  Imf::FrameBuffer frame;
  if (rgb) {
    frame.insert("R", slice(offsetof(RgbaF, r), 0.0));
    frame.insert("G", slice(offsetof(RgbaF, g), 0.0));
    frame.insert("B", slice(offsetof(RgbaF, b), 0.0));
  } else {
    frame.insert("Y", slice(offsetof(RgbaF, r), 0.0));
  }
  frame.insert("A", slice(offsetof(RgbaF, a), 1.0));
  file.setFrameBuffer(frame);
  file.readPixels(data.min.y, data.max.y);
  if (luminance) {
    for (RgbaF& p : image.pixels()) p.g = p.b = p.r;
  }
  return image;
}

// Places the data window's pixels in an image the size of the display window.
ImageRgbaF place_in_display_window(const ImageRgbaF& pixels, const Imath::Box2i& data, const Imath::Box2i& display) {
  ImageRgbaF image(static_cast<int>(window_width(display)), static_cast<int>(window_height(display)));
  const int x0 = std::max(data.min.x, display.min.x), x1 = std::min(data.max.x, display.max.x);
  const int y0 = std::max(data.min.y, display.min.y), y1 = std::min(data.max.y, display.max.y);
  for (int y = y0; y <= y1; ++y) {
    auto source = pixels.row(y - data.min.y).subspan(static_cast<std::size_t>(x0 - data.min.x));
    auto destination = image.row(y - display.min.y).subspan(static_cast<std::size_t>(x0 - display.min.x));
    for (int i = 0; i <= x1 - x0; ++i) destination[i] = source[i];
  }
  return image;
}

}  // namespace

Result<ImageRgbaF> read_exr(const std::filesystem::path& path, std::int64_t max_pixels) {
  const std::string where = path.string();
  auto bytes = read_input_file(path);
  if (!bytes.ok()) return bytes.error();
  if (std::memcmp(bytes->data(), kMagic, std::min<std::size_t>(bytes->size(), 4)) != 0) {
    return error_at(where, "not an OpenEXR file (bad signature)");
  }
  if (const std::string lie = oversized_attribute(*bytes); !lie.empty())
    return error_at(where, "corrupt OpenEXR file (" + lie + ")");
  MemoryInput stream(*bytes, where);
  try {
    // The windows are checked from the header alone, read before InputFile exists: opening an InputFile
    // allocates line buffers for the claimed data window before any check here could run (a 272-byte file
    // took 1141 MB, fixtures/fuzz/exr/regressions/exr-data-window-1141mb.exr).
    if (bytes->size() < 8) return error_at(where, "truncated OpenEXR file (it ends inside its version field)");
    int version = 0;
    std::memcpy(&version, bytes->data() + 4, sizeof version);  // little-endian, as EXR and every urushi host
    if (Imf::getVersion(version) != Imf::EXR_VERSION || !Imf::supportsFlags(Imf::getFlags(version)))
      return error_at(where, "corrupt OpenEXR file (version field " + std::to_string(version) + ")");
    Imf::Header header;
    stream.seekg(8);
    header.readFrom(stream, version);
    header.sanityCheck(Imf::isTiled(version));  // what InputFile checks first: empty windows, bad compression …
    const Imath::Box2i data = header.dataWindow();
    const Imath::Box2i display = header.displayWindow();
    if (auto size = check_image_size(where, window_width(display), window_height(display)); !size.ok()) {
      return size.error();
    }
    if (auto size = check_image_size(where, window_width(data), window_height(data)); !size.ok()) {
      return size.error();
    }
    if (auto size = check_pixel_budget(where, window_width(data), window_height(data), max_pixels, "data window of ");
        !size.ok()) {
      return size.error();
    }
    if (auto size =
            check_pixel_budget(where, window_width(display), window_height(display), max_pixels, "display window of ");
        !size.ok()) {
      return size.error();
    }
    stream.seekg(0);
    Imf::InputFile file(stream, Imf::globalThreadCount());
    if (file.header().dataWindow() != data || file.header().displayWindow() != display)
      return error_at(where, "corrupt OpenEXR file (its header reads two ways)");
    auto pixels = read_data_window(file, where);
    if (!pixels.ok() || data == display) return pixels;
    return place_in_display_window(*pixels, data, display);
  } catch (const std::bad_alloc&) {
    return error_at(where, "not enough memory to decode the OpenEXR file");
  } catch (const std::exception& e) {
    const char* kind = stream.ran_out() ? "truncated OpenEXR file (" : "corrupt OpenEXR file (";
    return error_at(where, kind + library_message(e, where) + ")");
  } catch (...) {
    return error_at(where, "corrupt OpenEXR file (unknown error)");
  }
}

Status write_exr(const std::filesystem::path& path, const ImageRgbaF& image, ExrPixelType type) {
  const std::string where = path.string();
  if (image.empty()) return error_at(where, "cannot write an empty image as OpenEXR");
  try {
    MemoryOutput stream(where);
    {
      Imf::Header header(image.width(), image.height());
      header.compression() = Imf::ZIP_COMPRESSION;
      const Imf::PixelType stored = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
      for (const char* name : {"R", "G", "B", "A"}) header.channels().insert(name, Imf::Channel(stored));

      // OpenEXR writes only slices of the channel's own type, so half output needs a half copy.
      std::vector<half> halves;
      char* base = const_cast<char*>(reinterpret_cast<const char*>(image.data()));
      std::size_t channel_stride = sizeof(float), pixel_stride = sizeof(RgbaF);
      if (stored == Imf::HALF) {
        halves.reserve(image.size() * 4);
        for (const RgbaF& p : image.pixels()) {
          halves.insert(halves.end(), {half(p.r), half(p.g), half(p.b), half(p.a)});  // nearest, ties to even
        }
        base = reinterpret_cast<char*>(halves.data());
        channel_stride = sizeof(half), pixel_stride = 4 * sizeof(half);
      }
      const std::size_t row = pixel_stride * static_cast<std::size_t>(image.width());
      Imf::FrameBuffer frame;
      std::size_t channel = 0;
      for (const char* name : {"R", "G", "B", "A"}) {
        frame.insert(name, Imf::Slice(stored, base + channel_stride * channel++, pixel_stride, row));
      }

      Imf::OutputFile file(stream, header, Imf::globalThreadCount());
      file.setFrameBuffer(frame);
      file.writePixels(image.height());
    }  // the destructor writes the offset table
    if (stream.failed()) return error_at(where, "not enough memory to encode the OpenEXR file");
    return write_file_atomically(path, stream.bytes());
  } catch (const std::bad_alloc&) {
    return error_at(where, "not enough memory to encode the OpenEXR file");
  } catch (const std::exception& e) {
    return error_at(where, "cannot encode OpenEXR file (" + library_message(e, where) + ")");
  } catch (...) {
    return error_at(where, "cannot encode OpenEXR file (unknown error)");
  }
}

}  // namespace urushi
