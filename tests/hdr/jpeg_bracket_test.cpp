// A bracket as a camera delivers it: JPEGs whose exposure time is only in EXIF, named in an order that says
// nothing about exposure. read_jpeg_bracket (and `urushi hdr calibrate --jpegs`) must read the exposures
// exactly, sort the shots by them, and the calibration must still recover the camera's response through the
// compression.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/hdr/bracket.h"
#include "core/hdr/calibrate.h"
#include "core/hdr/response.h"
#include "tests/hdr/synthetic_bracket.h"
#include "tests/image/patterns.h"
#include "tests/support/urushi_command.h"
#include "tests/support/write_jpeg.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

// Quality 100 with 4:4:4 sampling: what remains is the YCbCr conversion's rounding and the DCT's, about one
// code.
constexpr int kQuality = 100;
// The file names' order is not the exposures' (file k holds shot kShuffle[k]).
constexpr std::array<std::size_t, 9> kShuffle{4, 0, 7, 2, 8, 1, 6, 3, 5};

struct JpegBracket {
  synthetic::CameraModel camera;
  Bracket shots;                // the camera's codes before compression, exposures 1/256 … 1 s
  std::vector<fs::path> files;  // in kShuffle order
};

const JpegBracket& jpeg_bracket() {
  static const JpegBracket b = [] {
    JpegBracket j;
    j.shots = synthetic::shoot(synthetic::lacquer_scene(160, 120), j.camera, synthetic::stops(), 42);
    const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "hdr" / "jpeg_bracket";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (std::size_t k = 0; k < kShuffle.size(); ++k) {
      const std::size_t shot = kShuffle[k];
      ImageRgba8 image(j.shots.width, j.shots.height);
      for (std::size_t i = 0; i < j.shots.pixels(); ++i) {
        const std::uint16_t* z = &j.shots.codes[shot][i * 3];
        image.pixels()[i] = Rgba8{static_cast<std::uint8_t>(z[0]), static_cast<std::uint8_t>(z[1]),
                                  static_cast<std::uint8_t>(z[2]), 255};
      }
      // 1/256 … 1/1 s as EXIF rationals, in both byte orders.
      const auto denominator = static_cast<std::uint32_t>(std::lround(1.0 / j.shots.exposures[shot]));
      const fs::path file = dir / ("IMG_" + std::to_string(1000 + k) + ".jpg");
      EXPECT_TRUE(testing::write_jpeg(file, image, kQuality, fixtures::exif_tiff(k % 2 == 0, 1, denominator)).ok());
      j.files.push_back(file);
    }
    return j;
  }();
  return b;
}

TEST(JpegBracket, ExifExposuresAreExactAndSorted) {
  const JpegBracket& j = jpeg_bracket();
  auto read = read_jpeg_bracket(j.files);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->shots(), j.shots.shots());
  EXPECT_EQ(read->levels, kLevels8);
  EXPECT_EQ(read->width, j.shots.width);
  for (std::size_t s = 0; s < read->shots(); ++s) {
    EXPECT_EQ(read->exposures[s], j.shots.exposures[s]) << "shot " << s;  // 1/2^k: exact in a double
    const std::size_t k = static_cast<std::size_t>(std::find(kShuffle.begin(), kShuffle.end(), s) - kShuffle.begin());
    EXPECT_EQ(read->files[s], j.files[k].string()) << "shot " << s;
  }
  // What compression did to the codes: at quality 100 and 4:4:4, a few codes at worst, a third on average.
  int worst = 0;
  double sum = 0;
  for (std::size_t s = 0; s < read->shots(); ++s)
    for (std::size_t i = 0; i < read->codes[s].size(); ++i) {
      const int d = std::abs(int(read->codes[s][i]) - int(j.shots.codes[s][i]));
      worst = std::max(worst, d);
      sum += d;
    }
  const double mean = sum / (static_cast<double>(read->shots()) * static_cast<double>(read->codes[0].size()));
  RecordProperty("worst_code_change", std::to_string(worst));
  RecordProperty("mean_code_change", std::to_string(mean));
  EXPECT_LE(worst, 6) << "measured 4";
  EXPECT_LT(mean, 0.5) << "measured 0.37";
}

TEST(JpegBracket, CalibrationRecoversTheResponseThroughCompression) {
  const JpegBracket& j = jpeg_bracket();
  auto read = read_jpeg_bracket(j.files);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ThreadPool pool(2);
  auto from_jpeg = calibrate_response(*read, {}, pool);
  auto from_codes = calibrate_response(j.shots, {}, pool);
  ASSERT_TRUE(from_jpeg.ok() && from_codes.ok());
  const CameraResponse truth = synthetic::true_response(j.camera);
  for (int c = 0; c < 3; ++c) {
    const synthetic::ResponseError e = synthetic::response_error(from_jpeg->response, truth, c);
    const synthetic::ResponseError raw = synthetic::response_error(from_codes->response, truth, c);
    RecordProperty("jpeg_rms_stops_" + std::to_string(c), std::to_string(e.rms_stops));
    // The uncompressed codes' bounds hold (hdr_test: rms 0.04, worst 0.08 stops), and compression costs less
    // than 0.01 stops rms. Measured rms 0.018, 0.024, 0.017 (uncompressed 0.017, 0.028, 0.020), worst 0.035,
    // 0.045, 0.030: the code changes are small and unbiased, and average out over the samples.
    EXPECT_LT(e.rms_stops, 0.04) << "channel " << c;
    EXPECT_LT(e.worst_stops, 0.08) << "channel " << c;
    EXPECT_LT(e.rms_stops, raw.rms_stops + 0.01) << "channel " << c;
  }

  // The same through the command line, with the files in the same shuffled order: the same response, bit for
  // bit (the command's defaults are CalibrationOptions'; the response file round-trips exactly).
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "hdr" / "jpeg_bracket_cli";
  fs::create_directories(dir);
  const fs::path out = dir / "camera.response";
  fs::remove(out);
  std::string list;
  for (const fs::path& f : j.files) list += (list.empty() ? "" : ",") + f.string();
  const testing::CommandResult r = testing::run_urushi("hdr calibrate --jpegs " + list + " --out " + out.string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("9 shots"), std::string::npos) << r.err;
  auto file = read_response(out);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->g, from_jpeg->response.g);
}

}  // namespace
}  // namespace urushi
