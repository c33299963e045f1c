#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/image/png.h"
#include "tools/synth/camera.h"
#include "tools/synth/makie_fixtures.h"
#include "tools/synth/makie_item.h"
#include "tools/synth/random.h"

namespace urushi::synth {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ImageRgbaF uniform(int size, float value) {
  return ImageRgbaF(size, size, {value, value, value, 1.0f});
}

TEST(Random, NormalDeviatesPassChiSquare) {
  // 20 equiprobable bins of the standard normal; chi^2 with 19 degrees of freedom stays below 43.8 with
  // probability 0.999.
  constexpr int kBins = 20, kSamples = 100000;
  std::vector<double> edges;
  for (int k = 1; k < kBins; ++k) {
    double lo = -10, hi = 10;  // invert the normal CDF by bisection
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < double(k) / kBins ? lo : hi) = mid;
    }
    edges.push_back(lo);
  }
  std::vector<int> counts(kBins, 0);
  for (int i = 0; i < kSamples; ++i) {
    const double z = standard_normal(random_key(7, 0, static_cast<std::uint64_t>(i)));
    counts[std::upper_bound(edges.begin(), edges.end(), z) - edges.begin()]++;
  }
  double chi2 = 0;
  const double expected = double(kSamples) / kBins;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 43.8);
  EXPECT_NE(random_key(1, 0, 5), random_key(1, 1, 5));
  EXPECT_NE(random_key(1, 0, 5), random_key(2, 0, 5));
}

TEST(Camera, ResponseIsInvertibleMonotoneAndDiffersPerChannel) {
  const CameraModel camera;
  for (int c = 0; c < 3; ++c) {
    double previous = -1;
    for (int i = 0; i <= 1000; ++i) {
      const double x = i / 1000.0;
      const double v = camera.response[c].signal(x);
      EXPECT_GT(v, previous);
      EXPECT_NEAR(camera.response[c].exposure(v), x, 1e-9);
      previous = v;
    }
    EXPECT_NEAR(camera.response[c].signal(1.0), 1.0, 1e-12);
    // The toe is C1: the slope just below and above the joint agree.
    const ChannelResponse& r = camera.response[c];
    const double h = 1e-7, below = (r.signal(r.toe) - r.signal(r.toe - h)) / h,
                 above = (r.signal(r.toe + h) - r.signal(r.toe)) / h;
    EXPECT_NEAR(below / above, 1.0, 1e-3);
  }
  // Not one curve for all channels, and not sRGB.
  EXPECT_GT(std::abs(camera.response[0].signal(0.2) - camera.response[1].signal(0.2)), 0.01);
  EXPECT_GT(std::abs(camera.response[1].signal(0.2) - camera.response[2].signal(0.2)), 0.01);
}

TEST(Camera, TrueLogResponseGivesTheExpectedCodes) {
  const CameraModel camera;
  const auto g = camera.true_log_response();
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(g[c].size(), 256u);
    for (int z = 1; z < 255; ++z) {
      EXPECT_GT(g[c][z], g[c][z - 1]);
      EXPECT_NEAR(camera.expected_code(c, std::exp(g[c][z])), z, 1e-6);
    }
    EXPECT_NEAR(camera.expected_code(c, std::exp(g[c][0])), 0.5, 1e-6);
    EXPECT_NEAR(camera.expected_code(c, std::exp(g[c][255])), 254.5, 1e-6);
  }
  const std::string text = format_response_file(g);
  EXPECT_EQ(text.rfind("urushi-response 1\nlevels 256\n#", 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3 + 256);
}

