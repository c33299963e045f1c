#include "core/image/text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace urushi {
namespace {

// The font, one glyph per line from ' ' (32) to '~' (126): its rows top to bottom, '#' ink and '.' blank,
// separated by spaces; rows left out at the end are blank. Rows 0–6 stand on the baseline, rows 7–8 are for
// descenders. Shapes that 5×7 fonts tend to confuse are kept apart on purpose: zero is slashed (O is not),
// 1 has a flag and l a foot while I has serifs both ends, and the hyphen is shorter than the plus and equals.
constexpr std::array<std::string_view, 95> kGlyphArt = {
    "",                                                       // space
    "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",              // !
    ".#.#. .#.#. .#.#.",                                      // "
    ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",              // #
    "..#.. .#### #.#.. .###. ..#.# ####. ..#..",              // $
    "##..# ##..# ...#. ..#.. .#... #..## #..##",              // %
    ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",              // &
    "..#.. ..#.. ..#..",                                      // '
    "...#. ..#.. .#... .#... .#... ..#.. ...#.",              // (
    ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",              // )
    "..... ..#.. #.#.# .###. #.#.# ..#..",                    // *
    "..... ..#.. ..#.. ##### ..#.. ..#..",                    // +
    "..... ..... ..... ..... ..... .##.. .##.. ..#.. .#...",  // ,
    "..... ..... ..... .###.",                                // -
    "..... ..... ..... ..... ..... .##.. .##..",              // .
    "....# ....# ...#. ..#.. .#... #.... #....",              // /
    ".###. #...# #..## #.#.# ##..# #...# .###.",              // 0
    "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",              // 1
    ".###. #...# ....# ...#. ..#.. .#... #####",              // 2
    "##### ...#. ..#.. ...#. ....# #...# .###.",              // 3
    "...#. ..##. .#.#. #..#. ##### ...#. ...#.",              // 4
    "##### #.... ####. ....# ....# #...# .###.",              // 5
    "..##. .#... #.... ####. #...# #...# .###.",              // 6
    "##### ....# ...#. ..#.. .#... .#... .#...",              // 7
    ".###. #...# #...# .###. #...# #...# .###.",              // 8
    ".###. #...# #...# .#### ....# ...#. .##..",              // 9
    "..... .##.. .##.. ..... ..... .##.. .##..",              // :
    "..... .##.. .##.. ..... ..... .##.. .##.. ..#.. .#...",  // ;
    "...#. ..#.. .#... #.... .#... ..#.. ...#.",              // <
    "..... ..... ##### ..... #####",                          // =
    ".#... ..#.. ...#. ....# ...#. ..#.. .#...",              // >
    ".###. #...# ....# ...#. ..#.. ..... ..#..",              // ?
    ".###. #...# #.### #.#.# #.### #.... .####",              // @
    ".###. #...# #...# ##### #...# #...# #...#",              // A
    "####. #...# #...# ####. #...# #...# ####.",              // B
    ".###. #...# #.... #.... #.... #...# .###.",              // C
    "###.. #..#. #...# #...# #...# #..#. ###..",              // D
    "##### #.... #.... ####. #.... #.... #####",              // E
    "##### #.... #.... ####. #.... #.... #....",              // F
    ".###. #...# #.... #.### #...# #...# .####",              // G
    "#...# #...# #...# ##### #...# #...# #...#",              // H
    ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",              // I
    "..### ...#. ...#. ...#. ...#. #..#. .##..",              // J
    "#...# #..#. #.#.. ##... #.#.. #..#. #...#",              // K
    "#.... #.... #.... #.... #.... #.... #####",              // L
    "#...# ##.## #.#.# #.#.# #...# #...# #...#",              // M
    "#...# #...# ##..# #.#.# #..## #...# #...#",              // N
    ".###. #...# #...# #...# #...# #...# .###.",              // O
    "####. #...# #...# ####. #.... #.... #....",              // P
    ".###. #...# #...# #...# #.#.# #..#. .##.#",              // Q
    "####. #...# #...# ####. #.#.. #..#. #...#",              // R
    ".###. #...# #.... .###. ....# #...# .###.",              // S
    "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",              // T
    "#...# #...# #...# #...# #...# #...# .###.",              // U
    "#...# #...# #...# #...# #...# .#.#. ..#..",              // V
    "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",              // W
    "#...# #...# .#.#. ..#.. .#.#. #...# #...#",              // X
    "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",              // Y
    "##### ....# ...#. ..#.. .#... #.... #####",              // Z
    ".###. .#... .#... .#... .#... .#... .###.",              // [
    "#.... #.... .#... ..#.. ...#. ....# ....#",              // backslash
    ".###. ...#. ...#. ...#. ...#. ...#. .###.",              // ]
    "..#.. .#.#. #...#",                                      // ^
    "..... ..... ..... ..... ..... ..... ..... #####",        // _
    ".#... ..#..",                                            // `
    "..... ..... .###. ....# .#### #...# .####",              // a
    "#.... #.... #.##. ##..# #...# #...# ####.",              // b
    "..... ..... .###. #.... #.... #...# .###.",              // c
    "....# ....# .##.# #..## #...# #...# .####",              // d
    "..... ..... .###. #...# ##### #.... .###.",              // e
    "..##. .#..# .#... ###.. .#... .#... .#...",              // f
    "..... ..... .#### #...# #...# #...# .#### ....# .###.",  // g
    "#.... #.... #.##. ##..# #...# #...# #...#",              // h
    "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.",              // i
    "...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##..",  // j
    "#.... #.... #..#. #.#.. ##... #.#.. #..#.",              // k
    ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. ...##",              // l
    "..... ..... ##.#. #.#.# #.#.# #...# #...#",              // m
    "..... ..... #.##. ##..# #...# #...# #...#",              // n
    "..... ..... .###. #...# #...# #...# .###.",              // o
    "..... ..... ####. #...# #...# #...# ####. #.... #....",  // p
    "..... ..... .#### #...# #...# #...# .#### ....# ....#",  // q
    "..... ..... #.##. ##..# #.... #.... #....",              // r
    "..... ..... .###. #.... .###. ....# ####.",              // s
    ".#... .#... ###.. .#... .#... .#..# ..##.",              // t
    "..... ..... #...# #...# #...# #..## .##.#",              // u
    "..... ..... #...# #...# #...# .#.#. ..#..",              // v
    "..... ..... #...# #...# #.#.# #.#.# .#.#.",              // w
    "..... ..... #...# .#.#. ..#.. .#.#. #...#",              // x
    "..... ..... #...# #...# #...# #...# .#### ....# .###.",  // y
    "..... ..... ##### ...#. ..#.. .#... #####",              // z
    "...## ..#.. ..#.. ##... ..#.. ..#.. ...##",              // {
    "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",        // |
    "##... ..#.. ..#.. ...## ..#.. ..#.. ##...",              // }
    "..... ..... .#... #.#.# ...#.",                          // ~
};

// Drawn for bytes outside 32–126 and for each UTF-8 sequence, so unsupported text shows as missing rather
// than vanishing.
constexpr std::string_view kReplacementArt = "##### #...# #...# #...# #...# #...# #####";

// One glyph: bit (4 - column) of row `row` is the ink at that column.
using GlyphRows = std::array<std::uint8_t, kGlyphHeight>;

// Throwing in a constant expression stops the build, so a malformed row in the art is a compile error.
consteval GlyphRows parse_glyph(std::string_view art) {
  GlyphRows rows{};
  std::size_t row = 0, column = 0;
  for (char c : art) {
    if (c == ' ') {
      if (column != kGlyphWidth) throw "glyph row is not 5 wide";
      ++row;
      column = 0;
      continue;
    }
    if (row >= rows.size() || column >= kGlyphWidth || (c != '#' && c != '.')) throw "bad glyph art";
    if (c == '#') rows[row] |= static_cast<std::uint8_t>(1u << (kGlyphWidth - 1 - column));
    ++column;
  }
  if (column != 0 && column != kGlyphWidth) throw "glyph row is not 5 wide";
  return rows;
}

consteval std::array<GlyphRows, 95> parse_font() {
  std::array<GlyphRows, 95> font{};
  for (std::size_t i = 0; i < font.size(); ++i) font[i] = parse_glyph(kGlyphArt[i]);
  return font;
}

constexpr std::array<GlyphRows, 95> kFont = parse_font();
constexpr GlyphRows kReplacement = parse_glyph(kReplacementArt);

const GlyphRows& glyph(unsigned char c) {
  if (c >= 32 && c <= 126) return kFont[c - 32];
  return kReplacement;
}

// UTF-8 continuation bytes add nothing: the sequence's lead byte already took the cell.
bool takes_cell(unsigned char c) {
  return (c & 0xC0) != 0x80;
}

std::uint8_t to_code(float value) {
  return static_cast<std::uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);
}

