// The V4L2 Camera over the emulated device (emulated_v4l2.h): formats, frames against the fixture scene,
// exposure control, the frame rate, stale frames, retried EINTR/EAGAIN, and every error as one line.
#include "platform/capture/v4l2_camera.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/png.h"
#include "tests/capture/emulated_v4l2.h"

namespace urushi::capture {
namespace {

constexpr double kSceneExposure = 0.0156;  // the emulated device's default exposure: frames are the scene

EmulatedV4l2Config config() {
  EmulatedV4l2Config c;
  auto scene = read_png(URUSHI_FIXTURES "/capture/v4l2/scene.png");
  EXPECT_TRUE(scene.ok());
  c.scene = scene.ok() ? *scene : ImageRgba8(64, 48);
  c.scene_exposure_s = kSceneExposure;
  return c;
}

std::unique_ptr<Camera> open(std::shared_ptr<EmulatedV4l2> device) {
  auto camera = open_v4l2_camera(device, "/dev/video0");
  EXPECT_TRUE(camera.ok()) << camera.error().message;
  return camera.ok() ? std::move(*camera) : nullptr;
}

void expect_one_line(const Error& error, const std::string& contains) {
  EXPECT_EQ(error.message.find('\n'), std::string::npos) << error.message;
  EXPECT_EQ(error.message.rfind("v4l2:/dev/video", 0), 0u) << error.message;
  EXPECT_NE(error.message.find(contains), std::string::npos) << error.message;
}

double mean_level(const ImageRgba8& image) {
  double sum = 0;
  for (const Rgba8& p : image.pixels()) sum += p.r + p.g + p.b;
  return sum / (3.0 * image.size());
}

struct Difference {
  double mean = 0;
  int p99 = 0;  // 99th percentile of the per-channel difference
};
Difference difference(const ImageRgba8& a, const ImageRgba8& b) {
  std::vector<int> d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Rgba8 x = a.pixels()[i], y = b.pixels()[i];
    d.insert(d.end(), {std::abs(x.r - y.r), std::abs(x.g - y.g), std::abs(x.b - y.b)});
  }
  Difference result;
  for (int v : d) result.mean += v;
  result.mean /= double(d.size());
  std::sort(d.begin(), d.end());
  result.p99 = d[d.size() * 99 / 100];
  return result;
}

TEST(V4l2Camera, ListsTheEmulatedCameraAndNoneOnThisMachine) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  const auto cameras = list_v4l2_cameras(*device);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].id, "v4l2:/dev/video0");
  EXPECT_EQ(cameras[0].name, "Emulated UVC camera");
  EXPECT_EQ(cameras[0].backend, "v4l2");
  EXPECT_EQ(device->open_files(), 0);
  std::error_code error;
  bool any_video_node = false;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", error))
    any_video_node |= entry.path().filename().string().rfind("video", 0) == 0;
  if (any_video_node) GTEST_SKIP() << "this machine has /dev/video*";
  EXPECT_TRUE(list_v4l2_cameras().empty());
}

TEST(V4l2Camera, ListsEveryFormatSizeAndFrameRate) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto camera = open(device);
  const auto formats = camera->formats();
  ASSERT_EQ(formats.size(), 6u);
  EXPECT_EQ(formats[0].fourcc, "YUYV");
  EXPECT_EQ(formats[2].fourcc, "MJPG");
  EXPECT_EQ(formats[4].fourcc, "NV12");
  EXPECT_EQ(formats[1].width, 32);
  EXPECT_EQ(formats[1].height, 24);
  EXPECT_EQ(formats[0].frame_rates, (std::vector<double>{30, 15, 5, 2, 1}));
  const auto controls = camera->controls();
  ASSERT_GE(controls.size(), 2u);
  EXPECT_EQ(controls[0].name, "exposure_s");
  EXPECT_DOUBLE_EQ(controls[0].min, 1e-4);
  EXPECT_DOUBLE_EQ(controls[0].max, 1.0);
  EXPECT_EQ(controls[1].name, "gain");
  EXPECT_DOUBLE_EQ(controls[1].value, 1.0);
}

