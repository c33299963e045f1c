// Response recovery and merging against a synthetic camera whose response and scene are known
// (synthetic_bracket.h): errors are measured in stops / natural-log units after removing the free constants that
// Debevec & Malik's method cannot know (one offset per channel in g, one scale per channel in radiance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/hdr/calibrate.h"
#include "core/hdr/linearise.h"
#include "core/hdr/merge.h"
#include "core/image/colour.h"
#include "tests/hdr/synthetic_bracket.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
using synthetic::CameraModel;
using synthetic::response_error;
using synthetic::ResponseError;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// |ln(L/L_true)| per unflagged pixel and channel, after one least-squares log-scale per channel.
std::array<std::vector<double>, 3> radiance_errors(const ImageRgbaF& merged, const ImageRgbaF& scene) {
  std::array<std::vector<double>, 3> errors;
  for (int c = 0; c < 3; ++c) {
    double offset = 0;
    std::size_t n = 0;
    auto value = [&](const RgbaF& p) { return c == 0 ? p.r : c == 1 ? p.g : p.b; };
    for (int y = 0; y < scene.height(); ++y)
      for (int x = 0; x < scene.width(); ++x)
        if (merged.at(x, y).a > 0) {
          offset += std::log(value(scene.at(x, y))) - std::log(value(merged.at(x, y)));
          ++n;
        }
    offset /= static_cast<double>(n);
    for (int y = 0; y < scene.height(); ++y)
      for (int x = 0; x < scene.width(); ++x)
        if (merged.at(x, y).a > 0)
          errors[c].push_back(std::abs(std::log(value(merged.at(x, y))) + offset - std::log(value(scene.at(x, y)))));
  }
  return errors;
}

float channel(const RgbaF& p, int c) {
  return c == 0 ? p.r : c == 1 ? p.g : p.b;
}