// Shot noise: the variance in electrons equals the mean (plus read noise squared), at every level.
TEST(Camera, NoiseVarianceIsProportionalToSignal) {
  const CameraModel camera;
  for (double x : {0.05, 0.2, 0.6}) {
    // Sensor exposure x * H_sat on the green channel with a 1 s exposure.
    const ImageRgbaF scene = uniform(128, static_cast<float>(x * camera.saturation_exposure[1]));
    const ImageRgba16 shot = shoot16(camera, scene, 1.0, 3, 0, 2);
    double sum = 0, sum2 = 0;
    for (const Rgba16& p : shot.pixels()) {
      const double e = camera.response[1].exposure(p.g / 65535.0) * camera.full_well;
      sum += e;
      sum2 += e * e;
    }
    const double n = static_cast<double>(shot.size()), mean = sum / n, variance = sum2 / n - mean * mean;
    const double expected = x * camera.full_well + camera.read_noise * camera.read_noise;
    EXPECT_NEAR(mean / (x * camera.full_well), 1.0, 0.005) << x;
    EXPECT_NEAR(variance / expected, 1.0, 0.06) << x;  // relative standard error ~1.1 % with 16384 pixels
  }
}

TEST(Camera, ClipsQuantisesAndIsDeterministicAtAnyThreadCount) {
  const CameraModel camera;
  const ImageRgba8 white = shoot8(camera, uniform(16, 1e6f), 1.0, 1, 0);
  for (const Rgba8& p : white.pixels()) EXPECT_EQ(p, (Rgba8{255, 255, 255, 255}));
  const ImageRgba8 black = shoot8(camera, uniform(16, 0.0f), 1.0, 1, 0);
  // Zero light leaves only read noise, clipped at zero: no code above what 5 sigma of it would give.
  for (const Rgba8& p : black.pixels()) {
    const std::uint8_t codes[3] = {p.r, p.g, p.b};
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(
          codes[c],
          camera.expected_code(c, 5 * camera.read_noise / camera.full_well * camera.saturation_exposure[c]) + 0.5);
  }

  const MakieItem item = draw_makie_item(MakieDesign{}, 64, 48, 1);
  const ImageRgba8 one = shoot8(camera, item.radiance, 0.03, 5, 2, 1);
  EXPECT_EQ(one, shoot8(camera, item.radiance, 0.03, 5, 2, 2));
  EXPECT_EQ(one, shoot8(camera, item.radiance, 0.03, 5, 2, 7));
  EXPECT_NE(one, shoot8(camera, item.radiance, 0.03, 5, 3, 1));  // another shot, other noise
}

TEST(MakieItem, FractionsSumToOneAndRadianceIsEquationOne) {
  const MakieDesign design;
  const MakieItem item = draw_makie_item(design, 320, 240, 2);
  int boundary = 0, bokashi = 0, solid = 0, sprinkled = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const float p = item.p.at(x, y).r;
      const RgbaF q = item.q.at(x, y);
      ASSERT_NEAR(p + q.r + q.g + q.b, 1.0f, 1e-5f);
      ASSERT_GE(p, 0.0f);
      ASSERT_LE(p, 1.0f);
      const float qs[3] = {q.r, q.g, q.b};
      boundary += (qs[0] > 0.05f) + (qs[1] > 0.05f) + (qs[2] > 0.05f) >= 2;
      bokashi += p > 0.1f && p < 0.8f;
      solid += p == 1.0f;
      sprinkled += x < 100 && y < 50 && p > 0.2f;
      const RgbaF t = item.radiance.at(x, y);
      const float ts[3] = {t.r, t.g, t.b};
      for (int c = 0; c < 3; ++c) {
        double nominal = p * design.metal.colour[c];
        for (int l = 0; l < 3; ++l) nominal += qs[l] * design.urushi[l].colour[c];
        ASSERT_NEAR(ts[c] / nominal, 1.0, design.variation * 1.001 + 1e-6);
      }
    }
  EXPECT_GT(boundary, 500);   // patch edges and gold edges
  EXPECT_GT(bokashi, 3000);   // the mist band's gradient
  EXPECT_GT(solid, 768);      // the discs: over 1 % of the item
  EXPECT_GT(sprinkled, 200);  // particles in the upper left
  EXPECT_EQ(item.p, draw_makie_item(design, 320, 240, 1).p);
  EXPECT_EQ(item.radiance, draw_makie_item(design, 320, 240, 1).radiance);
}

