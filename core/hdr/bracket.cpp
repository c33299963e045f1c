#include "core/hdr/bracket.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/base/quote.h"
#include "core/base/read_file.h"
#include "core/image/image_io.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"
#include "core/json/json_reader.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

std::string seconds(double s) {
  std::ostringstream out;
  out.precision(6);
  out << s << " s";
  return out.str();
}

// The bit depth byte of the IHDR chunk (signature 8 + length 4 + type 4 + width 4 + height 4 bytes in).
// read_png16 scales 8-bit files up, so the depth has to come from the header to choose the binning.
int png_bit_depth(const fs::path& path) {
  Result<std::vector<std::byte>> header = read_input_prefix(path, 25);
  if (!header || header->size() < 25) return 0;
  return static_cast<int>((*header)[24]);
}

struct Codes {
  int width = 0, height = 0, levels = 0;
  std::vector<std::uint16_t> rgb;
};

template <class Pixel>
Codes codes_of(const Image<Pixel>& image, int levels, int shift) {
  Codes c{image.width(), image.height(), levels, {}};
  c.rgb.resize(image.size() * 3);
  std::size_t i = 0;
  for (const Pixel& p : image.pixels()) {
    c.rgb[i++] = static_cast<std::uint16_t>(p.r >> shift);
    c.rgb[i++] = static_cast<std::uint16_t>(p.g >> shift);
    c.rgb[i++] = static_cast<std::uint16_t>(p.b >> shift);
  }
  return c;
}

Result<Codes> read_shot(const fs::path& path, std::int64_t max_pixels) {
  auto format = detect_image_format(path);
  if (!format) return format.error();
  if (*format == ImageFormat::OpenExr)
    return error_at(path.string(), "an OpenEXR file is already radiance; a bracket's shots are PNG or JPEG photos");
  if (*format == ImageFormat::Jpeg) {
    auto image = read_jpeg(path, max_pixels);
    if (!image) return image.error();
    return codes_of(*image, kLevels8, 0);
  }
  if (png_bit_depth(path) == 16) {
    auto image = read_png16(path, max_pixels);
    if (!image) return image.error();
    return codes_of(*image, kLevels16, 6);  // 65536 / 1024: keep the top ten bits
  }
  auto image = read_png(path, max_pixels);
  if (!image) return image.error();
  return codes_of(*image, kLevels8, 0);
}

Status check_shot_count(const std::string& where, std::size_t shots) {
  if (shots <= kMaxBracketShots) return {};
  return error_at(where, std::to_string(shots) + " shots; a bracket has at most " + std::to_string(kMaxBracketShots));
}

// Once the first shot's size is known, before the others are decoded: all `shots` of that size together.
Status check_bracket_pixels(const std::string& where, const Codes& first, std::size_t shots, std::int64_t max_pixels) {
  const long long total = static_cast<long long>(first.width) * first.height * static_cast<long long>(shots);
  const std::int64_t budget = max_pixels * kBracketPixelFactor;
  if (total <= budget) return {};
  return error_at(where, std::to_string(shots) + " shots of " + std::to_string(first.width) + "x" +
                             std::to_string(first.height) + " make " + megapixels(total) +
                             " MP, over the bracket's budget of " + megapixels(budget) + " MP");
}

// `shots` is the bracket's length, for the total's check when the first shot arrives.
Status add_shot(Bracket& bracket, const fs::path& path, double exposure, std::size_t shots, std::int64_t max_pixels) {
  auto codes = read_shot(path, max_pixels);
  if (!codes) return codes.error();
  if (bracket.codes.empty()) {
    if (Status s = check_bracket_pixels(bracket.source, *codes, shots, max_pixels); !s) return s;
    bracket.width = codes->width;
    bracket.height = codes->height;
    bracket.levels = codes->levels;
  } else if (codes->width != bracket.width || codes->height != bracket.height) {
    return error_at(path.string(), std::to_string(codes->width) + "x" + std::to_string(codes->height) +
                                       ", but the first shot is " + std::to_string(bracket.width) + "x" +
                                       std::to_string(bracket.height));
  } else if (codes->levels != bracket.levels) {
    return error_at(path.string(), "a " + std::string(codes->levels == kLevels16 ? "16" : "8") +
                                       "-bit shot among shots of the other depth");
  }
  bracket.files.push_back(path.string());
  bracket.exposures.push_back(exposure);
  bracket.codes.push_back(std::move(codes->rgb));
  return {};
}

}  // namespace

