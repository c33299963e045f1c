// A camera's response in Debevec & Malik's form (paper §4.1): for each channel, g(z) = ln(E·Δt), the log of the
// exposure that makes the camera output code z. g has one free additive constant per channel; calibration fixes
// it by g(mid) = 0 per channel and, with a grey card, then shifts red and blue so that the card comes out grey
// (see calibrate.h). The response file (text, "urushi-response 1") stores g exactly as used, so a later bracket
// from the same camera merges with the same balance.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi {

struct CameraResponse {
  int levels = 256;
  std::array<std::vector<double>, 3> g;  // per channel R, G, B: levels values, non-decreasing
  std::string balance = "g(mid)=0";      // how the channels' constants were fixed; a comment in the file
};

// Debevec & Malik's hat: exactly zero at the darkest and brightest codes (clipped, so no information),
// rising linearly to the middle. Used both to weight the calibration equations and to merge.
inline double hat_weight(int z, int levels) {
  const int down = levels - 1 - z;
  return static_cast<double>(z < down ? z : down);
}

// Error unless the response has `levels` finite, non-decreasing values per channel that actually rise;
// `where` names the file or the bracket it came from.
Status validate_response(const std::string& where, const CameraResponse& response);

Status write_response(const std::filesystem::path& path, const CameraResponse& response);
Result<CameraResponse> read_response(const std::filesystem::path& path);

}  // namespace urushi
