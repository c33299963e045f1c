// Exposure brackets from a camera (issue 6, paper §4.1): the same view shot several times, one stop apart by
// default, for core/hdr's response recovery and merge.
//
// After every exposure change a camera still delivers frames taken with the old setting (they were already in
// its queue, or the sensor applies a change a few frames late). Those frames are dropped:
//  - with metadata (libcamera, the fixture's metadata mode), until a frame's own exposure is nearer the new
//    setting than the old one;
//  - without, at least queue_depth() + 2 frames, and then until the frame's brightness has moved from the
//    previous shot's by nearer the expected ratio than by none (the median ratio of sRGB-decoded values over
//    pixels well exposed in both) — stale frames of a driver that holds more than it says are caught too;
//  - with a timeout (frames and seconds), past which the bracket fails rather than record a wrong exposure.
// The exposure recorded is the one read back (metadata) or the one the camera accepted, never the request.
//
// Every shot is written as it arrives (shot_K.png, atomically) and the sidecar (bracket.json, core/hdr's
// "urushi-bracket 1", plus "complete": false until the last shot) is rewritten after each, so a camera that
// vanishes or a full disk leaves the shots taken so far, with their exposures, readable by `urushi hdr`.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "platform/capture/camera.h"

namespace urushi::capture {

inline constexpr int kDefaultShots = 9;
inline constexpr double kDefaultStops = 1.0;
inline constexpr double kDefaultSettleTimeout_s = 10.0;  // per exposure change, wall clock
inline constexpr int kMaxSettleFrames = 64;              // frames dropped per change before giving up

struct BracketOptions {
  int shots = kDefaultShots;
  double middle_exposure_s = 1.0 / 32;
  double stops = kDefaultStops;  // between neighbouring shots
  double gain = 1;
  double settle_timeout_s = kDefaultSettleTimeout_s;
  int max_settle_frames = kMaxSettleFrames;
};

// The requested exposures, shortest first: middle · 2^(stops·(k − (shots−1)/2)).
std::vector<double> bracket_exposures(const BracketOptions& options);

// An exposure time as photographers write it: "1/250 s" below a second, "2 s" above.
std::string exposure_text(double seconds);

struct Shot {
  std::string file;        // name inside the folder
  double requested_s = 0;  // what was asked for
  double exposure_s = 0;   // what was recorded: read back or accepted
  double gain = 1;
  bool confirmed = false;  // exposure_s came from the frame's metadata
  bool clamped = false;    // the camera could not give what was asked
  int dropped = 0;         // stale frames dropped before this shot
};

struct BracketResult {
  std::vector<Shot> shots;
  std::vector<std::string> notes;  // one line each: clamping, shots skipped as duplicates
  std::filesystem::path sidecar;
};

// Called after each shot is on disk: (shot, index, planned shot count).
using ShotCallback = std::function<void(const Shot&, int, int)>;

// Takes the bracket into `folder` (created if missing) from a configured camera. The error is one line naming
// the camera or file and saying how many shots were kept in `folder`.
Result<BracketResult> take_bracket(Camera& camera, const BracketOptions& options, const std::filesystem::path& folder,
                                   const ShotCallback& on_shot = {});

// Whether `sidecar` was written by take_bracket and marked incomplete.
bool bracket_incomplete(const std::filesystem::path& sidecar);

}  // namespace urushi::capture
