// Cameras for on-site capture (issue 6, paper §4.1): a curator points a fixed camera at the item and at each
// colour sample, and urushi takes exposure brackets with manual exposure and gain. One small interface over
// three backends — V4L2 (USB/UVC cameras), libcamera (Raspberry Pi class cameras) and a fixture source that
// serves a folder of frames with their exposures, so the whole flow runs without a camera — each built only
// where its library is present.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"

namespace urushi::capture {

struct CameraInfo {
  std::string id;       // what open_camera takes: "v4l2:/dev/video0", "libcamera:<id>", "fixture:<folder>"
  std::string name;     // the device's own name, for people
  std::string backend;  // "v4l2", "libcamera", "fixture"
};

struct FrameFormat {
  std::string fourcc;  // "YUYV", "MJPG", "NV12", …
  int width = 0, height = 0;
  std::vector<double> frame_rates;  // frames per second the device offers at this size (empty: unknown)
};

struct ControlRange {
  std::string name;  // "exposure_s", "gain", …
  double min = 0, max = 0, step = 0, value = 0;
};

// What the device accepted: requests are clamped to its range and quantised to its steps.
struct ExposureSetting {
  double exposure_s = 0;
  double gain = 1;
  bool clamped = false;  // the request was outside the device's range
};

struct Frame {
  ImageRgba8 image;       // converted to sRGB-encoded RGB (the device's colorimetry applied), top-down
  double exposure_s = 0;  // the exposure this frame was taken with: read back (metadata) where the device
                          // reports it, else the last setting the device accepted
  double gain = 1;
  bool exposure_confirmed = false;  // exposure_s came from the frame's own metadata
  std::uint64_t sequence = 0;       // the device's frame counter
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual const CameraInfo& info() const = 0;
  virtual std::vector<FrameFormat> formats() = 0;
  virtual std::vector<ControlRange> controls() = 0;
  // Chooses the pixel format and size and starts streaming; errors name the device and the format.
  virtual Status configure(const FrameFormat& format) = 0;
  // Manual exposure and gain, with automatic exposure, gain and white balance off.
  virtual Result<ExposureSetting> set_exposure(double exposure_s, double gain) = 0;
  // The next frame. A camera that vanished is an error naming it; so is a timeout.
  virtual Result<Frame> capture(double timeout_s) = 0;
  // How many frames the device may already hold, taken with the previous setting, after set_exposure.
  virtual int queue_depth() const = 0;
};

// Every camera of every backend built in (an empty list is not an error).
std::vector<CameraInfo> list_cameras();
// Opens a camera by its id (CameraInfo::id); errors name the id and the problem (no such device, busy, …).
Result<std::unique_ptr<Camera>> open_camera(const std::string& id);

// The backends, for list_cameras/open_camera; a backend that is not built in lists nothing and refuses to open.
std::vector<CameraInfo> list_v4l2_cameras();
Result<std::unique_ptr<Camera>> open_v4l2_camera(const std::string& device_path);
std::vector<CameraInfo> list_libcamera_cameras();
Result<std::unique_ptr<Camera>> open_libcamera_camera(const std::string& camera_id);
// A folder holding a bracket sidecar (core/hdr's "urushi-bracket 1") and its shots.
Result<std::unique_ptr<Camera>> open_fixture_camera(const std::filesystem::path& folder);

}  // namespace urushi::capture