struct Fixture {
  CameraModel camera;
  CameraResponse truth = synthetic::true_response(camera);
  ImageRgbaF scene = synthetic::lacquer_scene(160, 120);
  Bracket bracket = synthetic::shoot(scene, camera, synthetic::stops(), 42);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(Calibrate, RecoversEachChannelsResponse) {
  ThreadPool pool(2);
  auto cal = calibrate_response(fixture().bracket, {}, pool);
  ASSERT_TRUE(cal.ok()) << cal.error().message;
  EXPECT_GE(cal->samples, 900u);
  for (int c = 0; c < 3; ++c) {
    const ResponseError e = response_error(cal->response, fixture().truth, c);
    RecordProperty("rms_stops_" + std::to_string(c), std::to_string(e.rms_stops));
    // Measured with seed 42: rms 0.017, 0.028, 0.020 stops, worst 0.032, 0.055, 0.031; bounds ~1.45x the worst.
    EXPECT_LT(e.rms_stops, 0.04) << "channel " << c;
    EXPECT_LT(e.worst_stops, 0.08) << "channel " << c;
    EXPECT_EQ(cal->response.g[c][128], 0.0) << "g(mid) = 0 fixes each channel's constant";
  }
  // The channels' curves really differ, so a single shared curve would have failed the bound above (green's
  // curve is off red's by 0.57 stops at worst and blue's by 0.87).
  for (int c : {0, 2}) {
    const double shared =
        response_error(CameraResponse{256, {cal->response.g[1], cal->response.g[1], cal->response.g[1]}},
                       fixture().truth, c)
            .worst_stops;
    EXPECT_GT(shared, 0.3) << "channel " << c;
  }
}

TEST(Calibrate, SamplesCoverDarkAndBrightAndTheWholeFrame) {
  const Bracket& b = fixture().bracket;
  const std::vector<std::size_t> samples = select_samples(b, 400);
  ASSERT_GE(samples.size(), 350u);
  // Both ends of the 17-stop gradient, and the black lacquer patch, get samples; a fixed grid would give the
  // darkest fifth of the frame only a fifth of them, stratification gives it more than its area.
  std::size_t left = 0, right = 0, black = 0, top = 0, bottom = 0;
  for (std::size_t p : samples) {
    const double u = (p % b.width + 0.5) / b.width, v = (p / b.width + 0.5) / b.height;
    left += u < 0.2;
    right += u > 0.8;
    black += synthetic::region(u, v, synthetic::kBlack);
    top += v < 0.5;
    bottom += v >= 0.5;
  }
  EXPECT_GT(left, samples.size() / 10);
  EXPECT_GT(right, samples.size() / 10);
  EXPECT_GT(black, 5u);
  EXPECT_GT(top, samples.size() / 4);
  EXPECT_GT(bottom, samples.size() / 4);
  EXPECT_EQ(samples, select_samples(b, 400)) << "deterministic";
}

TEST(Merge, RadianceWithinBoundsAfterOneScalePerChannel) {
  ThreadPool pool(2);
  auto cal = calibrate_response(fixture().bracket, {}, pool);
  ASSERT_TRUE(cal.ok());
  auto merged = merge_bracket(fixture().bracket, cal->response, pool);
  ASSERT_TRUE(merged.ok()) << merged.error().message;
  auto errors = radiance_errors(merged->radiance, fixture().scene);
  // The noise floor: the same bracket merged with the camera's true response. The darkest pixels of the
  // gradient are a few codes above black even in the longest shot, which is what the 99th percentile measures.
  auto ideal = merge_bracket(fixture().bracket, fixture().truth, pool);
  auto floor = radiance_errors(ideal->radiance, fixture().scene);
  for (int c = 0; c < 3; ++c) {
    // Measured: medians 0.020, 0.025, 0.022, 99th percentiles 0.31, 0.28, 0.28 (ln units); floor medians 0.028,
    // 0.030, 0.023. Bounds ~1.4x the worst channel.
    EXPECT_LT(percentile(errors[c], 0.5), 0.035) << "channel " << c;
    EXPECT_LT(percentile(errors[c], 0.99), 0.40) << "channel " << c;
    EXPECT_LT(percentile(errors[c], 0.5), 1.15 * percentile(floor[c], 0.5) + 0.003) << "channel " << c;
  }
}

TEST(Merge, OnlyTheClippedChannelLosesItsLongShots) {
  // In the red patch only red clips in the long shots. Green and blue must still use them: with a weight shared
  // by the channels (the smallest of the three hats) they would rest on the short shots, where they are a few
  // codes above black.
  const Fixture& f = fixture();
  const CameraResponse& truth = f.truth;
  ThreadPool pool(1);
  auto merged = merge_bracket(f.bracket, truth, pool);
  ASSERT_TRUE(merged.ok());
  std::vector<double> per_channel[3], shared_weight;
  const int width = f.scene.width(), height = f.scene.height();
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!synthetic::in_region(x, y, width, height, synthetic::kRed)) continue;
      const RgbaF p = merged->radiance.at(x, y);
      for (int c = 0; c < 3; ++c)
        per_channel[c].push_back(std::abs(std::log(channel(p, c) / channel(f.scene.at(x, y), c))));
      double sum = 0, total = 0;
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      for (std::size_t j = 0; j < f.bracket.shots(); ++j) {
        double w = 1e9;
        for (int c = 0; c < 3; ++c) w = std::min(w, hat_weight(f.bracket.codes[j][i * 3 + c], 256));
        sum += w * (truth.g[1][f.bracket.codes[j][i * 3 + 1]] - std::log(f.bracket.exposures[j]));
        total += w;
      }
      shared_weight.push_back(std::abs(sum / total - std::log(f.scene.at(x, y).g)));
    }
  ASSERT_GT(per_channel[1].size(), 100u);
  // Green and blue sit at the noise floor of their long shots (720 electrons in the longest, a 3.7 % photon
  // noise). Measured medians 0.008, 0.022, 0.020 against 0.28 with a shared weight: 13x apart.
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(percentile(per_channel[c], 0.5), 0.04) << "channel " << c;
  }
  RecordProperty("shared_weight_median", std::to_string(percentile(shared_weight, 0.5)));
  EXPECT_GT(percentile(shared_weight, 0.5), 3 * percentile(per_channel[1], 0.5)) << "the test can tell the difference";
}

