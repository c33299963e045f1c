// What the libcamera backend adds to camera.h, for `urushi capture --list` and the tests: whether it was built,
// libcamera's version, and the camera list with the manager's own failure as an error rather than an empty list.
#pragma once

#include <string>
#include <vector>

#include "core/base/result.h"
#include "platform/capture/camera.h"

namespace urushi::capture {

bool libcamera_built();
std::string libcamera_version();  // "" when not built
Result<std::vector<CameraInfo>> list_libcamera_cameras_checked();

}  // namespace urushi::capture