// Pixel ranges are clamped in 64 bits so that positions near INT_MAX cannot overflow.
struct Span {
  int begin = 0, end = 0;
};

Span clip(long long begin, long long end, int size) {
  return {static_cast<int>(std::clamp<long long>(begin, 0, size)),
          static_cast<int>(std::clamp<long long>(end, 0, size))};
}

// A floating-point range of pixel centres, widened to whole pixels and clipped; NaN gives nothing.
Span clip(double begin, double end, int size) {
  if (!(begin <= end)) return {};
  const double first = std::clamp(std::floor(begin), -1.0, static_cast<double>(size));
  const double last = std::clamp(std::ceil(end), -1.0, static_cast<double>(size));
  return clip(static_cast<long long>(first), static_cast<long long>(last) + 1, size);
}

// How much of a unit pixel square lies on the near side of a line at signed distance z from its centre, for a
// line whose normal is (a, b) up to sign. Along the normal the square's area is spread as the sum of two
// uniform spreads a and b wide: a trapezoid, whose integral is this piecewise quadratic. Taking the
// difference at both edges of a stroke gives the exact area of the pixel inside it, so the sum over a column
// is the same wherever the line crosses it: lines keep an even weight and do not "rope" near 45 degrees.
double square_area_below(double z, double a, double b) {
  if (a < b) std::swap(a, b);
  if (b < 1e-9) return std::clamp(z / a + 0.5, 0.0, 1.0);
  const double s = z + (a + b) / 2;  // from the start of the spread
  if (s <= 0) return 0;
  if (s <= b) return s * s / (2 * a * b);
  if (s <= a) return (s - b / 2) / a;
  if (s < a + b) return 1 - (a + b - s) * (a + b - s) / (2 * a * b);
  return 1;
}

}  // namespace