TEST(Merge, PixelsClippedInEveryShotAreFlaggedWithBounds) {
  const Fixture& f = fixture();
  Bracket b = f.bracket;
  const std::size_t dark = 5;  // top-left corner: black in every shot
  for (auto& shot : b.codes) std::memset(&shot[dark * 3], 0, 3 * sizeof(std::uint16_t));
  ThreadPool pool(2);
  auto cal = calibrate_response(b, {}, pool);
  ASSERT_TRUE(cal.ok());
  auto merged = merge_bracket(b, cal->response, pool);
  ASSERT_TRUE(merged.ok());
  std::size_t gold = 0, flagged_gold = 0;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      if (!synthetic::in_region(x, y, b.width, b.height, synthetic::kGold)) continue;
      ++gold;
      const RgbaF p = merged->radiance.at(x, y);
      if (p.a == 0 && merged->mask.at(x, y).r == 255) ++flagged_gold;
      // The bound is the least the pixel can be: the top code in the shortest shot.
      EXPECT_FLOAT_EQ(p.r, std::exp(static_cast<float>(cal->response.g[0][255] - std::log(b.exposures[0]))));
    }
  EXPECT_EQ(flagged_gold, gold);
  const RgbaF d = merged->radiance.at(dark % b.width, dark / b.width);
  EXPECT_EQ(d.a, 0.0f);
  EXPECT_FLOAT_EQ(d.g, std::exp(static_cast<float>(cal->response.g[1][0] - std::log(b.exposures.back()))));
  EXPECT_EQ(merged->dark_flags, 3u);
  EXPECT_GE(merged->bright_flags, 3 * gold);
  EXPECT_GE(merged->flagged_pixels, gold + 1);
  // Everything else is measured: alpha 1.
  EXPECT_EQ(merged->radiance.at(b.width / 2, b.height / 2).a, 1.0f);
}

TEST(Merge, SameBitsAtOneAndTwoThreads) {
  ThreadPool one(1), two(2);
  auto a = calibrate_response(fixture().bracket, {}, one);
  auto b = calibrate_response(fixture().bracket, {}, two);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->response.g, b->response.g);
  auto ma = merge_bracket(fixture().bracket, a->response, one);
  auto mb = merge_bracket(fixture().bracket, b->response, two);
  ASSERT_TRUE(ma.ok() && mb.ok());
  EXPECT_EQ(0, std::memcmp(ma->radiance.data(), mb->radiance.data(), ma->radiance.size() * sizeof(RgbaF)));
}

TEST(Calibrate, NeutralRectangleMakesTheCardGrey) {
  // The scene's grey card: equal radiance in all channels.
  const Fixture& f = fixture();
  const Bracket& b = f.bracket;
  const FrameRect card = synthetic::patch_rect(synthetic::kGreyCard, b.width, b.height);
  ThreadPool pool(2);
  CalibrationOptions options;
  options.neutral = card;
  auto cal = calibrate_response(b, options, pool);
  ASSERT_TRUE(cal.ok()) << cal.error().message;
  EXPECT_NE(cal->response.balance.find("neutral"), std::string::npos);
  const std::array<double, 3> m = mean_log_radiance(b, cal->response, card);
  EXPECT_NEAR(m[0], m[1], 1e-6);
  EXPECT_NEAR(m[2], m[1], 1e-6);
  // Without the card the channels' constants are arbitrary, and here visibly unequal.
  auto plain = calibrate_response(b, {}, pool);
  const std::array<double, 3> p = mean_log_radiance(b, plain->response, card);
  EXPECT_GT(std::abs(p[0] - p[1]) + std::abs(p[2] - p[1]), 0.15) << "measured 0.36";

  options.neutral = FrameRect{150, 110, 20, 20};
  auto outside = calibrate_response(b, options, pool);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("not inside"), std::string::npos);
}

TEST(Calibrate, SixteenBitShotsUse1024Levels) {
  const CameraModel camera;
  const Bracket b = synthetic::shoot(synthetic::lacquer_scene(96, 72), camera, synthetic::stops(), 3, kLevels16);
  ThreadPool pool(2);
  auto cal = calibrate_response(b, {}, pool);
  ASSERT_TRUE(cal.ok()) << cal.error().message;
  ASSERT_EQ(cal->response.levels, 1024);
  const CameraResponse truth = synthetic::true_response(camera, kLevels16);
  for (int c = 0; c < 3; ++c) {
    // Measured: rms 0.016, 0.054, 0.038 stops, worst 0.043, 0.121, 0.077: 1024 unknowns per channel for the
    // same 1000 samples leave each code fewer equations than at 256 levels, so g jitters more from code to code.
    const ResponseError e = response_error(cal->response, truth, c);
    EXPECT_LT(e.rms_stops, 0.08) << c;
    EXPECT_LT(e.worst_stops, 0.18) << c;
  }
}

TEST(Calibrate, UndeterminedResponseIsAnError) {
  // Two shots 16 stops apart: no pixel is unclipped in both, so nothing ties the shots' codes together.
  const Fixture& f = fixture();
  const Bracket b = synthetic::shoot(f.scene, f.camera, {1.0 / 65536, 1.0}, 1);
  ThreadPool pool(1);
  Bracket flat = b;
  for (auto& shot : flat.codes)
    for (auto& z : shot) z = z > 128 ? 255 : 0;
  flat.codes[0][0] = 100;  // one usable code, in one shot only
  auto cal = calibrate_response(flat, {}, pool);
  ASSERT_FALSE(cal.ok());
  EXPECT_NE(cal.error().message.find("not determined"), std::string::npos) << cal.error().message;
}