// Tolerances: YUYV and NV12 halve the chroma resolution (4:2:2, 4:2:0) and round Y'CbCr to 8 bits, so the
// colour-patch edges of the fixture differ by tens of codes at a few pixels; the mean and 99th percentile
// say the picture is the fixture (measured: YUYV mean 1.2, p99 5; NV12 1.4–1.5, p99 8).
// MJPEG (quality 95, libjpeg's 4:2:0) smears chroma over 16×16 blocks at the vermilion patch: mean 2.3, p99 35.
TEST(V4l2Camera, EachFormatsFrameIsTheFixture) {
  struct Case {
    std::string fourcc;
    Colorimetry colorimetry;
    double mean;
    int p99;
  };
  for (const Case& c :
       {Case{"YUYV", {YcbcrMatrix::kBt601, false}, 1.5, 8}, Case{"YUYV", {YcbcrMatrix::kBt709, true}, 1.5, 8},
        Case{"NV12", {YcbcrMatrix::kBt601, false}, 2.0, 12}, Case{"NV12", {YcbcrMatrix::kBt709, false}, 2.0, 12},
        Case{"MJPG", {}, 3.0, 40}}) {
    EmulatedV4l2Config cfg = config();
    cfg.yuv_colorimetry = c.colorimetry;
    auto device = std::make_shared<EmulatedV4l2>(cfg);
    auto camera = open(device);
    ASSERT_TRUE(camera->configure({c.fourcc, 64, 48, {}}).ok());
    auto frame = camera->capture(1.0);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    ASSERT_EQ(frame->image.width(), 64);
    const Difference d = difference(frame->image, cfg.scene);
    EXPECT_LE(d.mean, c.mean) << c.fourcc << " matrix " << int(c.colorimetry.matrix);
    EXPECT_LE(d.p99, c.p99) << c.fourcc << " matrix " << int(c.colorimetry.matrix);
    EXPECT_FALSE(frame->exposure_confirmed);
  }
}

TEST(V4l2Camera, ExposureIsQuantisedClampedAndReadBack) {
  EmulatedV4l2Config cfg = config();
  cfg.exposure_step = 4;  // 400 µs steps from 100 µs: 1, 5, 9, 13 … units
  auto device = std::make_shared<EmulatedV4l2>(cfg);
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"YUYV", 64, 48, {}}).ok());
  auto s = camera->set_exposure(0.00123, 2.0);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_NEAR(s->exposure_s, 0.0013, 1e-12);
  EXPECT_DOUBLE_EQ(s->gain, 2.0);
  EXPECT_FALSE(s->clamped);
  auto frame = camera->capture(1.0);
  ASSERT_TRUE(frame.ok());
  EXPECT_NEAR(frame->exposure_s, 0.0013, 1e-12);
  EXPECT_DOUBLE_EQ(frame->gain, 2.0);

  s = camera->set_exposure(5.0, 1.0);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->clamped);
  EXPECT_NEAR(s->exposure_s, 0.9997, 1e-9);  // the last step below the 1 s maximum
  s = camera->set_exposure(1e-6, 100.0);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->clamped);
  EXPECT_NEAR(s->exposure_s, 1e-4, 1e-12);
  EXPECT_DOUBLE_EQ(s->gain, 255.0 / 64.0);
}

TEST(V4l2Camera, LongExposureLowersTheFrameRate) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"MJPG", 64, 48, {}}).ok());
  EXPECT_NEAR(device->frame_interval_s(), 1.0 / 30, 1e-12);
  auto s = camera->set_exposure(0.3, 1.0);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_NEAR(s->exposure_s, 0.3, 1e-12);  // not capped at the 1/30 s interval
  EXPECT_FALSE(s->clamped);
  EXPECT_NEAR(device->frame_interval_s(), 0.5, 1e-12);  // the fastest interval that holds 0.3 s
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(camera->capture(1.0).ok());
  const auto& taken = device->taken();
  EXPECT_NEAR(taken.back().timestamp_s - taken[taken.size() - 2].timestamp_s, 0.5, 1e-9);
  s = camera->set_exposure(0.01, 1.0);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(device->frame_interval_s(), 1.0 / 30, 1e-12);  // and raises it again
}

TEST(V4l2Camera, FramesInTheQueueCarryTheOldExposure) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"YUYV", 64, 48, {}}).ok());
  auto before = camera->capture(1.0);
  ASSERT_TRUE(before.ok());
  ASSERT_TRUE(camera->set_exposure(kSceneExposure / 4, 1.0).ok());  // two stops darker
  const int depth = camera->queue_depth();
  EXPECT_EQ(depth, kV4l2BufferCount);
  const double bright = mean_level(before->image);
  int stale = 0;
  for (int i = 0; i < depth + 6; ++i) {
    auto frame = camera->capture(1.0);
    ASSERT_TRUE(frame.ok());
    EXPECT_NEAR(frame->exposure_s, kSceneExposure / 4, 1e-12);  // what the control says, for every frame
    const double level = mean_level(frame->image);
    if (std::abs(level - bright) < 1) {
      EXPECT_EQ(stale, i) << "a stale frame after a fresh one";
      ++stale;
    } else {
      EXPECT_LT(level, bright * 0.75);
    }
  }
  EXPECT_EQ(stale, depth + 2);  // the queue, then the sensor's two frames of latency
}

