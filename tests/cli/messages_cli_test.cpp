// Messages that told the wrong story (issue 20): every broken EXR sphere map was "cannot be read as 8-bit",
// and a camera with no view direction or no up surfaced in the tracer as "light 1: zero or non-finite
// direction" while `urushi render` drew nothing and called it a picture. Each now says what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/test_folder.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

fs::path scratch() {
  return testing::fresh_test_folder("messages_cli");
}

std::string hostile(const std::string& name) {
  return std::string(URUSHI_FIXTURES) + "/hostile/" + name;
}

void expect_failure(const std::string& args, const std::string& must_mention, const fs::path& output,
                    const fs::path& folder) {
  const CommandResult r = testing::run_urushi(args, folder);
  testing::expect_one_line_failure(r, args, must_mention, output);
  EXPECT_EQ(r.err.find("8-bit"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("light 1"), std::string::npos) << r.err;
}

TEST(MessagesCli, ABrokenExrSphereMapSaysWhatIsWrongWithIt) {
  const fs::path d = scratch(), out = d / "never.png";
  const std::string render = "render --size 32x32 --out " + out.string() + " --spheremap ";
  expect_failure(render + hostile("exr-truncated.exr"), "exr-truncated.exr: truncated OpenEXR file", out, d);
  expect_failure(render + hostile("exr-not-an-image.exr"), "exr-not-an-image.exr: corrupt OpenEXR file", out, d);
  expect_failure(render + std::string(URUSHI_FIXTURES) + "/image/corrupt.exr", "corrupt.exr: corrupt OpenEXR file", out,
                 d);
}

TEST(MessagesCli, ACameraWithNoViewDirectionOrNoUpIsNamed) {
  const fs::path d = scratch(), out = d / "never.png";
  for (const std::string command : {"render --size 32x32", "trace --size 32x24 --spp 1"}) {
    const std::string run = command + " --mesh bowl --out " + out.string();
    expect_failure(run + " --eye 0,0,2 --target 0,0,2", "camera: the eye 0,0,2 is at the target", out, d);
    expect_failure(run + " --eye 0,0,3 --target 0,0,0 --up 0,0,-1", "camera: up 0,0,-1 is along the view", out, d);
    // The default target is the bowl's centre, straight above an eye at the origin: up (0,1,0) is the view.
    expect_failure(run + " --eye 0,0,0", "camera: up 0,1,0 is along the view from 0,0,0", out, d);
    const CommandResult good = testing::run_urushi(run + " --eye 0,0,0 --target 0,0,-1", d);
    EXPECT_EQ(good.exit_code, 0) << good.err;
    fs::remove(out);
  }
}

}  // namespace
}  // namespace urushi
