// libcamera not built in (URUSHI_WITH_LIBCAMERA off, or libcamera-dev missing): lists nothing, refuses to open.
#include "platform/capture/camera.h"
#include "platform/capture/libcamera_backend.h"

namespace urushi::capture {

bool libcamera_built() {
  return false;
}
std::string libcamera_version() {
  return "";
}
Result<std::vector<CameraInfo>> list_libcamera_cameras_checked() {
  return Error{"libcamera: not built in (configure with libcamera-dev installed and URUSHI_WITH_LIBCAMERA=ON)"};
}
std::vector<CameraInfo> list_libcamera_cameras() {
  return {};
}
Result<std::unique_ptr<Camera>> open_libcamera_camera(const std::string& camera_id) {
  return Error{
      "libcamera:" + camera_id +
      ": libcamera support not built in (configure with libcamera-dev installed and URUSHI_WITH_LIBCAMERA=ON)"};
}

}  // namespace urushi::capture
