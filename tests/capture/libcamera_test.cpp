#include <gtest/gtest.h>

#include "platform/capture/libcamera_backend.h"

namespace urushi::capture {
namespace {

// No camera on the test machines: the manager must start, list nothing, and refuse an id clearly.
TEST(Libcamera, ManagerStartsAndReportsNoCamera) {
  if (!libcamera_built()) GTEST_SKIP() << "libcamera not built in";
  EXPECT_FALSE(libcamera_version().empty());
  auto cameras = list_libcamera_cameras_checked();
  ASSERT_TRUE(cameras.ok()) << cameras.error().message;
  if (!cameras->empty()) GTEST_SKIP() << "a real camera is attached";
  auto camera = open_camera("libcamera:/base/soc/i2c0mux/i2c@1/imx477@1a");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.error().message.find("no such camera (libcamera sees no camera)"), std::string::npos)
      << camera.error().message;
  EXPECT_EQ(camera.error().message.find('\n'), std::string::npos);
  // The shared manager survives being started and stopped repeatedly (one per process is libcamera's rule).
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(list_libcamera_cameras_checked().ok());
}

}  // namespace
}  // namespace urushi::capture