TEST(V4l2Camera, InterruptedAndEmptyWaitsAreRetried) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"NV12", 64, 48, {}}).ok());
  device->eintr_next = 3;
  device->eagain_next = 3;
  auto frame = camera->capture(1.0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_EQ(device->eintr_seen, 3);
  EXPECT_EQ(device->eagain_seen, 3);
}

TEST(V4l2Camera, ADamagedBufferIsAnErrorAndTheNextFrameComes) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  device->damaged_sequence = 0;  // frames are taken as buffers are queued: before STREAMON
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"YUYV", 64, 48, {}}).ok());
  auto frame = camera->capture(1.0);
  ASSERT_FALSE(frame.ok());
  expect_one_line(frame.error(), "frame 0 came back damaged");
  frame = camera->capture(1.0);
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(frame->sequence, 1u);
  EXPECT_EQ(camera->queue_depth(), kV4l2BufferCount);  // the damaged buffer went back to the driver
}

TEST(V4l2Camera, ACameraThatVanishesMidStreamIsAnErrorForGood) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  {
    auto camera = open(device);
    ASSERT_TRUE(camera->configure({"MJPG", 64, 48, {}}).ok());
    device->vanish_after = 2;
    ASSERT_TRUE(camera->capture(1.0).ok());
    ASSERT_TRUE(camera->capture(1.0).ok());
    auto frame = camera->capture(1.0);
    ASSERT_FALSE(frame.ok());
    expect_one_line(frame.error(), "vanished");
    auto s = camera->set_exposure(0.01, 1);
    ASSERT_FALSE(s.ok());
    expect_one_line(s.error(), "vanished");
    Status c = camera->configure({"MJPG", 64, 48, {}});
    ASSERT_FALSE(c.ok());
    expect_one_line(c.error(), "vanished");
  }
  EXPECT_EQ(device->mappings(), 0);
  EXPECT_EQ(device->open_files(), 0);
  auto again = open_v4l2_camera(device, "/dev/video0");
  ASSERT_FALSE(again.ok());
  expect_one_line(again.error(), "no such device");
}

TEST(V4l2Camera, BusyMissingAndWrongRequestsAreOneLineErrors) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto first = open(device);
  auto second = open(device);
  ASSERT_TRUE(first->configure({"YUYV", 64, 48, {}}).ok());
  Status busy = second->configure({"YUYV", 64, 48, {}});
  ASSERT_FALSE(busy.ok());
  expect_one_line(busy.error(), "busy");
  first.reset();  // closing frees the device for the other program
  EXPECT_TRUE(second->configure({"YUYV", 64, 48, {}}).ok());

  auto missing = open_v4l2_camera(device, "/dev/video7");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "v4l2:/dev/video7: no such device");

  EmulatedV4l2Config yuyv_only = config();
  yuyv_only.fourccs = {"YUYV"};
  auto narrow = open(std::make_shared<EmulatedV4l2>(yuyv_only));
  Status format = narrow->configure({"MJPG", 64, 48, {}});
  ASSERT_FALSE(format.ok());
  expect_one_line(format.error(), "does not offer the MJPG format (it offers YUYV)");
  Status size = narrow->configure({"YUYV", 100, 100, {}});
  ASSERT_FALSE(size.ok());
  expect_one_line(size.error(), "does not offer 100x100 in YUYV (nearest: 64x48 YUYV)");
}

TEST(V4l2Camera, AShortFrameAndAStallAreOneLineErrors) {
  auto device = std::make_shared<EmulatedV4l2>(config());
  auto camera = open(device);
  ASSERT_TRUE(camera->configure({"YUYV", 64, 48, {}}).ok());
  device->short_frame_bytes = 1000;
  ASSERT_TRUE(camera->capture(1.0).ok());  // taken before the fault
  for (int i = 0; i < kV4l2BufferCount; ++i) (void)camera->capture(1.0);
  auto frame = camera->capture(1.0);
  ASSERT_FALSE(frame.ok());
  expect_one_line(frame.error(), "has 1000 bytes, 6144 expected for 64x48 YUYV (wrong frame size)");

  auto stalled_device = std::make_shared<EmulatedV4l2>(config());
  stalled_device->stalled = true;
  auto stalled = open(stalled_device);
  ASSERT_TRUE(stalled->configure({"YUYV", 64, 48, {}}).ok());
  frame = stalled->capture(0.05);
  ASSERT_FALSE(frame.ok());
  expect_one_line(frame.error(), "no frame within 0.05 s");
}

}  // namespace
}  // namespace urushi::capture