Status validate_bracket(const Bracket& b) {
  if (b.shots() < 2) return error_at(b.source, "a bracket needs at least two shots, got " + std::to_string(b.shots()));
  if (b.codes.size() != b.shots() || b.files.size() != b.shots())
    return error_at(b.source, "shots, files and exposures disagree in number");
  if (b.levels < 2 || b.levels > 65536) return error_at(b.source, "levels must be 2 … 65536");
  if (Status s = check_image_size(b.source, b.width, b.height); !s) return s;
  for (std::size_t j = 0; j < b.shots(); ++j) {
    const double t = b.exposures[j];
    if (!std::isfinite(t) || t <= 0)
      return error_at(b.files[j], "exposure time " + std::to_string(t) + " is not a positive number of seconds");
    if (j > 0 && t == b.exposures[j - 1])
      return error_at(b.files[j], "exposure " + seconds(t) + " duplicates the previous shot's");
    if (j > 0 && t < b.exposures[j - 1])
      return error_at(b.files[j], "exposure " + seconds(t) + " is shorter than the previous shot's " +
                                      seconds(b.exposures[j - 1]) + " (shots must be in increasing exposure)");
    if (b.codes[j].size() != b.pixels() * 3) return error_at(b.files[j], "wrong number of codes for the size");
  }
  const std::uint16_t top = static_cast<std::uint16_t>(b.levels - 1);
  bool any_black = false, any_white = false;
  for (const auto& shot : b.codes) {
    for (std::uint16_t z : shot) {
      if (z > 0 && z < top) return {};
      any_black |= z == 0;
      any_white |= z >= top;
    }
  }
  if (any_black && !any_white) return error_at(b.source, "every shot is black (all codes 0): nothing to measure");
  if (any_white && !any_black) return error_at(b.source, "every shot is white (all codes clipped): nothing to measure");
  return error_at(b.source, "every code of every shot is black or clipped: nothing to measure");
}

Result<Bracket> read_bracket(const fs::path& sidecar, std::int64_t max_pixels) {
  const std::string where = sidecar.string();
  // No byte cap: a sidecar that parsed before is read still; what its shots cost is bounded below.
  Result<std::string> text = read_input_text(sidecar, kAnyFileSize, "a bracket sidecar");
  if (!text) return text.error();
  Result<Json> parsed = parse_json(*text, sidecar);
  if (!parsed) return parsed.error();
  const Json& doc = *parsed;
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string())
    return error_at(where, "no \"format\": expected \"urushi-bracket 1\"");
  if (doc["format"] != "urushi-bracket 1")
    return error_at(where, "format " + quote_input(doc["format"].get<std::string>()) + " is not \"urushi-bracket 1\"");
  if (!doc.contains("shots") || !doc["shots"].is_array()) return error_at(where, "no \"shots\" array");

  Bracket bracket;
  bracket.source = where;
  const fs::path folder = sidecar.parent_path();
  const auto& shots = doc["shots"];
  if (Status s = check_shot_count(where, shots.size()); !s) return s.error();
  for (std::size_t j = 0; j < shots.size(); ++j) {
    const auto& shot = shots[j];
    const std::string which = where + ": shot " + std::to_string(j + 1);
    if (!shot.is_object() || !shot.contains("file") || !shot["file"].is_string())
      return Error{which + ": no \"file\" name"};
    const std::string file = shot["file"].get<std::string>();
    // Every message about a shot names its file, and a message is one printable line.
    if (std::any_of(file.begin(), file.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
      return Error{which + ": the file name has a control character in it"};
    const std::string named = which + " (" + printable_message(file, kQuotedInputChars) + ")";
    if (!shot.contains("exposure_s")) return Error{named + ": exposure_s missing"};
    if (!shot["exposure_s"].is_number()) return Error{named + ": exposure_s is not a number"};
    if (Status s = add_shot(bracket, folder / file, shot["exposure_s"].get<double>(), shots.size(), max_pixels); !s)
      return s.error();
  }
  if (Status s = validate_bracket(bracket); !s) return s.error();
  return bracket;
}

Result<Bracket> read_jpeg_bracket(const std::vector<fs::path>& jpegs, std::int64_t max_pixels) {
  Bracket bracket;
  bracket.source = jpegs.empty() ? "--jpegs" : jpegs.front().string();
  if (Status s = check_shot_count(bracket.source, jpegs.size()); !s) return s.error();
  std::vector<std::pair<double, fs::path>> sorted;
  for (const fs::path& p : jpegs) {
    auto format = detect_image_format(p);
    if (!format) return format.error();
    if (*format != ImageFormat::Jpeg) return error_at(p.string(), "not a JPEG file (exposures come from EXIF)");
    auto t = read_jpeg_exposure_time(p);
    if (!t) return error_at(p.string(), "no EXIF exposure time");
    sorted.emplace_back(*t, p);
  }
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [t, p] : sorted)
    if (Status s = add_shot(bracket, p, t, sorted.size(), max_pixels); !s) return s.error();
  if (Status s = validate_bracket(bracket); !s) return s.error();
  return bracket;
}

Status check_rect(const std::string& where, const FrameRect& r, int width, int height) {
  if (r.width <= 0 || r.height <= 0) return error_at(where, "the rectangle is empty");
  if (r.x < 0 || r.y < 0 || static_cast<long long>(r.x) + r.width > width ||
      static_cast<long long>(r.y) + r.height > height)
    return error_at(where, "rectangle " + std::to_string(r.x) + "," + std::to_string(r.y) + "," +
                               std::to_string(r.width) + "," + std::to_string(r.height) + " is not inside the " +
                               std::to_string(width) + "x" + std::to_string(height) + " frame");
  return {};
}

}  // namespace urushi
