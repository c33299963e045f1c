// The V4L2 backend when it is not built (URUSHI_WITH_V4L2=OFF, or no <linux/videodev2.h>).
#include "platform/capture/camera.h"

namespace urushi::capture {

std::vector<CameraInfo> list_v4l2_cameras() {
  return {};
}
Result<std::unique_ptr<Camera>> open_v4l2_camera(const std::string& device_path) {
  return error_at(device_path, "V4L2 support is not built in (configure with -DURUSHI_WITH_V4L2=ON on Linux)");
}

}  // namespace urushi::capture