bool glyph_pixel(char c, int column, int row) {
  if (column < 0 || column >= kGlyphWidth || row < 0 || row >= kGlyphHeight) return false;
  return (glyph(static_cast<unsigned char>(c))[row] >> (kGlyphWidth - 1 - column)) & 1u;
}

void blend_pixel(ImageRgba8& image, int x, int y, Rgba8 colour, float coverage) {
  if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) return;
  const float alpha = colour.a / 255.0f * std::clamp(coverage, 0.0f, 1.0f);
  if (!(alpha > 0.0f)) return;
  Rgba8& pixel = image.at(x, y);
  if (alpha >= 1.0f) {
    pixel = colour;
    return;
  }
  // Non-premultiplied "over": the destination's colour counts in proportion to its own alpha.
  const float under = pixel.a / 255.0f * (1.0f - alpha);
  const float out = alpha + under;
  auto mix = [&](std::uint8_t source, std::uint8_t destination) {
    return to_code((source * alpha + destination * under) / out);
  };
  pixel = {mix(colour.r, pixel.r), mix(colour.g, pixel.g), mix(colour.b, pixel.b), to_code(out * 255.0f)};
}

void fill_rect(ImageRgba8& image, int x, int y, int width, int height, Rgba8 colour) {
  if (width <= 0 || height <= 0) return;
  const Span columns = clip(static_cast<long long>(x), static_cast<long long>(x) + width, image.width());
  const Span rows = clip(static_cast<long long>(y), static_cast<long long>(y) + height, image.height());
  for (int row = rows.begin; row < rows.end; ++row) {
    for (int column = columns.begin; column < columns.end; ++column) blend_pixel(image, column, row, colour);
  }
}

int text_height(int scale) {
  return kGlyphHeight * std::max(scale, 1);
}

