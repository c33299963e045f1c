// The `urushi` program seen from the shell: good runs write a picture; bad input gives one line on stderr, a
// non-zero exit and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/image/png.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;
using testing::slurp;

// Each test gets its own folder: ctest runs the tests of this file as parallel processes.
fs::path scratch() {
  static const fs::path dir = [] {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "cli" / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

CommandResult urushi(const std::string& args) {
  return testing::run_urushi(args, scratch());
}

std::string fixture(const std::string& name) {
  return std::string(URUSHI_FIXTURES) + "/" + name;
}

void expect_one_line_failure(const std::string& args, const std::string& must_mention, const fs::path& output) {
  testing::expect_one_line_failure(urushi(args), args, must_mention, output);
}

TEST(Cli, RendersTheBowl) {
  fs::path out = scratch() / "bowl.png";
  CommandResult r = urushi("render --size 160x90 --light --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto image = read_png(out);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width(), 160);
  EXPECT_EQ(image->height(), 90);
}

// URUSHI_SIMD caps the kernels' instruction set (core/base/simd_targets.h); a name this build lacks is said in
// one line and the run goes on uncapped, a known name silently. The known name is the baseline, the one target
// every build of the architecture has.
#if defined(__aarch64__)
constexpr const char* kBaselineTarget = "neon";
#else
constexpr const char* kBaselineTarget = "scalar";
#endif
// --anisotropy 16 filters the makie texture anisotropically: a picture, and not the isotropic one.
TEST(Cli, AnisotropyChangesThePicture) {
  const fs::path iso = scratch() / "iso.png", aniso = scratch() / "aniso.png";
  ASSERT_EQ(urushi("render --size 160x90 --pitch 60 --out " + iso.string()).exit_code, 0);
  CommandResult r = urushi("render --size 160x90 --pitch 60 --anisotropy 16 --out " + aniso.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto a = read_png(iso), b = read_png(aniso);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(std::equal(a->pixels().begin(), a->pixels().end(), b->pixels().begin()));
}

TEST(Cli, AMisspeltSimdCapIsNamedAndIgnored) {
  const fs::path out = scratch() / "bowl.png";
  const std::string args = "render --size 32x18 --out " + out.string();
  CommandResult r = testing::run_program(std::string("URUSHI_SIMD=avx9 ") + URUSHI_BINARY, args, scratch());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("URUSHI_SIMD=avx9 is not a target of this build ("), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
  r = testing::run_program(std::string("URUSHI_SIMD=") + kBaselineTarget + " " + URUSHI_BINARY, args, scratch());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("URUSHI_SIMD"), std::string::npos) << r.err;
}

TEST(Cli, FramesPrintTheMedian) {
  CommandResult r = urushi("render --size 64x36 --frames 3 --warmup 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("median_ms=", 0), 0u) << r.out;
}

TEST(Cli, BadInputIsOneLineAndNoOutput) {
  fs::path out = scratch() / "never.png";
  std::string o = " --size 32x32 --out " + out.string();
  expect_one_line_failure("render --mesh /nonexistent/cup.obj" + o, "/nonexistent/cup.obj", out);
  expect_one_line_failure("render --mesh teapot" + o, "teapot", out);
  expect_one_line_failure("render --mesh " + fixture("geometry/bad_index.obj") + o, "bad_index.obj", out);
  expect_one_line_failure("render --mesh " + fixture("geometry/nan_vertex.obj") + o, "nan_vertex.obj", out);
  expect_one_line_failure("render --texture " + fixture("image/truncated.png") + o, "truncated.png", out);
  expect_one_line_failure("render --spheremap " + fixture("image/corrupt.exr") + o, "corrupt.exr", out);
  expect_one_line_failure("render --size 0x10 --out " + out.string(), "--size", out);
  expect_one_line_failure("render --size 100000x10 --out " + out.string(), "--size", out);
  expect_one_line_failure("render --filter cubic" + o, "--filter", out);
  expect_one_line_failure("render --anisotropy 3" + o, "--anisotropy", out);
  expect_one_line_failure("render --anisotropy 32" + o, "1, 2, 4, 8 or 16", out);
  expect_one_line_failure("render --samples 2" + o, "--samples expects 1 or 4", out);
  expect_one_line_failure("render --eye 1,2" + o, "--eye", out);
  expect_one_line_failure("render --bogus 1" + o, "--bogus", out);
  expect_one_line_failure("render --size 32x32 --out /nonexistent/dir/x.png", "/nonexistent/dir/x.png",
                          "/nonexistent/dir/x.png");
}

// std::bad_alloc and library exceptions stop in main() as one line; before, they were an abort (exit 134).
TEST(Cli, RunningOutOfMemoryIsOneLineNotAnAbort) {
  const fs::path out = scratch() / "oom.png";
  const std::string limited = "ulimit -v 300000; MALLOC_ARENA_MAX=1 " + std::string(URUSHI_BINARY);
  const auto r =
      testing::run_program(limited, "render --mesh bowl --size 8192x8192 --threads 1 --out " + out.string(), scratch());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "urushi render: not enough memory (std::bad_alloc)\n");
  EXPECT_FALSE(fs::exists(out));
}

// Output sizes inside a command's range that need more memory than the budget: one line saying how much,
// before anything is allocated (fidelity at 8192x8192 and supersample 4, nashiji's stereo set at 8192x8192
// were std::bad_alloc aborts). A lowered --memory-budget-mb shows the same check on every renderer quickly.
TEST(Cli, OutputsOverTheMemoryBudgetAreOneLineAndNoOutput) {
  const fs::path d = scratch();
  const fs::path fid = d / "fid", lid = d / "lid.png", picture = d / "budget.png", map = d / "map.exr";
  expect_one_line_failure("fidelity --exhibit builtin --size 8192x8192 --kiosk-supersample 4 --out " + fid.string(),
                          "urushi fidelity: an output of 8192x8192 at supersample 4 needs 23296 MB, over the budget "
                          "of 4096 MB (--memory-budget-mb raises it)",
                          fid);
  expect_one_line_failure("nashiji --size 8192x8192 --stereo all --out " + lid.string(),
                          "urushi nashiji: an output of 8192x8192 needs 4608 MB, over the budget of 4096 MB", lid);
  EXPECT_FALSE(fs::exists(d / "lid-parallel.png"));
  expect_one_line_failure("render --mesh bowl --size 1024x1024 --memory-budget-mb 8 --out " + picture.string(),
                          "urushi render: an output of 1024x1024 needs 16 MB, over the budget of 8 MB", picture);
  expect_one_line_failure("trace --exhibit builtin --size 1024x1024 --memory-budget-mb 8 --out " + picture.string(),
                          "urushi trace: an output of 1024x1024 needs 24 MB, over the budget of 8 MB", picture);
  expect_one_line_failure("spheremap --size 8192 --memory-budget-mb 100 --out " + map.string(),
                          "urushi spheremap: an output of 8192x8192 needs 3072 MB, over the budget of 100 MB", map);
  expect_one_line_failure("makie --photo " + fixture("makie/shot_3.png") +
                              " --urushi 0.02,0.01,0.01 --metal 0.9,0.7,0.3 --memory-budget-mb 4 --preview " +
                              (d / "preview.png").string() + " --out " + picture.string(),
                          "urushi makie: an output of 320x240 needs 5 MB, over the budget of 4 MB", picture);
  EXPECT_FALSE(fs::exists(d / "preview.png"));
  expect_one_line_failure("render --mesh bowl --memory-budget-mb 0 --out " + picture.string(), "--memory-budget-mb",
                          picture);
  // Raised, the same render is drawn.
  const auto raised = urushi("render --mesh bowl --size 1024x1024 --memory-budget-mb 16 --out " + picture.string());
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

// A texture over the photo budget is refused from its header; --max-megapixels raises the budget.
TEST(Cli, ATextureOverThePixelBudgetIsRefusedUntilRaised) {
  const fs::path d = scratch();
  const fs::path texture = d / "wide.png", picture = d / "out.png";
  ASSERT_TRUE(write_png(texture, ImageRgba8(1200, 1000)).ok());  // 1.2 MP
  expect_one_line_failure("render --texture " + texture.string() + " --max-megapixels 1 --out " + picture.string(),
                          texture.string() + ": 1200x1000 pixels (1.2 MP) is over the budget of 1.0 MP", picture);
  const auto raised =
      urushi("render --texture " + texture.string() + " --max-megapixels 2 --size 64x64 --out " + picture.string());
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

TEST(Cli, CameraInsideTheMeshStillRenders) {
  fs::path out = scratch() / "inside.png";
  CommandResult r = urushi("render --mesh sphere --eye 0,0,0 --target 0,0,-1 --size 64x64 --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

TEST(Spheremap, WritesTheMapTheOverlayAndTheError) {
  const fs::path exr = scratch() / "map.exr", png = scratch() / "map.png", overlay = scratch() / "mesh.png";
  CommandResult r = urushi("spheremap --fast --compare --spread 3 --size 64 --out " + exr.string() +
                           " --mesh-overlay " + overlay.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(exr));
  EXPECT_NE(r.out.find("rms="), std::string::npos) << r.out;
  auto picture = read_png(overlay);
  ASSERT_TRUE(picture.ok()) << picture.error().message;
  EXPECT_EQ(picture->width(), 64);
  r = urushi(
      "spheremap --brdf silver-metallic-paint --lights \"directional 0,1,1 colour 1,0.9,0.8 intensity 2; "
      "point 3,3,8 intensity 40 falloff 1,0,0.01\" --size 48 --out " +
      png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(png));
}

TEST(Spheremap, BadInputIsOneLineAndNoOutput) {
  const fs::path out = scratch() / "never.exr";
  const std::string to = " --out " + out.string();
  expect_one_line_failure("spheremap --lights \"directional 0,0,0\"" + to, "light 1: direction is zero", out);
  expect_one_line_failure("spheremap --lights \"directional 0,0,1 intensity -2\"" + to, "intensity", out);
  expect_one_line_failure("spheremap --lights \"directional 0,0,1; point 0,0,0.5\"" + to, "light 2", out);
  expect_one_line_failure("spheremap --lights \"spot 0,0,1\"" + to, "'spot'", out);
  expect_one_line_failure("spheremap --size 0" + to, "--size", out);
  expect_one_line_failure("spheremap --size 100000" + to, "--size", out);
  expect_one_line_failure("spheremap --brdf no-such-paint" + to, "presets:", out);
  expect_one_line_failure("spheremap --mesh-overlay " + (scratch() / "m.png").string() + to, "needs --fast", out);
  const fs::path short_merl = scratch() / "short.binary";
  std::ofstream(short_merl) << "not a MERL file at all";
  expect_one_line_failure("spheremap --brdf " + short_merl.string() + to, short_merl.string(), out);
  expect_one_line_failure("spheremap --out " + (scratch() / "map.tiff").string(), "must end in .exr or .png",
                          scratch() / "map.tiff");
}

}  // namespace
}  // namespace urushi
