// `urushi nashiji` from the shell (issue 8): pictures of the asked size, the three stereo pictures of
// --stereo all, the built-in description written by --write-coat and traced back by --coat as the same lid,
// a user's coat actually used, and bad input — a bad coat file, a bad --stereo, --spp 0 — refused in one line
// with no picture written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/image/png.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "nashiji_cli" / info->name();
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

// "27313" from "... 27313 flakes in 15.2 MB ...", the command's report.
std::string flakes_reported(const std::string& err) {
  const std::size_t end = err.find(" flakes in ");
  if (end == std::string::npos) return "none";
  const std::size_t start = err.rfind(' ', end - 1) + 1;
  return err.substr(start, end - start);
}

// The mean of R, G and B over a picture's middle half, in 8-bit levels.
double middle_mean(const ImageRgba8& p) {
  double sum = 0;
  int n = 0;
  for (int y = p.height() / 4; y < p.height() * 3 / 4; ++y)
    for (int x = p.width() / 4; x < p.width() * 3 / 4; ++x, ++n)
      sum += (p.at(x, y).r + p.at(x, y).g + p.at(x, y).b) / 3.0;
  return sum / n;
}

TEST(NashijiCli, WritesAPictureOfTheAskedSize) {
  const fs::path out = scratch() / "x.png";
  CommandResult r = urushi("nashiji --size 64x48 --spp 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto picture = read_png(out);
  ASSERT_TRUE(picture.ok()) << picture.error().message;
  EXPECT_EQ(picture->width(), 64);
  EXPECT_EQ(picture->height(), 48);
}

TEST(NashijiCli, StereoAllWritesTheThreePictures) {
  const fs::path out = scratch() / "x.png";
  CommandResult r = urushi("nashiji --size 64x48 --spp 1 --stereo all --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& [name, width] : {std::pair{"x-parallel.png", 128}, {"x-cross.png", 128}, {"x-anaglyph.png", 64}}) {
    auto picture = read_png(scratch() / name);
    ASSERT_TRUE(picture.ok()) << name;
    EXPECT_EQ(picture->width(), width) << name;
    EXPECT_EQ(picture->height(), 48) << name;
  }
}

TEST(NashijiCli, TheWrittenBuiltInCoatTracesAsTheBuiltInLid) {
  const fs::path coat = scratch() / "lid.json", builtin = scratch() / "builtin.png", described = scratch() / "coat.png";
  CommandResult r = urushi("nashiji --write-coat " + coat.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(coat));
  EXPECT_TRUE(fs::exists(scratch() / "lid-motif.png"));
  r = urushi("nashiji --size 64x48 --spp 1 --out " + builtin.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string builtin_flakes = flakes_reported(r.err);
  r = urushi("nashiji --coat " + coat.string() + " --size 64x48 --spp 1 --out " + described.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(flakes_reported(r.err), builtin_flakes);  // the same flakes were made
  EXPECT_GT(std::stoi(builtin_flakes), 10'000) << builtin_flakes;
  auto a = read_png(builtin), b = read_png(described);
  ASSERT_TRUE(a.ok() && b.ok());
  std::set<int> levels;  // a picture of the lid, not a blank one that any two runs would share
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) levels.insert(a->at(x, y).g);
  EXPECT_GT(levels.size(), 10u);
  // The density map and motif went through 16-bit PNGs: at most a stray flake may differ.
  double difference = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) difference += std::abs(a->at(x, y).g - b->at(x, y).g);
  EXPECT_LT(difference / (64 * 48), 0.5);
}

TEST(NashijiCli, TheCoatFileIsTheOneTraced) {
  // A pale ground under a clear layer: far brighter than the built-in lid's dark urushi.
  const fs::path coat = scratch() / "pale.json", pale = scratch() / "pale.png", builtin = scratch() / "builtin.png";
  std::ofstream(coat) << R"({"format": "urushi-nashiji 1", "ground": [0.7, 0.7, 0.7],
    "varnish": {"absorption": [0, 0, 0]}, "layers": [{"density": 0, "absorption": [0, 0, 0]}]})";
  CommandResult r = urushi("nashiji --coat " + coat.string() + " --size 64x48 --spp 1 --out " + pale.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = urushi("nashiji --size 64x48 --spp 1 --out " + builtin.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto p = read_png(pale), b = read_png(builtin);
  ASSERT_TRUE(p.ok() && b.ok());
  EXPECT_GT(middle_mean(*p), middle_mean(*b) + 40) << middle_mean(*p) << " vs " << middle_mean(*b);
}

TEST(NashijiCli, BadInputFailsInOneLineAndWritesNothing) {
  const fs::path out = scratch() / "x.png";
  const fs::path coat = scratch() / "bad.json";
  std::ofstream(coat) << R"({"format": "urushi-nashiji 1", "layers": [{"density": -3}]})";
  const std::string bad_coat = "nashiji --coat " + coat.string() + " --size 64x48 --spp 1 --out " + out.string();
  testing::expect_one_line_failure(urushi(bad_coat), bad_coat, coat.string() + ": layers[0].density: must be >= 0",
                                   out);
  const std::string missing = "nashiji --coat " + (scratch() / "none.json").string() + " --out " + out.string();
  testing::expect_one_line_failure(urushi(missing), missing, "none.json: no such file", out);
  const std::string stereo = "nashiji --size 64x48 --spp 1 --stereo sideways --out " + out.string();
  testing::expect_one_line_failure(urushi(stereo), stereo, "stereo", out);
  const std::string spp = "nashiji --size 64x48 --spp 0 --out " + out.string();
  testing::expect_one_line_failure(urushi(spp), spp, "spp", out);
  const std::string both = "nashiji --write-coat " + (scratch() / "lid.json").string() + " --out " + out.string();
  testing::expect_one_line_failure(urushi(both), both, "write-coat", scratch() / "lid.json");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace urushi