int text_width(std::string_view text, int scale) {
  const int cells = static_cast<int>(
      std::count_if(text.begin(), text.end(), [](char c) { return takes_cell(static_cast<unsigned char>(c)); }));
  return cells == 0 ? 0 : (cells * kGlyphAdvance - 1) * std::max(scale, 1);
}

void draw_text(ImageRgba8& image, int x, int y, std::string_view text, Rgba8 colour, int scale) {
  scale = std::max(scale, 1);
  long long left = x;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (!takes_cell(byte)) continue;
    if (left >= image.width()) break;
    if (left + kGlyphWidth * scale > 0) {
      const GlyphRows& rows = glyph(byte);
      for (int row = 0; row < kGlyphHeight; ++row) {
        for (int column = 0; column < kGlyphWidth; ++column) {
          if (!((rows[row] >> (kGlyphWidth - 1 - column)) & 1u)) continue;
          // Positions that do not fit in an int are far outside the picture, and fill_rect ignores them.
          const long long px = left + static_cast<long long>(column) * scale;
          const long long py = static_cast<long long>(y) + static_cast<long long>(row) * scale;
          if (px >= image.width() || py >= image.height() || px + scale <= 0 || py + scale <= 0) continue;
          fill_rect(image, static_cast<int>(px), static_cast<int>(py), scale, scale, colour);
        }
      }
    }
    left += static_cast<long long>(kGlyphAdvance) * scale;
  }
}

void draw_line(ImageRgba8& image, double x0, double y0, double x1, double y1, Rgba8 colour, double width) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  if (!(width > 0) || !std::isfinite(width)) return;
  const double dx = x1 - x0, dy = y1 - y0;
  const double length_squared = dx * dx + dy * dy;
  const double length = std::sqrt(length_squared);
  // The pixel square's extents along the line's normal; a zero-length line is drawn as if horizontal.
  const double along_x = length > 0 ? std::abs(dx) / length : 1.0;
  const double along_y = length > 0 ? std::abs(dy) / length : 0.0;
  const double half = width / 2;
  // Beyond `reach` from the segment no part of a pixel is within `half` of it.
  const double reach = half + (along_x + along_y) / 2;
  const Span rows = clip(std::min(y0, y1) - reach, std::max(y0, y1) + reach, image.height());
  for (int row = rows.begin; row < rows.end; ++row) {
    // The part of the segment within `reach` of this row, widened by `reach`, bounds the pixels it touches;
    // this keeps long lines proportional to their length rather than to their bounding box.
    double t_begin = 0, t_end = 1;
    if (dy != 0) {
      t_begin = std::clamp((row - reach - y0) / dy, 0.0, 1.0);
      t_end = std::clamp((row + reach - y0) / dy, 0.0, 1.0);
      if (t_begin > t_end) std::swap(t_begin, t_end);
    }
    const double xa = x0 + dx * t_begin, xb = x0 + dx * t_end;
    const Span columns = clip(std::min(xa, xb) - reach, std::max(xa, xb) + reach, image.width());
    for (int column = columns.begin; column < columns.end; ++column) {
      const double px = column - x0, py = row - y0;
      const double t = length_squared > 0 ? std::clamp((px * dx + py * dy) / length_squared, 0.0, 1.0) : 0.0;
      const double distance = std::hypot(px - t * dx, py - t * dy);
      const double coverage =
          square_area_below(distance + half, along_x, along_y) - square_area_below(distance - half, along_x, along_y);
      if (coverage > 0) blend_pixel(image, column, row, colour, static_cast<float>(coverage));
    }
  }
}

void fill_circle(ImageRgba8& image, double cx, double cy, double radius, Rgba8 colour) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius > 0) || !std::isfinite(radius)) return;
  const double reach = radius + 0.5;
  const Span rows = clip(cy - reach, cy + reach, image.height());
  const Span columns = clip(cx - reach, cx + reach, image.width());
  for (int row = rows.begin; row < rows.end; ++row) {
    for (int column = columns.begin; column < columns.end; ++column) {
      const double coverage = reach - std::hypot(column - cx, row - cy);
      if (coverage > 0) blend_pixel(image, column, row, colour, static_cast<float>(std::min(coverage, 1.0)));
    }
  }
}

}  // namespace urushi
