// `urushi trace` and `urushi fidelity` from the shell: pictures of the right size, the numbers in fidelity.json,
// the kiosk agreeing with the tracer where it should, and bad input refused in one line before any tracing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/image/exr.h"
#include "core/image/png.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "trace_cli" / info->name();
  static fs::path made;
  if (made != d) {
    fs::remove_all(d);
    fs::create_directories(d);
    made = d;
  }
  return d;
}

CommandResult urushi(const std::string& args) {
  return testing::run_urushi(args, scratch());
}

// A smooth, fully gilded sphere under one room light: nothing the kiosk approximates beyond its model can go wrong
// there except the sphere map's own resolution and mesh.
fs::path gold_sphere_exhibit() {
  const fs::path dir = scratch();
  ImageRgba8 gold(8, 8, Rgba8{20, 20, 20, 255});
  EXPECT_TRUE(write_png(dir / "gold.png", gold).ok());
  std::ofstream(dir / "sphere.json") << R"({"format": "urushi-exhibit 1", "title": "gold sphere",
    "pieces": [{"shape": "sphere", "texture": "gold.png", "brdf": "gold-metallic-paint"}],
    "lights": [{"type": "directional", "fixed_to": "room", "direction": [0.5, 1, 0.7], "intensity": 2.5}],
    "camera": {"fov": 25, "target": [0, 0, 0], "home": {"yaw": 0, "pitch": 20, "distance": 0.5}}})";
  return dir / "sphere.json";
}

TEST(TraceCli, WritesTheExhibitAsPngAndExrAndAMeshAsRenderDraws) {
  const fs::path png = scratch() / "exhibit.png", exr = scratch() / "exhibit.exr", mesh = scratch() / "bowl.png";
  CommandResult r = urushi("trace --exhibit builtin --size 96x54 --spp 1 --out " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto picture = read_png(png);
  ASSERT_TRUE(picture.ok());
  EXPECT_EQ(picture->width(), 96);
  EXPECT_EQ(picture->height(), 54);
  r = urushi("trace --exhibit builtin --size 96x54 --spp 1 --out " + exr.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto radiance = read_exr(exr);
  ASSERT_TRUE(radiance.ok());
  // Alpha is coverage: the tray fills the middle, the corners are background.
  EXPECT_EQ(radiance->at(48, 40).a, 1.0f);
  EXPECT_EQ(radiance->at(0, 0).a, 0.0f);
  r = urushi("trace --mesh bowl --size 64x48 --spp 4 --out " + mesh.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_png(mesh).ok());
}

TEST(TraceCli, TheKioskMatchesTheTracerGivenTheKiosksApproximations) {
  const fs::path exhibit = gold_sphere_exhibit();
  auto delta = [&](const std::string& flags, const std::string& name) {
    const fs::path dir = scratch() / name;
    CommandResult r = urushi("fidelity --exhibit " + exhibit.string() + " --size 128x128 --spp 4 " + flags + " --out " +
                             dir.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("metal mean="), std::string::npos) << r.out;
    const auto doc = nlohmann::json::parse(testing::slurp(dir / "fidelity.json"));
    for (const char* picture : {"kiosk.png", "traced.png", "delta_e.png", "fidelity.png"})
      EXPECT_TRUE(fs::exists(dir / picture)) << picture;
    EXPECT_EQ(doc["delta_e"]["lacquer"]["pixels"], 0);              // all gold
    EXPECT_GT(doc["delta_e"]["metal"]["pixels"].get<int>(), 3000);  // the sphere fills a fifth of the frame
    return doc["delta_e"]["metal"]["mean"].get<double>();
  };
  // The tracer's --kiosk-model is the paper's one pass: the kiosk at the low level (no shadows, no transmittance).
  const double model = delta("--kiosk-model --quality low", "model"), truth = delta("--quality low", "truth");
  EXPECT_LT(model, 0.5);    // below a just-noticeable difference
  EXPECT_GT(truth, model);  // the distant viewer costs something even here
}

TEST(TraceCli, BadInputIsOneLineAndWritesNothing) {
  const fs::path out = scratch() / "never.png";
  auto refuse = [&](const std::string& args, const std::string& mention) {
    testing::expect_one_line_failure(urushi(args + " --out " + out.string()), args, mention, out);
  };
  refuse("trace --exhibit builtin --spp 0", "--spp expects a whole number from 1 to 4096, got '0'");
  refuse("trace --exhibit builtin --spp 1000000", "--spp expects a whole number from 1 to 4096");
  refuse("trace --exhibit builtin --lights ''", "no lights given");
  refuse("trace --exhibit builtin --room-lights 'directional 0,0,0'", "zero direction");
  refuse("trace --exhibit builtin --mesh bowl", "--mesh is a mesh option: the exhibit sets it");
  refuse("trace --mesh bowl --size 0x10", "--size");
  std::ofstream(scratch() / "broken.json") << R"({"format": "urushi-exhibit 1", "pieces": [)";
  refuse("trace --exhibit " + (scratch() / "broken.json").string(), "broken.json");
  refuse("fidelity --exhibit builtin --spp 0", "--spp");
  refuse("fidelity --exhibit builtin --quality ultra", "--quality expects low, medium or high, got 'ultra'");
  refuse("trace --exhibit builtin --quality low", "unknown option '--quality'");  // the tracer has no quality
  // The room's light: a file that cannot be one is named with its problem (fixtures/hostile/README.md).
  const fs::path hostile = fs::path(URUSHI_FIXTURES) / "hostile";
  refuse("trace --exhibit builtin --environment " + (hostile / "env-square.exr").string(),
         (hostile / "env-square.exr").string() + ": an environment must be 2:1 (latitude-longitude), this is 16x16");
  refuse("trace --exhibit builtin --environment " + (hostile / "env-nan.exr").string(),
         "radiance is not a finite number at pixel (7, 3)");
  refuse("trace --exhibit builtin --environment nowhere.exr", "--environment no such file 'nowhere.exr'");
  refuse("trace --exhibit builtin --environment gallery --environment-intensity 0", "--environment-intensity");
  const fs::path folder = scratch() / "nothing";
  testing::expect_one_line_failure(urushi("fidelity --exhibit builtin --pitch 200 --out " + folder.string()),
                                   "fidelity --pitch 200", "--pitch", folder);
}

}  // namespace
}  // namespace urushi
