// `urushi makie` seen from the shell, on fixtures/decompose: a good run writes the texture, its EXR and the
// preview with p close to the truth; bad input gives one line on stderr naming the option or file, a non-zero
// exit and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/image/exr.h"
#include "core/image/png.h"
#include "tests/makie/fixture_colours.h"
#include "tests/makie/synthetic_item.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;
using testing::slurp;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "makie" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::create_directories(d);
  return d;
}

std::string fixture(const std::string& name) {
  return std::string(URUSHI_FIXTURES) + "/decompose/" + name;
}

CommandResult makie(const std::string& args) {
  return testing::run_urushi("makie " + args, scratch());
}

const std::string kSamples = " --urushi-sample " + fixture("red_sample.png") + " --urushi-sample " +
                             fixture("green_sample.png") + " --urushi-sample " + fixture("white_sample.png");

// An HDR photo is in the camera's units: without --white or --exposure the metal's strongest channel is taken
// as 0.9 of white (one factor for all channels), so the texture neither saturates nor depends on the units.
TEST(MakieCli, ScalesAnHdrPhotoByTheMetal) {
  const fs::path photo = scratch() / "photo.exr", out = scratch() / "texture.png", exr = scratch() / "texture.exr";
  const glm::vec3 red(400, 60, 30), metal(2000, 1500, 700);  // camera units, far above 1
  ImageRgbaF image(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const glm::vec3 t = x < 4 ? red : metal;
      image.at(x, y) = {t.x, t.y, t.z, 1.0f};
    }
  ASSERT_TRUE(write_exr(photo, image, ExrPixelType::Float).ok());
  const CommandResult r = makie("--photo " + photo.string() +
                                " --urushi 400,60,30 --urushi 20,400,40 --urushi "
                                "30,40,400 --metal 2000,1500,700 --out " +
                                out.string() + " --exr " + exr.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto linear = read_exr(exr);
  ASSERT_TRUE(linear.ok()) << linear.error().message;
  const float scale = 0.9f / 2000.0f;
  EXPECT_NEAR(linear->at(0, 0).r, red.x * scale, 1e-5f);
  EXPECT_NEAR(linear->at(0, 0).g, red.y * scale, 1e-5f);
  EXPECT_NEAR(linear->at(0, 0).b, red.z * scale, 1e-5f);
  EXPECT_NEAR(linear->at(0, 0).a, 0.0f, 1e-6f);
  EXPECT_NEAR(linear->at(7, 0).a, 1.0f, 1e-5f);
  // --exposure overrides it: 2^0 leaves the camera's units.
  ASSERT_EQ(makie("--photo " + photo.string() +
                  " --urushi 400,60,30 --urushi 20,400,40 --urushi 30,40,400 "
                  "--metal 2000,1500,700 --exposure 0 --out " +
                  out.string() + " --exr " + exr.string())
                .exit_code,
            0);
  linear = read_exr(exr);
  ASSERT_TRUE(linear.ok());
  EXPECT_NEAR(linear->at(0, 0).r, red.x, 1e-2f);
}

TEST(MakieCli, DecomposesTheFixture) {
  const fs::path out = scratch() / "texture.png", exr = scratch() / "texture.exr", preview = scratch() / "preview.png";
  fs::remove(out), fs::remove(exr), fs::remove(preview);
  const CommandResult r =
      makie("--photo " + fixture("item.png") + kSamples + " --metal-rect " + testing::kFixtureGoldRect + " --out " +
            out.string() + " --exr " + exr.string() + " --preview " + preview.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("96x64"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("condition"), std::string::npos) << r.err;
  auto texture = read_png(out);
  ASSERT_TRUE(texture.ok()) << texture.error().message;
  auto linear = read_exr(exr);
  ASSERT_TRUE(linear.ok()) << linear.error().message;
  ASSERT_TRUE(read_png(preview).ok());
  const auto truth =
      testing::make_item(testing::kFixtureWidth, testing::kFixtureHeight,
                         {testing::kFixtureRed, testing::kFixtureGreen, testing::kFixtureWhite}, testing::kFixtureGold);
  // The photo is 8-bit sRGB and the colours come from 16×16 samples with 2 % noise: p within a few codes.
  double error = 0;
  for (std::size_t k = 0; k < truth.p.size(); ++k) {
    error += std::abs(texture->data()[k].a / 255.0 - truth.p[k]);
    EXPECT_NEAR(linear->data()[k].a, texture->data()[k].a / 255.0, 0.5 / 255 + 1e-6);
  }
  const double mean = error / static_cast<double>(truth.p.size());
  RecordProperty("mean_p_error", std::to_string(mean));
  EXPECT_LT(mean, 0.02);
}

TEST(MakieCli, TypedColoursAndOneUrushiRect) {
  const fs::path out = scratch() / "texture.png";
  fs::remove(out);
  const CommandResult r = makie("--photo " + fixture("item.png") + " --urushi-rect " + testing::kFixtureRedRect +
                                " --urushi 0.04,0.22,0.03 --urushi 0.55,0.53,0.48 --metal 0.85,0.62,0.22 --out " +
                                out.string() + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

void expect_one_line_failure(const std::string& args, const std::vector<std::string>& must_mention) {
  const fs::path dir = scratch();
  const fs::path out = dir / "never.png", exr = dir / "never.exr", preview = dir / "never_preview.png";
  const CommandResult r =
      makie(args + " --out " + out.string() + " --exr " + exr.string() + " --preview " + preview.string());
  EXPECT_NE(r.exit_code, 0) << args;
  for (const std::string& m : must_mention)
    EXPECT_NE(r.err.find(m), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(exr));
  EXPECT_FALSE(fs::exists(preview));
}

TEST(MakieCli, BadInputIsOneLineAndNoOutput) {
  const std::string photo = " --photo " + fixture("item.png");
  const std::string metal = " --metal 0.85,0.62,0.22";
  expect_one_line_failure(photo + " --urushi -0.1,0.2,0.3" + metal, {"--urushi -0.1,0.2,0.3", "negative"});
  expect_one_line_failure(photo + " --urushi nan,0.2,0.3" + metal, {"--urushi nan,0.2,0.3", "finite"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1,0.1 --metal inf,1,1", {"--metal inf,1,1"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1" + metal, {"--urushi 0.4,0.1"});
  expect_one_line_failure(" --photo " + fixture("truncated.png") + " --urushi 0.4,0.1,0.1" + metal, {"truncated.png"});
  expect_one_line_failure(" --photo /nonexistent/item.png --urushi 0.4,0.1,0.1" + metal, {"/nonexistent/item.png"});
  expect_one_line_failure(photo + " --urushi-sample " + fixture("truncated.png") + metal,
                          {"--urushi-sample", "truncated.png"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1,0.1 --metal-rect 90,60,10,10",
                          {"--metal-rect 90,60,10,10", "item.png", "not inside", "96x64"});
  expect_one_line_failure(photo + " --urushi-rect 0,0,5 " + metal, {"--urushi-rect 0,0,5"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1,0.1 --urushi 0.4,0.101,0.1" + metal,
                          {"urushi 1", "urushi 2", "condition number"});
  expect_one_line_failure(photo + metal, {"one to three urushi"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1,0.1", {"metal"});
  expect_one_line_failure(photo + " --urushi 0.4,0.1,0.1 --metal 1,1,1 --metal-rect 1,1,9,9", {"only one of --metal"});
}

}  // namespace
}  // namespace urushi
