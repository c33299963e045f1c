#include <gtest/gtest.h>

#include <filesystem>

#include "core/hdr/bracket.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "platform/capture/bracketing.h"
#include "tests/support/urushi_command.h"

namespace urushi::testing {
namespace {

namespace fs = std::filesystem;
const std::string kFixtures = URUSHI_FIXTURES;
const std::string kSubjects = "fixture:" + kFixtures + "/capture/makie/{name}";

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "capture_cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CaptureCli, ListsWithoutError) {
  const fs::path dir = fresh("list");
  auto r = run_urushi("capture --list", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("libcamera"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;  // libcamera's own log is silenced
}

TEST(CaptureCli, BracketMergeAndMakieEndToEnd) {
  const fs::path dir = fresh("e2e");
  const std::string args = "capture --camera '" + kSubjects + "?stale=2' --out " + (dir / "out").string() +
                           " --samples black,red,green,gold --makie";
  auto r = run_urushi(args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("item 9/9: 1/2 s"), std::string::npos) << r.out;  // progress shot by shot
  for (const char* name : {"item", "black", "red", "green", "gold"}) {
    auto b = read_bracket(dir / "out" / name / "bracket.json");
    ASSERT_TRUE(b.ok()) << name;
    EXPECT_EQ(b->shots(), 9u);
    EXPECT_TRUE(fs::exists(dir / "out" / (std::string(name) + ".exr"))) << name;
  }
  auto texture = read_png(dir / "out" / "texture.png");
  ASSERT_TRUE(texture.ok());
  EXPECT_EQ(texture->width(), 320);
  // The solid-gold discs: somewhere p (alpha) is near 1, and the black ground has p near 0.
  int metal = 0, bare = 0;
  for (const Rgba8& p : texture->pixels()) {
    metal += p.a > 240;
    bare += p.a < 15;
  }
  EXPECT_GT(metal, 100);
  EXPECT_GT(bare, 20000);
}

TEST(CaptureCli, UnpluggedMidBracketKeepsShotsAndMergesNothing) {
  const fs::path dir = fresh("vanish");
  const fs::path out = dir / "out";
  const std::string args =
      "capture --camera 'fixture:" + kFixtures + "/makie?stale=2&vanish=20' --out " + out.string() + " --merge";
  auto r = run_urushi(args, dir);
  expect_one_line_failure(r, args, "4 of 9 shots kept", out / "item.exr");
  EXPECT_TRUE(capture::bracket_incomplete(out / "item" / "bracket.json"));
  auto kept = read_bracket(out / "item" / "bracket.json");
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->shots(), 4u);
  EXPECT_FALSE(fs::exists(out / "camera.response"));
}

TEST(CaptureCli, BadInputsAreOneLine) {
  const fs::path dir = fresh("bad");
  const fs::path out = dir / "out";
  const std::string item = "--camera fixture:" + kFixtures + "/makie --out " + out.string();
  struct Case {
    std::string args, mention;
  } cases[] = {
      {"--out " + out.string(), "--camera ID is required"},
      {"--camera fixture:/no/such/folder --out " + out.string(), "no such device"},
      {"--camera v4l2:/dev/video99 --out " + out.string(), "/dev/video99"},
      {"--camera libcamera:nothing --out " + out.string(), "libcamera:nothing"},
      {"--camera gopro --out " + out.string(), "unknown kind"},
      {item + " --format MJPG", "not offered"},
      {item + " --size 640x480", "not offered"},
      {item + " --shots 1", "--shots"},
      {item + " --makie --samples gold", "--makie"},
      {item + " --samples black,black", "--samples"},
  };
  for (const Case& c : cases) {
    auto r = run_urushi("capture " + c.args, dir);
    expect_one_line_failure(r, c.args, c.mention, out / "item");
  }
}

TEST(CaptureCli, OutOfRangeExposureClampedAndReported) {
  const fs::path dir = fresh("clamp");
  auto r = run_urushi(
      "capture --camera fixture:" + kFixtures + "/makie --out " + (dir / "out").string() + " --middle 2 --shots 7",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outside the camera's range, used 1/2 s"), std::string::npos) << r.out;
  auto b = read_bracket(dir / "out" / "item" / "bracket.json");
  ASSERT_TRUE(b.ok());
  EXPECT_DOUBLE_EQ(b->exposures.back(), 0.5);
}

}  // namespace
}  // namespace urushi::testing
