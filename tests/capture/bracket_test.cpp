#include "core/hdr/bracket.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/png.h"
#include "platform/capture/bracketing.h"

namespace urushi::capture {
namespace {

namespace fs = std::filesystem;
const std::string kItem = std::string(URUSHI_FIXTURES) + "/makie";

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "capture" / name;
  fs::remove_all(dir);
  return dir;
}

std::unique_ptr<Camera> open(const std::string& options) {
  auto camera = open_camera("fixture:" + kItem + options);
  EXPECT_TRUE(camera.ok());
  EXPECT_TRUE((*camera)->configure({"RGBA", 320, 240, {}}).ok());
  return std::move(*camera);
}

TEST(Bracket, ExposuresOneStopApartAroundTheMiddle) {
  BracketOptions o;
  o.shots = 7;
  o.middle_exposure_s = 0.125;
  const auto e = bracket_exposures(o);
  ASSERT_EQ(e.size(), 7u);
  EXPECT_DOUBLE_EQ(e[3], 0.125);
  for (int k = 1; k < 7; ++k) EXPECT_DOUBLE_EQ(e[k] / e[k - 1], 2.0);
}

// Each stale-frame mode must end with the fixture's own shots and exposures on disk, byte for byte the bracket.
void expect_same_as_fixture(const fs::path& dir) {
  auto taken = read_bracket(dir / "bracket.json");
  auto truth = read_bracket(kItem + "/bracket.json");
  ASSERT_TRUE(taken.ok() && truth.ok());
  EXPECT_EQ(taken->exposures, truth->exposures);
  EXPECT_EQ(taken->codes, truth->codes);
  EXPECT_FALSE(bracket_incomplete(dir / "bracket.json"));
}

TEST(Bracket, StaleFramesDroppedWithoutMetadata) {
  const fs::path dir = fresh("no_metadata");
  auto camera = open("?stale=3&metadata=0");
  BracketOptions o;  // 9 shots around 1/32: the fixture's 1/512 … 1/2
  auto r = take_bracket(*camera, o, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->shots.size(), 9u);
  for (const Shot& s : r->shots) EXPECT_GE(s.dropped, camera->queue_depth() + 2);
  expect_same_as_fixture(dir);
}

// A camera that holds more stale frames than queue_depth() admits: only the brightness check can catch them.
class UnderstatedQueue final : public Camera {
 public:
  explicit UnderstatedQueue(std::unique_ptr<Camera> inner) : inner_(std::move(inner)) {}
  const CameraInfo& info() const override { return inner_->info(); }
  std::vector<FrameFormat> formats() override { return inner_->formats(); }
  std::vector<ControlRange> controls() override { return inner_->controls(); }
  Status configure(const FrameFormat& f) override { return inner_->configure(f); }
  Result<ExposureSetting> set_exposure(double e, double g) override { return inner_->set_exposure(e, g); }
  Result<Frame> capture(double t) override { return inner_->capture(t); }
  int queue_depth() const override { return 0; }

