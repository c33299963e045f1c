#include "platform/capture/fixture_camera.h"

#include <gtest/gtest.h>

#include "core/image/png.h"

namespace urushi::capture {
namespace {

const std::string kItem = std::string(URUSHI_FIXTURES) + "/makie";

std::unique_ptr<Camera> open(const std::string& options) {
  auto camera = open_camera("fixture:" + kItem + options);
  EXPECT_TRUE(camera.ok()) << (camera.ok() ? "" : camera.error().message);
  EXPECT_TRUE((*camera)->configure({"RGBA", 320, 240, {}}).ok());
  return std::move(*camera);
}

TEST(Fixture, NearestShotAndClamping) {
  auto camera = open("");
  auto s = camera->set_exposure(0.03, 1);  // nearest to 1/32 in stops
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->exposure_s, 0.03125);
  EXPECT_FALSE(s->clamped);
  s = camera->set_exposure(10, 1);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->exposure_s, 0.5);
  EXPECT_TRUE(s->clamped);
}

TEST(Fixture, StaleFramesShowThePreviousShot) {
  auto camera = open("?stale=3&metadata=1");
  const auto shot0 = read_png(kItem + "/shot_0.png"), shot4 = read_png(kItem + "/shot_4.png");
  ASSERT_TRUE(shot0.ok() && shot4.ok());
  ASSERT_TRUE(camera->set_exposure(0.03125, 1).ok());
  for (int k = 0; k < 3; ++k) {
    auto f = camera->capture(1);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->image, *shot0);
    EXPECT_DOUBLE_EQ(f->exposure_s, 0.001953125);  // the metadata tells the truth
  }
  auto f = camera->capture(1);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->image, *shot4);
  EXPECT_TRUE(f->exposure_confirmed);
  EXPECT_DOUBLE_EQ(f->exposure_s, 0.03125);
}

TEST(Fixture, VanishesAndRefusesBadFormatsAndFolders) {
  auto camera = open("?vanish=2");
  EXPECT_TRUE(camera->capture(1).ok());
  EXPECT_TRUE(camera->capture(1).ok());
  auto f = camera->capture(1);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("vanished"), std::string::npos);
  auto other = open_camera("fixture:" + kItem);
  ASSERT_TRUE(other.ok());
  Status s = (*other)->configure({"MJPG", 640, 480, {}});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("not offered"), std::string::npos);
  auto missing = open_camera("fixture:/nonexistent/folder");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no such device"), std::string::npos);
  EXPECT_FALSE(open_camera("fixture:" + kItem + "?stale=x").ok());
  EXPECT_FALSE(open_camera("webcam0").ok());
}

}  // namespace
}  // namespace urushi::capture
