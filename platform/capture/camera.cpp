// The registry: one list of every backend's cameras, and open_camera dispatching on the id's prefix.
#include "platform/capture/camera.h"

#include <optional>

#include "platform/capture/fixture_camera.h"

namespace urushi::capture {

std::vector<CameraInfo> list_cameras() {
  std::vector<CameraInfo> all = list_v4l2_cameras();
  std::vector<CameraInfo> more = list_libcamera_cameras();
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

Result<std::unique_ptr<Camera>> open_camera(const std::string& id) {
  auto after = [&](const std::string& prefix) -> std::optional<std::string> {
    if (id.rfind(prefix, 0) != 0) return std::nullopt;
    return id.substr(prefix.size());
  };
  if (auto path = after("v4l2:")) return open_v4l2_camera(*path);
  if (auto name = after("libcamera:")) return open_libcamera_camera(*name);
  if (auto rest = after("fixture:")) {
    auto parsed = parse_fixture_id(*rest);
    if (!parsed) return parsed.error();
    return open_fixture_camera(parsed->first, parsed->second);
  }
  return Error{"camera '" + id + "': unknown kind (ids start with v4l2:, libcamera: or fixture:; see --list)"};
}

}  // namespace urushi::capture