TEST(ResponseFile, RoundTripsAndRejectsNonsense) {
  ThreadPool pool(2);
  auto cal = calibrate_response(fixture().bracket, {}, pool);
  ASSERT_TRUE(cal.ok());
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "hdr" / "response";
  fs::create_directories(dir);
  const fs::path file = dir / "camera.response";
  ASSERT_TRUE(write_response(file, cal->response).ok());
  auto back = read_response(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (int c = 0; c < 3; ++c)
    for (int z = 0; z < 256; ++z) EXPECT_EQ(back->g[c][z], cal->response.g[c][z]);
  EXPECT_EQ(back->balance, cal->response.balance);
  // Merging with the file's response gives the same picture as with the in-memory one.
  auto a = merge_bracket(fixture().bracket, cal->response, pool);
  auto b = merge_bracket(fixture().bracket, *back, pool);
  EXPECT_EQ(a->radiance, b->radiance);

  std::ifstream in(file);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto expect_bad = [&](std::string text, const std::string& mention) {
    const fs::path bad = dir / "bad.response";
    std::ofstream(bad) << text;
    auto r = read_response(bad);
    ASSERT_FALSE(r.ok()) << mention;
    EXPECT_NE(r.error().message.find("bad.response"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(mention), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  auto replace_line = [&](const std::string& start, const std::string& line) {  // the whole line
    std::string t = good;
    const std::size_t at = t.find("\n" + start) + 1;
    t.replace(at, t.find('\n', at) - at, line);
    return t;
  };
  expect_bad(replace("urushi-response 1", "urushi-response 2"), "unsupported version");
  expect_bad(replace("levels 256", "levels 0"), "levels");
  expect_bad(replace_line("200 ", "200 nan 0 0"), "not a finite number");
  expect_bad(replace("\n200 ", "\n201 "), "code 201 where 200");
  expect_bad(good.substr(0, good.find("\n250 ")), "ends after code 249");
  expect_bad(replace_line("200 ", "200 -5 1 1"), "falls");
  expect_bad("hello\n", "not a response file");
  EXPECT_FALSE(read_response(dir / "missing.response").ok());
  // A 10 MB line, with an ESC in it, is quoted escaped and cut: the message stays a line a terminal shows.
  const std::string huge = replace_line("200 ", "200 1 1 \x1b[2J" + std::string(10'000'000, '9'));
  expect_bad(huge, "blue value \"\\x1b[2J999");
  std::ofstream(dir / "bad.response") << huge;
  EXPECT_LT(read_response(dir / "bad.response").error().message.size(), 300u);
}

TEST(Linearise, SrgbAndGammaCurves) {
  ImageRgba8 image(4, 1);
  image.at(0, 0) = {0, 64, 128, 255};
  image.at(1, 0) = {255, 255, 255, 0};
  const ImageRgbaF s = apply_transfer(image, TransferCurve{});
  EXPECT_EQ(s.at(0, 0).g, srgb8_to_linear(64));
  EXPECT_EQ(s.at(0, 0).b, srgb8_to_linear(128));
  EXPECT_EQ(s.at(0, 0).a, 1.0f);
  EXPECT_EQ(s.at(1, 0).a, 0.0f);
  const ImageRgbaF g = apply_transfer(image, TransferCurve{false, 2.2f});
  EXPECT_NEAR(g.at(0, 0).b, std::pow(128.0 / 255.0, 2.2), 1e-6);
  ImageRgba16 deep(1, 1);
  deep.at(0, 0) = {32768, 65535, 1, 65535};
  const ImageRgbaF d = apply_transfer(deep, TransferCurve{false, 2.0f});
  EXPECT_NEAR(d.at(0, 0).r, std::pow(32768.0 / 65535.0, 2.0), 1e-6);
  EXPECT_GT(d.at(0, 0).b, 0.0f);
  EXPECT_FALSE(parse_transfer_curve("--gamma", "-1").ok());
  EXPECT_FALSE(parse_transfer_curve("--gamma", "abc").ok());
  EXPECT_TRUE(parse_transfer_curve("--gamma", "srgb").ok());
}

}  // namespace
}  // namespace urushi
