// The V4L2 Camera (issue 6) over any V4l2Io: the kernel for list_v4l2_cameras/open_v4l2_camera of camera.h,
// or the emulated device in the tests — the camera code cannot tell which.
//
// How it works: mmap streaming with kBufferCount buffers, all queued to the driver except while one frame is
// being converted, so queue_depth() is the number of frames the device may already hold when the exposure
// changes. Exposure is V4L2_CID_EXPOSURE_ABSOLUTE in 100 µs units; drivers cap it by the frame interval, so a
// long exposure first picks the fastest frame interval that is long enough (streaming is stopped for that:
// most drivers refuse S_PARM while streaming). What capture() reports is the control read back (G_CTRL),
// since V4L2 frames carry no exposure metadata — exposure_confirmed is always false, and the frames still in
// the queue after a change were taken with the old setting (bracketing drops them).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "platform/capture/camera.h"
#include "platform/capture/v4l2_io.h"

namespace urushi::capture {

inline constexpr int kV4l2BufferCount = 4;

std::vector<CameraInfo> list_v4l2_cameras(V4l2Io& io);
Result<std::unique_ptr<Camera>> open_v4l2_camera(std::shared_ptr<V4l2Io> io, const std::string& device_path);

}  // namespace urushi::capture
