#include "platform/capture/libcamera_controls.h"

#include <libcamera/control_ids.h>
#include <libcamera/formats.h>
#include <libcamera/version.h>

#include <algorithm>
#include <cmath>

namespace urushi::capture::libcamera_controls {
namespace {

namespace lc = libcamera;

#define URUSHI_LIBCAMERA_AT_LEAST(major, minor) \
  (LIBCAMERA_VERSION_MAJOR > (major) || (LIBCAMERA_VERSION_MAJOR == (major) && LIBCAMERA_VERSION_MINOR >= (minor)))

struct Layout {
  lc::PixelFormat format;
  int bytes;    // per pixel
  int r, g, b;  // byte offsets
};
const Layout kLayouts[] = {{lc::formats::BGR888, 3, 0, 1, 2},
                           {lc::formats::RGB888, 3, 2, 1, 0},
                           {lc::formats::XBGR8888, 4, 0, 1, 2},
                           {lc::formats::XRGB8888, 4, 2, 1, 0}};

const Layout* layout_of(const lc::PixelFormat& f) {
  for (const Layout& l : kLayouts)
    if (l.format == f) return &l;
  return nullptr;
}

}  // namespace

Result<ExposureSetting> accept_exposure(const lc::ControlInfoMap& camera_controls, double exposure_s, double gain,
                                        const std::string& id) {
  ExposureSetting accepted{exposure_s, gain, false};
  const auto exposure = camera_controls.find(&lc::controls::ExposureTime);
  if (exposure == camera_controls.end()) return error_at(id, "has no manual exposure control");
  const double lo = exposure->second.min().get<int32_t>() * 1e-6, hi = exposure->second.max().get<int32_t>() * 1e-6;
  if (hi > lo) {
    accepted.clamped |= exposure_s < lo || exposure_s > hi;
    accepted.exposure_s = std::clamp(exposure_s, lo, hi);
  }
  if (auto it = camera_controls.find(&lc::controls::AnalogueGain); it != camera_controls.end()) {
    const double g_lo = it->second.min().get<float>(), g_hi = it->second.max().get<float>();
    if (g_hi > g_lo) {
      accepted.clamped |= gain < g_lo || gain > g_hi;
      accepted.gain = std::clamp(gain, g_lo, g_hi);
    }
  }
  accepted.exposure_s = std::max(1.0, std::round(accepted.exposure_s * 1e6)) * 1e-6;  // the control is in whole µs
  return accepted;
}

void set_manual_controls(lc::ControlList& c, double exposure_s, double gain) {
  c.set(lc::controls::AeEnable, false);
  c.set(lc::controls::AwbEnable, false);
#if URUSHI_LIBCAMERA_AT_LEAST(0, 5)
  c.set(lc::controls::ExposureTimeMode, lc::controls::ExposureTimeModeManual);
  c.set(lc::controls::AnalogueGainMode, lc::controls::AnalogueGainModeManual);
#endif
  if (exposure_s > 0) c.set(lc::controls::ExposureTime, static_cast<int32_t>(std::lround(exposure_s * 1e6)));
  c.set(lc::controls::AnalogueGain, static_cast<float>(gain));
}

ReadBack read_metadata(const lc::ControlList& metadata, double requested_exposure_s, double requested_gain) {
  ReadBack r{requested_exposure_s, requested_gain, false};
  if (auto t = metadata.get(lc::controls::ExposureTime)) {
    r.exposure_s = *t * 1e-6;
    r.confirmed = true;
  }
  if (auto g = metadata.get(lc::controls::AnalogueGain)) r.gain = *g;
  return r;
}

bool convertible(const lc::PixelFormat& format) {
  return layout_of(format) != nullptr;
}

Result<ImageRgba8> frame_to_image(const std::uint8_t* bytes, std::size_t length, int width, int height, int stride,
                                  const lc::PixelFormat& format, const std::string& id) {
  const Layout* layout = layout_of(format);
  if (!layout) return error_at(id, "frames in " + format.toString() + " are not converted");
  if (width <= 0 || height <= 0 || stride < width * layout->bytes ||
      static_cast<std::size_t>(stride) * (height - 1) + static_cast<std::size_t>(width) * layout->bytes > length)
    return error_at(id, "frame of " + std::to_string(length) + " bytes is smaller than " + std::to_string(width) + "x" +
                            std::to_string(height) + " " + format.toString() + " (wrong frame size)");
  ImageRgba8 image(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = bytes + static_cast<std::size_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = row + x * layout->bytes;
      image.at(x, y) = {p[layout->r], p[layout->g], p[layout->b], 255};
    }
  }
  return image;
}

}  // namespace urushi::capture::libcamera_controls