 private:
  std::unique_ptr<Camera> inner_;
};

TEST(Bracket, StaleFramesCaughtByBrightnessWhenTheQueueIsDeeperThanSaid) {
  const fs::path dir = fresh("brightness");
  UnderstatedQueue camera(open("?stale=6&metadata=0"));
  auto r = take_bracket(camera, BracketOptions{}, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (std::size_t k = 1; k < r->shots.size(); ++k) EXPECT_EQ(r->shots[k].dropped, 6) << k;
  expect_same_as_fixture(dir);
}

TEST(Bracket, StaleFramesDroppedByMetadata) {
  const fs::path dir = fresh("metadata");
  auto camera = open("?stale=5&metadata=1");
  auto r = take_bracket(*camera, BracketOptions{}, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (std::size_t k = 1; k < r->shots.size(); ++k) {
    EXPECT_TRUE(r->shots[k].confirmed);
    EXPECT_EQ(r->shots[k].dropped, 5);  // exactly the stale ones: metadata needs no safety margin
  }
  expect_same_as_fixture(dir);
}

TEST(Bracket, ReadBackExposureRecordedNotTheRequest) {
  const fs::path dir = fresh("read_back");
  auto camera = open("?stale=1&metadata=1");
  BracketOptions o;
  o.middle_exposure_s = 0.03;  // requests between the fixture's shots
  auto r = take_bracket(*camera, o, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_DOUBLE_EQ(r->shots[4].requested_s, 0.03);
  EXPECT_DOUBLE_EQ(r->shots[4].exposure_s, 0.03125);
}

TEST(Bracket, ClampedDuplicatesSkippedAndReported) {
  const fs::path dir = fresh("clamped");
  auto camera = open("?stale=0");
  BracketOptions o;
  o.middle_exposure_s = 0.25;  // the top four requests all clamp to 1/2 s
  auto r = take_bracket(*camera, o, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->shots.size(), 6u);
  EXPECT_DOUBLE_EQ(r->shots.back().exposure_s, 0.5);
  EXPECT_EQ(r->notes.size(), 6u);  // 1, 2 and 4 s: each clamped, then skipped as a duplicate of 1/2 s
  EXPECT_TRUE(read_bracket(dir / "bracket.json").ok());
}

TEST(Bracket, VanishingCameraKeepsTheShotsAndTheirSidecar) {
  const fs::path dir = fresh("vanish");
  // Without metadata each shot costs (2 + 2) dropped frames + 1 kept: 20 frames give shots 0 … 3.
  auto camera = open("?stale=2&metadata=0&vanish=20");
  auto r = take_bracket(*camera, BracketOptions{}, dir);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("vanished"), std::string::npos);
  EXPECT_NE(r.error().message.find("4 of 9 shots kept"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  EXPECT_TRUE(bracket_incomplete(dir / "bracket.json"));
  auto kept = read_bracket(dir / "bracket.json");  // what is on disk is a valid bracket of the shots taken
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  ASSERT_EQ(kept->shots(), 4u);
  EXPECT_DOUBLE_EQ(kept->exposures[3], 0.015625);
  EXPECT_FALSE(fs::exists(dir / "shot_4.png"));
}

// A camera that changes its frame size mid-bracket (a driver renegotiating after a replug, a misbehaving
// pipeline): the shot is refused with both sizes named, and the shots of the right size stay.
class ResizingCamera final : public Camera {
 public:
  ResizingCamera(std::unique_ptr<Camera> inner, int resize_from_frame)
      : inner_(std::move(inner)), from_(resize_from_frame) {}
  const CameraInfo& info() const override { return inner_->info(); }
  std::vector<FrameFormat> formats() override { return inner_->formats(); }
  std::vector<ControlRange> controls() override { return inner_->controls(); }
  Status configure(const FrameFormat& f) override { return inner_->configure(f); }
  Result<ExposureSetting> set_exposure(double e, double g) override { return inner_->set_exposure(e, g); }
  int queue_depth() const override { return inner_->queue_depth(); }
  Result<Frame> capture(double timeout_s) override {
    auto frame = inner_->capture(timeout_s);
    if (frame && ++frames_ > from_) frame->image = ImageRgba8(frame->image.width() / 2, frame->image.height() / 2);
    return frame;
  }

 private:
  std::unique_ptr<Camera> inner_;
  int from_, frames_ = 0;
};

TEST(Bracket, AFrameOfTheWrongSizeStopsTheBracketAndKeepsTheShots) {
  const fs::path dir = fresh("resized");
  // With metadata and one stale frame per change, each shot costs two frames: frame 7 is the fourth shot's.
  ResizingCamera camera(open("?stale=1&metadata=1"), 6);
  auto r = take_bracket(camera, BracketOptions{}, dir);
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("frame of 160x120, expected 320x240"), std::string::npos) << m;
  EXPECT_NE(m.find("3 of 9 shots kept"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  EXPECT_TRUE(bracket_incomplete(dir / "bracket.json"));
  auto kept = read_bracket(dir / "bracket.json");
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  EXPECT_EQ(kept->shots(), 3u);
  EXPECT_FALSE(fs::exists(dir / "shot_3.png"));
}

// A full disk (or any write that fails) mid-bracket: stands in here as a directory in the way of the next shot's
// file, which makes its write fail whoever runs the test (root ignores permissions, so a read-only folder would not).
TEST(Bracket, FailedWriteKeepsTheShotsTakenAndTheirSidecar) {
  const fs::path dir = fresh("full");
  auto camera = open("?stale=2&metadata=1");
  auto block_next = [&](const Shot&, int index, int) {
    if (index == 2) fs::create_directories(dir / "shot_3.png");
  };
  auto r = take_bracket(*camera, BracketOptions{}, dir, block_next);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("shot_3.png"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("3 of 9 shots kept"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  EXPECT_TRUE(bracket_incomplete(dir / "bracket.json"));
  auto kept = read_bracket(dir / "bracket.json");
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  EXPECT_EQ(kept->shots(), 3u);
}

}  // namespace
}  // namespace urushi::capture
