// Drawing on 8-bit pictures for people to look at: text in a built-in bitmap font, and the few shapes that
// plots, mesh overlays and on-screen counters need (rectangles, antialiased lines, discs).
//
// The font is our own 5×7 design (caps and digits 7 rows tall; lower case 5 rows, with 2 more rows for the
// descenders of g j p q y and for , ; _), so there is no font file to find at run time and no licence to
// carry. Every glyph sits in a cell kGlyphAdvance wide and kGlyphCellHeight tall; its last column and the
// row below the descenders are left blank so that neighbouring letters and lines of text never touch. Text
// is one line: printable ASCII 32–126 draws its glyph, a UTF-8 sequence takes one cell and draws a hollow
// box, as does any other byte. At `scale` s each font pixel becomes an s×s block, so the text stays crisp.
//
// Coordinates are pixels of ImageRgba8, y = 0 the top row. Everything is clipped to the picture: any
// position, however far outside (or NaN, for the floating-point shapes), is safe and draws what falls inside.
// Colours are blended "over" the picture with their alpha (times the antialiasing coverage) on the stored
// 8-bit values, as image viewers and browsers composite, so {0,0,0,128} darkens to half and an opaque colour
// replaces the pixel exactly; a transparent pixel underneath takes the colour and alpha it is given.
#pragma once

#include <string_view>

#include "core/image/image.h"

namespace urushi {

inline constexpr int kGlyphWidth = 5;        // font pixels with ink, per glyph
inline constexpr int kGlyphAdvance = 6;      // from one glyph to the next: one blank column between them
inline constexpr int kGlyphCapHeight = 7;    // capitals and digits; the baseline is below row 6
inline constexpr int kGlyphHeight = 9;       // with descenders: the rows any glyph may ink
inline constexpr int kGlyphCellHeight = 10;  // line pitch: one blank row under the descenders

// Draws `text` with the top-left of its first cell at (x, y).
void draw_text(ImageRgba8& image, int x, int y, std::string_view text, Rgba8 colour, int scale = 1);

// The box any ink of draw_text(.., x, y, text, .., scale) lies in is [x, x + text_width) × [y, y +
// text_height): the cells without the trailing blank column (0 for empty text), and kGlyphHeight rows.
int text_width(std::string_view text, int scale = 1);
int text_height(int scale = 1);

// Whether font pixel (column, row), 0 <= column < kGlyphWidth, 0 <= row < kGlyphHeight, of the glyph for
// byte `c` has ink; for testing the font and for callers that lay glyphs out themselves.
bool glyph_pixel(char c, int column, int row);

// Blends `colour`, with its alpha times `coverage` (0–1), over one pixel; outside the picture it does
// nothing.
void blend_pixel(ImageRgba8& image, int x, int y, Rgba8 colour, float coverage = 1.0f);

// The pixels [x, x + width) × [y, y + height); nothing if either side is not positive.
void fill_rect(ImageRgba8& image, int x, int y, int width, int height, Rgba8 colour);

// An antialiased line of `width` pixels with round ends, between points where pixel (i, j) has its centre
// at (i, j): a line of width 1 from (0, 5) to (9, 5) paints pixels 0–9 of row 5 fully and nothing else.
// Each pixel is covered by the share of its square within width / 2 of the line (exact along the line,
// close at the ends), so a line weighs the same at every slope and position and thin lines do not
// stair-step. Each call blends a pixel once; where the segments of a translucent polyline meet, their ends
// overlap and blend twice.
void draw_line(ImageRgba8& image, double x0, double y0, double x1, double y1, Rgba8 colour, double width = 1);

// An antialiased disc around (cx, cy), pixel centres as for draw_line.
void fill_circle(ImageRgba8& image, double cx, double cy, double radius, Rgba8 colour);

}  // namespace urushi
