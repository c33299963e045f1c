// A simulated camera for the HDR fixtures (paper section 4.1: the item and its samples are photographed as
// exposure brackets and merged to radiance by Debevec's method). What a Debevec–Malik calibration has to undo is
// modelled explicitly, each step with a named parameter:
//
//   sensor exposure    H = E * dt            E: scene radiance (linear RGB, the units of truth_radiance.exr)
//   relative exposure  x = H / H_sat         per channel (H_sat differs per channel: the sensor's colour balance)
//   electrons          n = x * full_well + shot noise (Poisson ~ normal, variance = n) + read noise (normal)
//   clipping           x' = clamp(n / full_well, 0, 1)       (full well: nothing above saturation)
//   response           v = shoulder(toe_gamma(x'))           per channel, see ChannelResponse
//   quantisation       code = round(v * (levels - 1))        levels = 256 (8-bit PNG) or 65536 (16-bit PNG)
//
// The response is deliberately not sRGB: each channel has its own gamma, a linear toe of its own length and a
// compressive shoulder of its own strength, so a calibration that assumes one curve for all channels fails
// visibly. true_log_response() reports g(z) = ln(H) for the H whose noise-free code is z, which is the quantity
// Debevec–Malik recover (up to one additive constant per channel).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"

namespace urushi::synth {

// One channel's curve from relative exposure x in [0, 1] to signal v in [0, 1]:
//   toe_gamma(x) = x * slope                          for x <  toe   (linear toe, like sRGB's)
//                = (1 + a) * x^(1/gamma) - a           for x >= toe
// with a and slope fixed by matching value and slope at x = toe (a C1 curve), then
//   shoulder(y)  = (1 + s) * y / (y + s)               (1 -> 1; slope (1+s)/s at black, s/(1+s) at white)
// Both pieces are strictly increasing and invertible in closed form.
struct ChannelResponse {
  double gamma = 2.2;
  double toe = 0.003;
  double shoulder = 3.0;  // s: smaller = stronger highlight compression

  double signal(double x) const;         // x in [0, 1] -> v in [0, 1]
  double exposure(double signal) const;  // the inverse: v in [0, 1] -> x in [0, 1]
};

struct CameraModel {
  // Red, green, blue.
  std::array<ChannelResponse, 3> response{ChannelResponse{2.0, 0.004, 2.5}, ChannelResponse{2.35, 0.002, 4.0},
                                          ChannelResponse{1.8, 0.006, 1.6}};
  // Sensor exposure E*dt (radiance x seconds) that fills the well, per channel.
  std::array<double, 3> saturation_exposure{0.011, 0.010, 0.008};
  double full_well = 12000;  // electrons at saturation
  double read_noise = 4.0;   // electrons, standard deviation
  bool noise = true;         // off: the noise-free expected picture (tests)

  // The noise-free code of channel c (0 = red) at sensor exposure E*dt, as a real number in [0, levels - 1].
  double expected_code(int channel, double sensor_exposure, int levels = 256) const;
  // g(z) = ln(E*dt) whose noise-free code is z, for z = 0 .. 255; the end codes, which stand for a range of
  // exposures, use the clipping thresholds z = 0.5 and 254.5 instead.
  std::array<std::vector<double>, 3> true_log_response(int levels = 256) const;
};

// One shot of `radiance` (linear RGB; alpha ignored) with exposure time `exposure_s`. `shot` selects the
// noise stream so that shots of one bracket have independent noise; the result does not depend on `threads`.
ImageRgba8 shoot8(const CameraModel& camera, const ImageRgbaF& radiance, double exposure_s, std::uint64_t seed,
                  std::uint64_t shot, unsigned threads = 0);
ImageRgba16 shoot16(const CameraModel& camera, const ImageRgbaF& radiance, double exposure_s, std::uint64_t seed,
                    std::uint64_t shot, unsigned threads = 0);

// Exposure times t0 * 2^k, k = 0 .. count-1: a bracket one stop apart.
std::vector<double> bracket_exposures(double shortest_s, int count);

struct BracketOptions {
  std::vector<double> exposures_s;  // strictly increasing
  std::string prefix = "shot_";     // files prefix0.png, prefix1.png, ...
  bool sixteen_bit = false;
  std::uint64_t seed = 1;
  unsigned threads = 0;
};

// Shoots the bracket into `folder` (created if missing) as PNGs plus the sidecar bracket.json
// ({"format": "urushi-bracket 1", "shots": [{"file", "exposure_s"}...]}); every file is written atomically.
Status write_bracket(const std::filesystem::path& folder, const CameraModel& camera, const ImageRgbaF& radiance,
                     const BracketOptions& options);

// The response file format of `urushi hdr calibrate` ("urushi-response 1", levels, one line per code).
std::string format_response_file(const std::array<std::vector<double>, 3>& log_response);

}  // namespace urushi::synth
