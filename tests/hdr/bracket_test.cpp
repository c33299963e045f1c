// Reading brackets from sidecars: good ones load as the codes that were written, and every bad one is refused
// with one line naming the file and the problem.
#include "core/hdr/bracket.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/image/png.h"
#include "tests/hdr/synthetic_bracket.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path folder(const std::string& name) {
  const fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "hdr" / "bracket" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

ImageRgba8 shot_image(const Bracket& b, std::size_t j) {
  ImageRgba8 image(b.width, b.height);
  for (std::size_t i = 0; i < b.pixels(); ++i)
    image.pixels()[i] =
        Rgba8{static_cast<std::uint8_t>(b.codes[j][i * 3]), static_cast<std::uint8_t>(b.codes[j][i * 3 + 1]),
              static_cast<std::uint8_t>(b.codes[j][i * 3 + 2]), 255};
  return image;
}

// Shots shot_0.png … and a sidecar listing them with `exposures`; the sidecar's path.
fs::path write_bracket(const fs::path& dir, const Bracket& b, const std::string& shots_json) {
  for (std::size_t j = 0; j < b.shots(); ++j)
    EXPECT_TRUE(write_png(dir / ("shot_" + std::to_string(j) + ".png"), shot_image(b, j)).ok());
  const fs::path sidecar = dir / "bracket.json";
  std::ofstream(sidecar) << "{ \"format\": \"urushi-bracket 1\", \"shots\": [" << shots_json << "] }";
  return sidecar;
}

std::string shots(const std::vector<double>& t) {
  std::string s;
  for (std::size_t j = 0; j < t.size(); ++j)
    s += (j ? ", " : "") + std::string("{ \"file\": \"shot_") + std::to_string(j) +
         ".png\", \"exposure_s\": " + std::to_string(t[j]) + " }";
  return s;
}

Bracket small_bracket(int shots = 3) {
  return synthetic::shoot(synthetic::lacquer_scene(24, 16), synthetic::CameraModel{}, synthetic::stops(shots), 9);
}

void expect_error(const fs::path& sidecar, const std::string& names, const std::string& problem) {
  auto b = read_bracket(sidecar);
  ASSERT_FALSE(b.ok()) << problem;
  const std::string& m = b.error().message;
  EXPECT_NE(m.find(names), std::string::npos) << m;
  EXPECT_NE(m.find(problem), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(Bracket, SidecarLoadsTheCodesWritten) {
  const Bracket b = small_bracket();
  const fs::path sidecar = write_bracket(folder("good"), b, shots(b.exposures));
  auto read = read_bracket(sidecar);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->levels, 256);
  EXPECT_EQ(read->width, 24);
  EXPECT_EQ(read->codes, b.codes);
  for (std::size_t j = 0; j < b.shots(); ++j) EXPECT_NEAR(read->exposures[j], b.exposures[j], 1e-6);
}

TEST(Bracket, SixteenBitShotsAreBinnedTo1024Levels) {
  const fs::path dir = folder("deep");
  ImageRgba16 a(4, 4, Rgba16{1000, 40000, 65535, 65535}), b(4, 4, Rgba16{2000, 50000, 65535, 65535});
  ASSERT_TRUE(write_png16(dir / "a.png", a).ok());
  ASSERT_TRUE(write_png16(dir / "b.png", b).ok());
  std::ofstream(dir / "s.json") << R"({"format": "urushi-bracket 1", "shots": [
      {"file": "a.png", "exposure_s": 0.01}, {"file": "b.png", "exposure_s": 0.02}]})";
  auto read = read_bracket(dir / "s.json");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->levels, 1024);
  EXPECT_EQ(read->codes[0][0], 1000 >> 6);
  EXPECT_EQ(read->codes[1][1], 50000 >> 6);
  EXPECT_EQ(read->codes[1][2], 1023);
  // One 8-bit shot among 16-bit ones is refused.
  ASSERT_TRUE(write_png(dir / "b.png", ImageRgba8(4, 4, Rgba8{9, 9, 9, 255})).ok());
  expect_error(dir / "s.json", "b.png", "8-bit shot among");
}