// The brightest 1 % of the item is the solid gold, and the darkest texels are bare black lacquer.
TEST(MakieItem, BrightestPercentIsSolidGoldAndDarkestIsBlack) {
  const MakieItem item = draw_makie_item(MakieDesign{}, 320, 240, 2);
  std::vector<std::pair<float, std::size_t>> order;
  for (std::size_t i = 0; i < item.radiance.size(); ++i) order.push_back({item.radiance.pixels()[i].g, i});
  std::sort(order.begin(), order.end());
  const std::size_t percent = order.size() / 100;
  for (std::size_t k = 0; k < percent; ++k) {
    EXPECT_GT(item.p.pixels()[order[order.size() - 1 - k].second].r, 0.99f);
    EXPECT_GT(item.q.pixels()[order[k].second].r, 0.99f);
  }
  EXPECT_GT(order.back().first / order.front().first, 1000.0f);  // over ten stops of dynamic range
}

// Eq. 4 needs the metal inside the convex hull of the urushi colours: A^-1 m > 0 (Cramer's rule).
TEST(MakieItem, MetalIsInsideTheUrushiHull) {
  const MakieDesign d;
  auto det = [](const Rgb& a, const Rgb& b, const Rgb& c) {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1]) + c[0] * (a[1] * b[2] - a[2] * b[1]);
  };
  const Rgb &c1 = d.urushi[0].colour, &c2 = d.urushi[1].colour, &c3 = d.urushi[2].colour, &m = d.metal.colour;
  const double a = det(c1, c2, c3);
  EXPECT_GT(det(m, c2, c3) / a, 0.0);
  EXPECT_GT(det(c1, m, c3) / a, 0.0);
  EXPECT_GT(det(c1, c2, m) / a, 0.0);
}

TEST(Fixtures, SmallFolderIsCompleteAndReproducible) {
  MakieFixtureOptions options;
  options.width = 64;
  options.height = 48;
  options.shots = 3;
  options.sample_size = 12;
  const fs::path a = fs::path(URUSHI_TEST_OUTPUT) / "synth" / "a", b = fs::path(URUSHI_TEST_OUTPUT) / "synth" / "b";
  fs::remove_all(a);
  fs::remove_all(b);
  ASSERT_TRUE(write_makie_fixtures(a, options));
  options.threads = 1;
  ASSERT_TRUE(write_makie_fixtures(b, options));
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(slurp(entry.path()), slurp(b / fs::relative(entry.path(), a))) << entry.path();
  }
  EXPECT_EQ(files, 3 + 1 + 4 * (3 + 1) + 5);

  const auto sidecar = nlohmann::json::parse(slurp(a / "bracket.json"));
  EXPECT_EQ(sidecar["format"], "urushi-bracket 1");
  ASSERT_EQ(sidecar["shots"].size(), 3u);
  EXPECT_EQ(sidecar["shots"][1]["exposure_s"].get<double>(), 2 * sidecar["shots"][0]["exposure_s"].get<double>());
  const auto shot = read_png(a / sidecar["shots"][2]["file"].get<std::string>());
  ASSERT_TRUE(shot);
  EXPECT_EQ(shot->width(), 64);
}

// The committed fixtures are exactly what the README's command writes.
TEST(Fixtures, CommittedFixturesMatchTheGenerator) {
  const fs::path committed = fs::path(URUSHI_FIXTURES) / "makie";
  if (!fs::exists(committed / "truth.json")) GTEST_SKIP() << "no committed fixtures";
  const fs::path fresh = fs::path(URUSHI_TEST_OUTPUT) / "synth" / "committed";
  fs::remove_all(fresh);
  ASSERT_TRUE(write_makie_fixtures(fresh, MakieFixtureOptions{}));
  for (const auto& entry : fs::recursive_directory_iterator(fresh)) {
    if (!entry.is_regular_file()) continue;
    EXPECT_EQ(slurp(entry.path()), slurp(committed / fs::relative(entry.path(), fresh))) << entry.path();
  }
}

}  // namespace
}  // namespace urushi::synth
