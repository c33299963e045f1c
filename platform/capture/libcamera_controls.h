// The parts of the libcamera backend that need libcamera's types but no camera: what a still request asks of the
// sensor, what the camera's control ranges make of a requested exposure, what a completed request's metadata
// says it was taken with, and a frame buffer's bytes as a picture. Kept apart from libcamera_camera.cpp so that
// the tests, on machines without a camera, run exactly the code a real camera would.
#pragma once

#include <libcamera/controls.h>
#include <libcamera/pixel_format.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/result.h"
#include "platform/capture/camera.h"

namespace urushi::capture::libcamera_controls {

// Clamps to the camera's ExposureTime (µs, int32) and AnalogueGain (float) ranges and rounds the exposure to
// whole microseconds, as the control takes it. A camera without ExposureTime cannot bracket: an error naming
// `id`. A range whose max is not above its min (drivers that report none) is not applied.
Result<ExposureSetting> accept_exposure(const libcamera::ControlInfoMap& camera_controls, double exposure_s,
                                        double gain, const std::string& id);

// Manual exposure, gain and white balance for one request: AeEnable off (plus ExposureTimeMode and
// AnalogueGainMode manual from libcamera 0.5, where AeEnable alone no longer suffices), ExposureTime in µs when
// exposure_s > 0, AnalogueGain. AwbEnable off keeps the colour balance of the whole bracket the same.
void set_manual_controls(libcamera::ControlList& request_controls, double exposure_s, double gain);

// What a completed request carries: the exposure from its metadata where the pipeline reports it
// (confirmed), else the setting requested for it.
struct ReadBack {
  double exposure_s = 0;
  double gain = 1;
  bool confirmed = false;
};
ReadBack read_metadata(const libcamera::ControlList& metadata, double requested_exposure_s, double requested_gain);

// The 8-bit RGB formats urushi converts itself (BGR888, RGB888, XBGR8888, XRGB8888, byte order as libcamera's
// DRM fourccs define them).
bool convertible(const libcamera::PixelFormat& format);
// One plane of `length` bytes, rows `stride` apart, to a top-down RGBA picture; a plane too small for its size
// is an error naming `id`.
Result<ImageRgba8> frame_to_image(const std::uint8_t* bytes, std::size_t length, int width, int height, int stride,
                                  const libcamera::PixelFormat& format, const std::string& id);

}  // namespace urushi::capture::libcamera_controls