TEST(Bracket, BadSidecarsAreOneLineErrors) {
  const Bracket b = small_bracket();
  const fs::path dir = folder("bad");
  const fs::path s = write_bracket(dir, b, shots(b.exposures));
  auto rewrite = [&](const std::string& text) {
    std::ofstream(s) << text;
    return s;
  };
  const std::string head = R"({"format": "urushi-bracket 1", "shots": [)";
  expect_error(rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.1}]})"), "bracket.json", "at least two shots");
  expect_error(rewrite(head + R"({"file": "shot_0.png"}, {"file": "shot_1.png", "exposure_s": 0.2}]})"), "shot_0.png",
               "exposure_s missing");
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": "fast"}, {"file": "shot_1.png", "exposure_s": 0.2}]})"),
      "shot_0.png", "not a number");
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.1}, {"file": "shot_1.png", "exposure_s": 0.1}]})"),
      "shot_1.png", "duplicates");
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.2}, {"file": "shot_1.png", "exposure_s": 0.1}]})"),
      "shot_1.png", "shorter than the previous");
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0}, {"file": "shot_1.png", "exposure_s": 0.1}]})"),
      "shot_0.png", "not a positive");
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.1}, {"file": "gone.png", "exposure_s": 0.2}]})"),
      "gone.png", "");
  expect_error(rewrite(R"({"format": "urushi-bracket 2", "shots": []})"), "bracket.json",
               "is not \"urushi-bracket 1\"");
  expect_error(rewrite("{ not json"), "bracket.json:1:4: ", "syntax error while parsing object key");
  expect_error(dir / "nothing.json", "nothing.json", "no such file");
  // A folder and a pipe are refused before anything opens them (reading a pipe would wait for a writer).
  fs::create_directories(dir / "folder.json");
  expect_error(dir / "folder.json", "folder.json", "not a regular file");
  ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  expect_error(dir / "pipe.json", "pipe.json", "not a regular file");

  // Different sizes.
  ASSERT_TRUE(write_png(dir / "small.png", ImageRgba8(8, 8, Rgba8{50, 50, 50, 255})).ok());
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.1}, {"file": "small.png", "exposure_s": 0.2}]})"),
      "small.png", "8x8, but the first shot is 24x16");
  // An unreadable image.
  std::ofstream(dir / "broken.png") << "\x89PNG\r\n\x1a\n garbage";
  expect_error(
      rewrite(head + R"({"file": "shot_0.png", "exposure_s": 0.1}, {"file": "broken.png", "exposure_s": 0.2}]})"),
      "broken.png", "");
  // All black, all white.
  ASSERT_TRUE(write_png(dir / "black0.png", ImageRgba8(8, 8, Rgba8{0, 0, 0, 255})).ok());
  ASSERT_TRUE(write_png(dir / "black1.png", ImageRgba8(8, 8, Rgba8{0, 0, 0, 255})).ok());
  expect_error(
      rewrite(head + R"({"file": "black0.png", "exposure_s": 0.1}, {"file": "black1.png", "exposure_s": 0.2}]})"),
      "bracket.json", "every shot is black");
  ASSERT_TRUE(write_png(dir / "white0.png", ImageRgba8(8, 8, Rgba8{255, 255, 255, 255})).ok());
  ASSERT_TRUE(write_png(dir / "white1.png", ImageRgba8(8, 8, Rgba8{255, 255, 255, 255})).ok());
  expect_error(
      rewrite(head + R"({"file": "white0.png", "exposure_s": 0.1}, {"file": "white1.png", "exposure_s": 0.2}]})"),
      "bracket.json", "every shot is white");
}

TEST(Bracket, JpegsWithoutExifExposureAreRefused) {
  const fs::path dir = folder("jpeg");
  ASSERT_TRUE(write_png(dir / "not.png", ImageRgba8(4, 4, Rgba8{1, 2, 3, 255})).ok());
  auto b = read_jpeg_bracket({dir / "not.png", dir / "not.png"});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("not.png: not a JPEG"), std::string::npos) << b.error().message;
  const fs::path jpeg = fs::path(URUSHI_FIXTURES) / "image";
  for (const auto& entry : fs::directory_iterator(jpeg)) {
    if (entry.path().extension() != ".jpg") continue;
    auto r = read_jpeg_bracket({entry.path(), entry.path()});
    ASSERT_FALSE(r.ok());  // the same file twice is a duplicate exposure if it has EXIF, or has none
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace urushi
