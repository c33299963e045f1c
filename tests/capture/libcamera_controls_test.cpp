// The libcamera backend's requests, clamping, read-back and frame conversion, exercised on libcamera's own
// ControlInfoMap / ControlList types as a camera would fill them: no hardware needed.
#include "platform/capture/libcamera_controls.h"

#include <gtest/gtest.h>
#include <libcamera/control_ids.h>
#include <libcamera/formats.h>

#include <vector>

namespace urushi::capture::libcamera_controls {
namespace {

namespace lc = libcamera;

// An IMX477-like sensor: 31 µs … 0.5 s exposure, gain 1 … 22.
lc::ControlInfoMap sensor_controls(bool with_exposure = true) {
  lc::ControlInfoMap::Map map;
  if (with_exposure)
    map.emplace(&lc::controls::ExposureTime, lc::ControlInfo(int32_t{31}, int32_t{500000}, int32_t{20000}));
  map.emplace(&lc::controls::AnalogueGain, lc::ControlInfo(1.0f, 22.0f, 1.0f));
  map.emplace(&lc::controls::AeEnable, lc::ControlInfo(false, true, true));
  return lc::ControlInfoMap(std::move(map), lc::controls::controls);
}

TEST(LibcameraControls, ExposureIsClampedToTheSensorAndRoundedToMicroseconds) {
  auto in = accept_exposure(sensor_controls(), 1.0 / 30, 2.0, "libcamera:imx477");
  ASSERT_TRUE(in.ok());
  EXPECT_FALSE(in->clamped);
  EXPECT_DOUBLE_EQ(in->exposure_s, 33333e-6);
  EXPECT_DOUBLE_EQ(in->gain, 2.0);

  auto too_long = accept_exposure(sensor_controls(), 2.0, 40.0, "libcamera:imx477");
  ASSERT_TRUE(too_long.ok());
  EXPECT_TRUE(too_long->clamped);
  EXPECT_DOUBLE_EQ(too_long->exposure_s, 0.5);
  EXPECT_DOUBLE_EQ(too_long->gain, 22.0);

  auto too_short = accept_exposure(sensor_controls(), 1e-6, 1.0, "libcamera:imx477");
  ASSERT_TRUE(too_short.ok());
  EXPECT_TRUE(too_short->clamped);
  EXPECT_DOUBLE_EQ(too_short->exposure_s, 31e-6);
}

TEST(LibcameraControls, ACameraWithoutExposureControlCannotBracket) {
  auto r = accept_exposure(sensor_controls(false), 0.01, 1.0, "libcamera:webcam");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "libcamera:webcam: has no manual exposure control");
}

TEST(LibcameraControls, ARequestAsksForManualExposureGainAndWhiteBalance) {
  lc::ControlList c(lc::controls::controls);
  set_manual_controls(c, 0.0125, 4.0);
  ASSERT_TRUE(c.get(lc::controls::AeEnable).has_value());
  EXPECT_FALSE(*c.get(lc::controls::AeEnable));
  ASSERT_TRUE(c.get(lc::controls::AwbEnable).has_value());
  EXPECT_FALSE(*c.get(lc::controls::AwbEnable));
  ASSERT_TRUE(c.get(lc::controls::ExposureTime).has_value());
  EXPECT_EQ(*c.get(lc::controls::ExposureTime), 12500);
  ASSERT_TRUE(c.get(lc::controls::AnalogueGain).has_value());
  EXPECT_FLOAT_EQ(*c.get(lc::controls::AnalogueGain), 4.0f);

  lc::ControlList before_any(lc::controls::controls);  // no exposure chosen yet: the sensor keeps its own
  set_manual_controls(before_any, 0.0, 1.0);
  EXPECT_FALSE(before_any.get(lc::controls::ExposureTime).has_value());
}

TEST(LibcameraControls, TheMetadataExposureIsRecordedNotTheRequest) {
  lc::ControlList meta(lc::controls::controls);
  meta.set(lc::controls::ExposureTime, int32_t{16650});  // the sensor's line time quantised the 1/60 s asked
  meta.set(lc::controls::AnalogueGain, 1.5f);
  const ReadBack r = read_metadata(meta, 1.0 / 60, 1.0);
  EXPECT_TRUE(r.confirmed);
  EXPECT_DOUBLE_EQ(r.exposure_s, 0.01665);
  EXPECT_DOUBLE_EQ(r.gain, 1.5);

  const ReadBack none = read_metadata(lc::ControlList(lc::controls::controls), 1.0 / 60, 2.0);
  EXPECT_FALSE(none.confirmed);
  EXPECT_DOUBLE_EQ(none.exposure_s, 1.0 / 60);
  EXPECT_DOUBLE_EQ(none.gain, 2.0);
}

TEST(LibcameraControls, FramesKeepTheirByteOrderAndStride) {
  // 2×2 pixels, rows padded to 8 bytes: red, green / blue, white in each layout's byte order.
  struct Case {
    lc::PixelFormat format;
    int bytes;
    std::vector<std::uint8_t> data;
  };
  const std::vector<Case> cases = {
      {lc::formats::BGR888, 3, {255, 0, 0, 0, 255, 0, 9, 9, 0, 0, 255, 255, 255, 255, 9, 9}},
      {lc::formats::RGB888, 3, {0, 0, 255, 0, 255, 0, 9, 9, 255, 0, 0, 255, 255, 255, 9, 9}},
      {lc::formats::XBGR8888, 4, {255, 0, 0, 7, 0, 255, 0, 7, 0, 0, 255, 7, 255, 255, 255, 7}},
      {lc::formats::XRGB8888, 4, {0, 0, 255, 7, 0, 255, 0, 7, 255, 0, 0, 7, 255, 255, 255, 7}},
  };
  for (const Case& c : cases) {
    auto image = frame_to_image(c.data.data(), c.data.size(), 2, 2, 8, c.format, "libcamera:test");
    ASSERT_TRUE(image.ok()) << c.format.toString() << ": " << image.error().message;
    EXPECT_EQ(image->at(0, 0), (Rgba8{255, 0, 0, 255})) << c.format.toString();
    EXPECT_EQ(image->at(1, 0), (Rgba8{0, 255, 0, 255})) << c.format.toString();
    EXPECT_EQ(image->at(0, 1), (Rgba8{0, 0, 255, 255})) << c.format.toString();
    EXPECT_EQ(image->at(1, 1), (Rgba8{255, 255, 255, 255})) << c.format.toString();
  }
  EXPECT_FALSE(convertible(lc::formats::YUYV));
  const std::vector<std::uint8_t> short_plane(10);
  auto small = frame_to_image(short_plane.data(), short_plane.size(), 2, 2, 8, lc::formats::BGR888, "libcamera:test");
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.error().message, "libcamera:test: frame of 10 bytes is smaller than 2x2 BGR888 (wrong frame size)");
}

}  // namespace
}  // namespace urushi::capture::libcamera_controls
