// `urushi hdr` from the shell: calibrate and merge a bracket written to disk, and bad input gives one line on
// stderr, a non-zero exit and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/hdr/response.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "tests/hdr/synthetic_bracket.h"
#include "tests/support/png_bomb.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "hdr" / "cli" / info->name();
  fs::create_directories(d);
  return d;
}

CommandResult urushi(const std::string& args) {
  return testing::run_urushi(args, scratch());
}

void expect_one_line_failure(const std::string& args, const std::string& must_mention, const fs::path& output) {
  testing::expect_one_line_failure(urushi(args), args, must_mention, output);
}

// A small 5-shot bracket on disk; the sidecar's path.
fs::path write_bracket(const fs::path& dir) {
  const Bracket b =
      synthetic::shoot(synthetic::lacquer_scene(64, 48), synthetic::CameraModel{}, synthetic::stops(9), 5);
  std::string shots;
  for (std::size_t j = 0; j < b.shots(); ++j) {
    ImageRgba8 image(b.width, b.height);
    for (std::size_t i = 0; i < b.pixels(); ++i)
      image.pixels()[i] =
          Rgba8{static_cast<std::uint8_t>(b.codes[j][i * 3]), static_cast<std::uint8_t>(b.codes[j][i * 3 + 1]),
                static_cast<std::uint8_t>(b.codes[j][i * 3 + 2]), 255};
    const std::string name = "shot_" + std::to_string(j) + ".png";
    EXPECT_TRUE(write_png(dir / name, image).ok());
    char exposure[64];
    std::snprintf(exposure, sizeof exposure, "%.9g", b.exposures[j]);
    shots += (j ? ", " : "") + std::string("{\"file\": \"") + name + "\", \"exposure_s\": " + exposure + "}";
  }
  std::ofstream(dir / "bracket.json") << "{\"format\": \"urushi-bracket 1\", \"shots\": [" << shots << "]}";
  return dir / "bracket.json";
}

