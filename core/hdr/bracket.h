// An exposure bracket: the same view shot several times, each with its own exposure time, read from a sidecar
// file (urushi-bracket 1, JSON) or from JPEGs whose exposure comes from EXIF. Shots are kept as the camera's
// integer codes per channel, not as floats: Debevec & Malik's response recovery (paper §4.1) is a function of
// the code, and the merge looks g and the hat weight up by code.
//
// 16-bit PNG shots are binned to kLevels16 = 1024 codes (the top ten bits): a response with 65536 unknowns would
// make the least-squares system 4096 times larger for precision that real sensors' noise does not have, while
// 1024 levels still keep two more bits than 8-bit shots. Mixing 8-bit and 16-bit shots is refused.
//
// A sidecar is a list a user can lengthen at will (20,000 entries naming one PNG once took 3.9 GB), so what a
// bracket may cost is bounded before its shots are decoded: at most kMaxBracketShots shots, each within the
// pixel budget of core/image/image_limits.h, and all of them together within kBracketPixelFactor budgets
// (by default 537 MP of shots, 3.2 GB of codes at 6 bytes a pixel: nine 45 MP frames fit).
//
// Every check happens here, once, so calibration and merging can trust a Bracket: at least two shots, all the
// same size, exposures positive and strictly increasing, every file readable, and at least one code strictly
// between black and white somewhere (an all-black or all-white bracket carries no information).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/image/image_limits.h"

namespace urushi {

inline constexpr int kLevels8 = 256;
inline constexpr int kLevels16 = 1024;

// Debevec & Malik need a few shots a stop or two apart; a camera's widest auto-bracket is 9 to 15 shots, and
// a hand-made sweep of 1/8000 s to 30 s in third stops is 54.
inline constexpr std::size_t kMaxBracketShots = 64;
// All shots' pixels together, in units of the per-shot pixel budget.
inline constexpr std::int64_t kBracketPixelFactor = 8;

struct Bracket {
  int width = 0;
  int height = 0;
  int levels = kLevels8;                          // codes run 0 … levels−1
  std::string source;                             // the sidecar (or first JPEG), for messages
  std::vector<std::string> files;                 // one per shot, for messages
  std::vector<double> exposures;                  // seconds, strictly increasing
  std::vector<std::vector<std::uint16_t>> codes;  // per shot: width·height·3 codes, RGB interleaved, rows top first

  std::size_t shots() const { return exposures.size(); }
  std::size_t pixels() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

// Validates a bracket built in memory (the same checks the readers make); `bracket.source` names it in errors.
Status validate_bracket(const Bracket& bracket);

// The sidecar's shots, file names relative to its folder. `max_pixels` is the budget of one shot; the shots
// together may have kBracketPixelFactor times as many, checked once the first shot's size is known.
Result<Bracket> read_bracket(const std::filesystem::path& sidecar, std::int64_t max_pixels = kDefaultPixelBudget);

// JPEGs with EXIF ExposureTime, in any order: they are sorted by exposure (a camera's file order says nothing).
Result<Bracket> read_jpeg_bracket(const std::vector<std::filesystem::path>& jpegs,
                                  std::int64_t max_pixels = kDefaultPixelBudget);

// An axis-aligned rectangle of pixels, for the grey card of --neutral.
struct FrameRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// Error unless `rect` is non-empty and lies inside width × height; `where` names the option.
Status check_rect(const std::string& where, const FrameRect& rect, int width, int height);

}  // namespace urushi