TEST(HdrCli, CalibratesAndMerges) {
  const fs::path dir = scratch();
  const fs::path sidecar = write_bracket(dir);
  const fs::path response = dir / "camera.response", radiance = dir / "radiance.exr", mask = dir / "mask.png";
  fs::remove(response);
  fs::remove(radiance);
  const FrameRect card = synthetic::patch_rect(synthetic::kGreyCard, 64, 48);
  const std::string neutral = std::to_string(card.x) + "," + std::to_string(card.y) + "," + std::to_string(card.width) +
                              "," + std::to_string(card.height);
  CommandResult r = urushi("hdr calibrate --bracket " + sidecar.string() + " --samples 300 --neutral " + neutral +
                           " --out " + response.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("9 shots"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  auto read = read_response(response);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_NE(read->balance.find("neutral rectangle " + neutral), std::string::npos) << read->balance;

  r = urushi("hdr merge --bracket " + sidecar.string() + " --response " + response.string() + " --out " +
             radiance.string() + " --mask " + mask.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("flagged pixels"), std::string::npos) << r.err;
  auto exr = read_exr(radiance);
  ASSERT_TRUE(exr.ok());
  EXPECT_EQ(exr->width(), 64);
  // The gold highlight is clipped in every shot: alpha 0 in the radiance, set in the mask.
  EXPECT_EQ(exr->at(48, 50 * 48 / 64).a, 0.0f);
  EXPECT_EQ(exr->at(32, 24).a, 1.0f);
  auto m = read_png(mask);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->at(48, 50 * 48 / 64).r, 255);
  EXPECT_EQ(m->at(32, 24).r, 0);

  const fs::path linear = dir / "linear.exr";
  r = urushi("hdr linearise --in " + (dir / "shot_4.png").string() + " --gamma 2.2 --out " + linear.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_exr(linear).ok());
}

TEST(HdrCli, BadInputIsOneLineAndNoOutput) {
  const fs::path dir = scratch();
  const fs::path sidecar = write_bracket(dir);
  const fs::path out = dir / "never.response", exr = dir / "never.exr";
  const std::string c = "hdr calibrate --bracket " + sidecar.string() + " --out " + out.string();
  expect_one_line_failure("hdr", "calibrate, merge or linearise", out);
  expect_one_line_failure("hdr bake", "bake", out);
  expect_one_line_failure("hdr calibrate --out " + out.string(), "--bracket", out);
  expect_one_line_failure("hdr calibrate --bracket /nonexistent/b.json --out " + out.string(), "/nonexistent/b.json",
                          out);
  expect_one_line_failure(c + " --samples 0", "--samples", out);
  expect_one_line_failure(c + " --lambda -1", "--lambda", out);
  expect_one_line_failure(c + " --neutral 1,2,3", "--neutral", out);
  expect_one_line_failure(c + " --neutral 60,40,10,10", "not inside", out);
  expect_one_line_failure(c + " --jpegs a.jpg,b.jpg", "alternatives", out);
  expect_one_line_failure("hdr calibrate --jpegs " + (dir / "shot_0.png").string() + "," +
                              (dir / "shot_1.png").string() + " --out " + out.string(),
                          "shot_0.png: not a JPEG", out);
  expect_one_line_failure(c + " --bogus 1", "--bogus", out);

  const fs::path bad_response = dir / "bad.response";
  std::ofstream(bad_response) << "urushi-response 2\nlevels 256\n";
  const std::string m = "hdr merge --bracket " + sidecar.string() + " --out " + exr.string();
  expect_one_line_failure(m, "--response", exr);
  expect_one_line_failure(m + " --response " + bad_response.string(), "bad.response", exr);
  expect_one_line_failure(m + " --response /nonexistent/c.response", "/nonexistent/c.response", exr);
  // A 1024-level response for 8-bit shots.
  CameraResponse deep{1024, {}};
  for (auto& g : deep.g)
    for (int z = 0; z < 1024; ++z) g.push_back(z * 0.01);
  ASSERT_TRUE(write_response(dir / "deep.response", deep).ok());
  expect_one_line_failure(m + " --response " + (dir / "deep.response").string(), "1024 levels", exr);

  expect_one_line_failure("hdr linearise --in /nonexistent/p.png --out " + exr.string(), "/nonexistent/p.png", exr);
  expect_one_line_failure("hdr linearise --in " + (dir / "shot_0.png").string() + " --gamma x --out " + exr.string(),
                          "--gamma", exr);
}

// A 0.89 MB PNG that inflates to 16384x14000 was a std::bad_alloc abort in `hdr linearise`; now the header is
// judged against the pixel budget, and --max-megapixels moves the budget.
TEST(HdrCli, PngBombIsRefusedByThePixelBudget) {
  const fs::path dir = scratch();
  const fs::path bomb = dir / "bomb.png", exr = dir / "bomb.exr";
  ASSERT_TRUE(testing::write_png_bomb(bomb, 16384, 14000));
  fs::remove(exr);
  expect_one_line_failure("hdr linearise --in " + bomb.string() + " --out " + exr.string(),
                          bomb.string() + ": 16384x14000 pixels (229.4 MP) is over the budget of 67.1 MP", exr);
  expect_one_line_failure("hdr linearise --in " + bomb.string() + " --max-megapixels 200 --out " + exr.string(),
                          "over the budget of 200.0 MP", exr);
  expect_one_line_failure("hdr linearise --in " + bomb.string() + " --max-megapixels 0 --out " + exr.string(),
                          "--max-megapixels", exr);
}

// 20,000 shots naming one PNG reached 3.9 GB in calibrate and merge; the count is refused before any shot is read.
TEST(HdrCli, BracketsAreBoundedBeforeTheirShotsAreRead) {
  const fs::path dir = scratch();
  const fs::path sidecar = write_bracket(dir);
  const fs::path response = dir / "camera.response", radiance = dir / "radiance.exr";
  fs::remove(response);
  ASSERT_EQ(urushi("hdr calibrate --bracket " + sidecar.string() + " --out " + response.string()).exit_code, 0);
  std::string shots;
  for (int j = 0; j < 20000; ++j)
    shots += (j ? ", " : "") + std::string("{\"file\": \"shot_0.png\", \"exposure_s\": ") + std::to_string(j + 1) + "}";
  const fs::path many = dir / "many.json";
  std::ofstream(many) << "{\"format\": \"urushi-bracket 1\", \"shots\": [" << shots << "]}";
  const std::string says = many.string() + ": 20000 shots; a bracket has at most 64";
  const fs::path other = dir / "other.response";
  expect_one_line_failure("hdr calibrate --bracket " + many.string() + " --out " + other.string(), says, other);
  expect_one_line_failure(
      "hdr merge --bracket " + many.string() + " --response " + response.string() + " --out " + radiance.string(), says,
      radiance);

  // Nine shots each within a budget of 3072 pixels (64x48), but over the bracket's 8 x 3072 together.
  std::string nine;
  for (int j = 0; j < 9; ++j)
    nine += (j ? ", " : "") + std::string("{\"file\": \"shot_0.png\", \"exposure_s\": ") + std::to_string(j + 1) + "}";
  std::ofstream(dir / "nine.json") << "{\"format\": \"urushi-bracket 1\", \"shots\": [" << nine << "]}";
  auto read = read_bracket(dir / "nine.json", 64 * 48);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message,
            (dir / "nine.json").string() + ": 9 shots of 64x48 make 0.0276 MP, over the bracket's budget of 0.0246 MP");
}

}  // namespace
}  // namespace urushi
