// The makie decomposition of §4.2 on synthetic items whose truth is known (synthetic_item.h): Eq. 1–4 round
// trips with exact and with estimated colours, one and two colours (the completed basis), the refusals, metal
// outside the cone, the robust mean, linearisation, the texture encoding and determinism across thread
// counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/image/colour.h"
#include "core/makie/basis.h"
#include "core/makie/decompose.h"
#include "core/makie/photo.h"
#include "core/makie/texture.h"
#include "tests/makie/synthetic_item.h"

namespace urushi {
namespace {

using testing::make_item;
using testing::noisy_sample;

// Red, green and white urushi and a gold, linear radiance under the shoot's light (gold lies in their cone).
const glm::vec3 kRed{0.42f, 0.05f, 0.02f}, kGreen{0.04f, 0.22f, 0.03f}, kWhite{0.55f, 0.53f, 0.48f};
const glm::vec3 kGold{0.85f, 0.62f, 0.22f};

struct Errors {
  double p_mean = 0, p_p99 = 0, residual_mean = 0, residual_p99 = 0;
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// |p − p_true| and the largest channel error of the residual against Σ q_l c_l, over all texels.
Errors measure(const testing::SyntheticItem& item, const ImageRgbaF& d) {
  std::vector<double> dp, dr;
  for (std::size_t k = 0; k < item.p.size(); ++k) {
    const RgbaF t = d.data()[k];
    dp.push_back(std::abs(t.a - item.p[k]));
    const glm::vec3 u = item.urushi[k];
    dr.push_back(std::max({std::abs(t.r - u.x), std::abs(t.g - u.y), std::abs(t.b - u.z)}));
  }
  Errors e;
  for (double v : dp) e.p_mean += v / static_cast<double>(dp.size());
  for (double v : dr) e.residual_mean += v / static_cast<double>(dr.size());
  e.p_p99 = percentile(dp, 0.99);
  e.residual_p99 = percentile(dr, 0.99);
  return e;
}

MakieBasis basis_of(const std::vector<glm::vec3>& urushi, glm::vec3 metal) {
  auto basis = make_makie_basis({urushi, metal});
  EXPECT_TRUE(basis.ok()) << basis.error().message;
  return *basis;
}

TEST(Basis, Equation3ChangesTheBasis) {
  const MakieBasis b = basis_of({kRed, kGreen, kWhite}, kGold);
  const glm::vec3 back = b.columns * b.metal_prime;  // A m′ = m
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], kGold[i], 1e-5f);
  EXPECT_TRUE(b.outside_cone.empty());
  EXPECT_TRUE(b.used[0] && b.used[1] && b.used[2]);
  for (int l = 0; l < 3; ++l) EXPECT_GT(b.metal_prime[l], 0.0f);  // the gold is in the cone
}

TEST(Basis, ConditionNumberIsTheSingularValueRatio) {
  EXPECT_NEAR(condition_number(glm::mat3(1.0f)), 1.0f, 1e-6f);
  EXPECT_NEAR(condition_number(glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 2, 0), glm::vec3(0, 0, 4))), 4.0f, 1e-5f);
  // A rotation times diag(1, 3, 9) has the same singular values.
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  const glm::mat3 rotation(glm::vec3(c, s, 0), glm::vec3(-s, c, 0), glm::vec3(0, 0, 1));
  const glm::mat3 diag(glm::vec3(1, 0, 0), glm::vec3(0, 3, 0), glm::vec3(0, 0, 9));
  EXPECT_NEAR(condition_number(rotation * diag), 9.0f, 1e-4f);
  EXPECT_TRUE(std::isinf(condition_number(glm::mat3(glm::vec3(1, 0, 0), glm::vec3(2, 0, 0), glm::vec3(0, 0, 1)))));
}

// Exact colours: Eq. 4 is exact wherever some used component has q = 0, i.e. everywhere except texels where
// all three patches meet; those are far fewer than 1 %.
TEST(Decompose, ThreeColoursRoundTrip) {
  const auto item = make_item(240, 160, {kRed, kGreen, kWhite}, kGold);
  ThreadPool pool(2);
  const Errors e = measure(item, decompose_makie(item.radiance, basis_of({kRed, kGreen, kWhite}, kGold), pool));
  EXPECT_LT(e.p_mean, 1e-4);
  EXPECT_LT(e.p_p99, 1e-5);
  EXPECT_LT(e.residual_mean, 1e-4);
  EXPECT_LT(e.residual_p99, 1e-5);
}

// One colour: only the completing component gives p exactly (the real ratio is p + q/m′ inside the patch), so
// this test fails if the min of Eq. 4 is taken over the real colours only.
TEST(Decompose, OneColourUsesTheCompletedBasis) {
  const auto item = make_item(120, 80, {kRed}, kGold);
  ThreadPool pool(2);
  const MakieBasis basis = basis_of({kRed}, kGold);
  EXPECT_FALSE(basis.used[2]);  // orthogonal to both red and gold: no metal there
  const Errors e = measure(item, decompose_makie(item.radiance, basis, pool));
  EXPECT_LT(e.p_p99, 1e-5);
  EXPECT_LT(e.residual_p99, 1e-5);
}

TEST(Decompose, TwoColoursRoundTripIncludingBoundaries) {
  const auto item = make_item(120, 80, {kRed, kGreen}, kGold);
  ThreadPool pool(2);
  const ImageRgbaF d = decompose_makie(item.radiance, basis_of({kRed, kGreen}, kGold), pool);
  const Errors e = measure(item, d);
  EXPECT_LT(e.p_p99, 1e-5);
  EXPECT_LT(e.residual_p99, 1e-5);
  // The boundary texels, where both q are non-zero, are exact too: c1 × c2 sees neither urushi.
  int boundaries = 0;
  for (std::size_t k = 0; k < item.p.size(); ++k)
    if (item.patches[k] == 2) {
      ++boundaries;
      EXPECT_NEAR(d.data()[k].a, item.p[k], 1e-5f);
    }
  EXPECT_GT(boundaries, 50);
}

// Colours estimated by the robust mean from noisy 48×48 sample photos (3 % noise per channel), then a photo
// with 1 % noise. p's error comes mostly from the photo's own noise, amplified by A⁻¹ and by the min over
// three noisy ratios (which biases p down by about a noise sigma); the bounds leave ~50 % headroom over the
// measure.
TEST(Decompose, EstimatedColoursFromNoisySamples) {
  const std::vector<glm::vec3> truth{kRed, kGreen, kWhite};
  std::vector<glm::vec3> estimated;
  for (unsigned l = 0; l < 3; ++l) {
    auto c = robust_mean(noisy_sample(truth[l], 48, 0.03f, 10 + l), std::nullopt, "sample");
    ASSERT_TRUE(c.ok()) << c.error().message;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR((*c)[i], truth[l][i], 0.005f * truth[l][i] + 1e-4f);
    estimated.push_back(*c);
  }
  auto metal = robust_mean(noisy_sample(kGold, 48, 0.03f, 20), std::nullopt, "metal sample");
  ASSERT_TRUE(metal.ok());
  auto item = make_item(240, 160, truth, kGold);
  item.radiance = [&] {
    std::mt19937 rng(5);
    std::normal_distribution<float> gauss(0.0f, 0.01f);
    ImageRgbaF noisy = item.radiance;
    for (RgbaF& p : noisy.pixels()) p = {p.r * (1 + gauss(rng)), p.g * (1 + gauss(rng)), p.b * (1 + gauss(rng)), 1};
    return noisy;
  }();
  ThreadPool pool(2);
  const Errors e = measure(item, decompose_makie(item.radiance, basis_of(estimated, *metal), pool));
  // Measured: p mean 0.008, p99 0.041; residual mean 0.009, p99 0.039 (linear units; colours are 0.2–0.85).
  EXPECT_LT(e.p_mean, 0.015);
  EXPECT_LT(e.p_p99, 0.06);
  EXPECT_LT(e.residual_mean, 0.015);
  EXPECT_LT(e.residual_p99, 0.06);
}

TEST(Basis, RefusesColoursTooAlike) {
  // Two reds 1° apart in direction: cot(0.5°) ≈ 115.
  const glm::vec3 red2 = glm::vec3(0.42f, 0.05f + 0.0075f, 0.02f);
  auto basis = make_makie_basis({{kRed, kGreen, red2}, kGold}, kMaxMakieCondition, "colours");
  ASSERT_FALSE(basis.ok());
  const std::string& m = basis.error().message;
  EXPECT_NE(m.find("condition number"), std::string::npos) << m;
  EXPECT_NE(m.find("urushi 1"), std::string::npos) << m;
  EXPECT_NE(m.find("urushi 3"), std::string::npos) << m;
  EXPECT_EQ(m.find("urushi 2"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  // A looser limit lets it through.
  EXPECT_TRUE(make_makie_basis({{kRed, kGreen, red2}, kGold}, 1000.0f).ok());
  // One colour: the metal itself must differ from it.
  EXPECT_FALSE(make_makie_basis({{kGold * 0.5f}, kGold}).ok());
}

TEST(Basis, RefusesBadColours) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(make_makie_basis({{glm::vec3(-0.1f, 0.2f, 0.2f)}, kGold}).ok());
  EXPECT_FALSE(make_makie_basis({{glm::vec3(nan, 0.2f, 0.2f)}, kGold}).ok());
  EXPECT_FALSE(make_makie_basis({{glm::vec3(0.0f)}, kGold}).ok());
  EXPECT_FALSE(make_makie_basis({{kRed}, glm::vec3(0.0f)}).ok());
  EXPECT_FALSE(make_makie_basis({{}, kGold}).ok());
  EXPECT_FALSE(make_makie_basis({{kRed, kGreen, kWhite, kRed}, kGold}).ok());
}

// Red, green and blue urushi with a gold whose blue is below what red and green carry: m′_blue < 0. Eq. 4
// then uses the red and green ratios only, and p stays exact inside the blue patch too.
TEST(Decompose, MetalOutsideTheCone) {
  const glm::vec3 blue{0.04f, 0.06f, 0.30f};
  const glm::vec3 pale_gold{0.80f, 0.70f, 0.02f};
  const MakieBasis basis = basis_of({kRed, kGreen, blue}, pale_gold);
  ASSERT_EQ(basis.outside_cone, std::vector<int>{2});
  EXPECT_FALSE(basis.used[2]);
  const auto item = make_item(180, 120, {kRed, kGreen, blue}, pale_gold);
  ThreadPool pool(2);
  const ImageRgbaF d = decompose_makie(item.radiance, basis, pool);
  std::vector<double> inside;
  for (std::size_t k = 0; k < item.p.size(); ++k)
    if (item.patches[k] == 1) inside.push_back(std::abs(d.data()[k].a - item.p[k]));
  EXPECT_LT(percentile(inside, 0.99), 1e-4);
  // Without the exclusion, the blue patch's ratio T′_3/m′_3 = p + q_3/m′_3 < p would pull p to zero there.
  MakieBasis naive = basis;
  naive.used[2] = true;
  naive.inverse_metal_prime[2] = 1.0f / basis.metal_prime[2];
  const ImageRgbaF wrong = decompose_makie(item.radiance, naive, pool);
  std::vector<double> wrong_inside;
  for (std::size_t k = 0; k < item.p.size(); ++k)
    if (item.patches[k] == 1) wrong_inside.push_back(std::abs(wrong.data()[k].a - item.p[k]));
  EXPECT_GT(percentile(wrong_inside, 0.99), 0.1);
}

TEST(Decompose, ClampsPAndResidual) {
  const MakieBasis basis = basis_of({kRed, kGreen, kWhite}, kGold);
  ImageRgbaF photo(3, 1);
  photo.at(0, 0) = {2 * kGold.x, 2 * kGold.y, 2 * kGold.z, 1};  // brighter than pure metal
  photo.at(1, 0) = {0, 0, 0, 1};
  photo.at(2, 0) = {0.5f * kGold.x, 0.5f * kGold.y, 0.01f, 1};  // a blue deficit no urushi explains
  ThreadPool pool(1);
  const ImageRgbaF d = decompose_makie(photo, basis, pool);
  EXPECT_EQ(d.at(0, 0).a, 1.0f);
  EXPECT_EQ(d.at(1, 0).a, 0.0f);
  for (int x = 0; x < 3; ++x) {
    EXPECT_GE(d.at(x, 0).a, 0.0f);
    EXPECT_LE(d.at(x, 0).a, 1.0f);
    EXPECT_GE(d.at(x, 0).r, 0.0f);
    EXPECT_GE(d.at(x, 0).g, 0.0f);
    EXPECT_GE(d.at(x, 0).b, 0.0f);
  }
}

TEST(Decompose, SameBitsAtOneAndTwoThreads) {
  const auto item = make_item(333, 217, {kRed, kGreen, kWhite}, kGold);  // bands that do not divide evenly
  const MakieBasis basis = basis_of({kRed, kGreen, kWhite}, kGold);
  ThreadPool one(1), two(2);
  const ImageRgbaF a = decompose_makie(item.radiance, basis, one), b = decompose_makie(item.radiance, basis, two);
  EXPECT_TRUE(a == b);
  ImageRgbaF in_place = item.radiance;
  decompose_makie(in_place, basis, in_place, two);
  EXPECT_TRUE(in_place == a);
  EXPECT_TRUE(makie_texture(a, glm::vec3(1.3f), one) == makie_texture(b, glm::vec3(1.3f), two));
  EXPECT_TRUE(makie_texture_linear(a, glm::vec3(0.7f), one) == makie_texture_linear(b, glm::vec3(0.7f), two));
}

TEST(RobustMean, ResistsOutliersAndFlaggedPixels) {
  ImageRgbaF sample = noisy_sample(kRed, 40, 0.02f, 3);
  std::mt19937 rng(9);
  int k = 0;
  for (RgbaF& p : sample.pixels()) {
    ++k;
    if (k % 5 == 0)
      p = {5.0f, 5.0f, 5.0f, 1.0f};  // 20 % glints
    else if (k % 7 == 0)
      p = {9.0f, 0.0f, 9.0f, 0.0f};  // flagged by the merge: ignored whatever they hold
  }
  auto mean = robust_mean(sample, std::nullopt, "sample.png");
  ASSERT_TRUE(mean.ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((*mean)[i], kRed[i], 0.02f * kRed[i]) << i;
  // A plain mean of the unflagged pixels is far off: the test above measures something.
  double plain = 0;
  int n = 0;
  for (const RgbaF& p : sample.pixels())
    if (p.a > 0) plain += p.r, ++n;
  EXPECT_GT(plain / n, 2 * kRed.x);
}

TEST(RobustMean, RectangleMustLieInsideAndHoldEnoughPixels) {
  ImageRgbaF image(20, 10, RgbaF{0.1f, 0.2f, 0.3f, 1.0f});
  auto inside = robust_mean(image, PixelRect{15, 5, 5, 5}, "r");
  ASSERT_TRUE(inside.ok());
  EXPECT_FLOAT_EQ(inside->y, 0.2f);
  auto outside = robust_mean(image, PixelRect{16, 5, 5, 5}, "--urushi-rect");
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("--urushi-rect"), std::string::npos);
  EXPECT_NE(outside.error().message.find("20x10"), std::string::npos);
  EXPECT_FALSE(robust_mean(image, PixelRect{-1, 0, 5, 5}, "r").ok());
  EXPECT_FALSE(robust_mean(image, PixelRect{0, 0, 0, 5}, "r").ok());
  for (RgbaF& p : image.pixels()) p.a = 0;
  auto flagged = robust_mean(image, std::nullopt, "all flagged");
  ASSERT_FALSE(flagged.ok());
  EXPECT_NE(flagged.error().message.find("usable"), std::string::npos);
}

TEST(Photo, LinearisesAndFlagsClippedCodes) {
  ImageRgba16 codes(4, 1);
  codes.at(0, 0) = {0, 32768, 65534, 65535};
  codes.at(1, 0) = {65535, 0, 0, 65535};   // clipped red
  codes.at(2, 0) = {1000, 1000, 1000, 0};  // transparent
  codes.at(3, 0) = {257 * 128, 257 * 128, 257 * 128, 65535};
  const ImageRgbaF srgb = linearise(codes, {});
  EXPECT_EQ(srgb.at(0, 0).a, 1.0f);
  EXPECT_EQ(srgb.at(1, 0).a, 0.0f);
  EXPECT_EQ(srgb.at(2, 0).a, 0.0f);
  EXPECT_NEAR(srgb.at(3, 0).r, srgb8_to_linear(128), 1e-7f);
  EXPECT_NEAR(srgb.at(0, 0).g, srgb_to_linear(32768 / 65535.0f), 1e-7f);
  const ImageRgbaF gamma = linearise(codes, {.srgb = false, .gamma = 2.2f});
  EXPECT_NEAR(gamma.at(0, 0).g, std::pow(32768 / 65535.0, 2.2), 1e-6);
}

TEST(Texture, EncodesResidualAsSrgbAndPAsLinearAlpha) {
  ImageRgbaF d(2, 1);
  d.at(0, 0) = {0.2f, 0.05f, 0.5f, 0.4f};
  d.at(1, 0) = {0.0f, 1.0f, 0.25f, 1.0f};
  ThreadPool pool(1);
  const ImageRgba8 t = makie_texture(d, glm::vec3(1.0f, 1.0f, 2.0f), pool);
  EXPECT_EQ(t.at(0, 0), (Rgba8{linear_to_srgb8(0.2f), linear_to_srgb8(0.05f), 255, 102}));
  EXPECT_EQ(t.at(1, 0), (Rgba8{0, 255, linear_to_srgb8(0.5f), 255}));
}

TEST(Texture, PreviewShowsThreeLabelledPanels) {
  const auto item = make_item(90, 60, {kRed, kGreen, kWhite}, kGold);
  ThreadPool pool(1);
  const MakieBasis basis = basis_of({kRed, kGreen, kWhite}, kGold);
  const ImageRgbaF d = decompose_makie(item.radiance, basis, pool);
  const ImageRgba8 preview = makie_preview(item.radiance, d, basis, glm::vec3(1.0f), 480);
  EXPECT_GE(preview.width(), 3 * 90);
  EXPECT_GT(preview.height(), 60);
  // The alpha panel is grey and its brightest texel is the gilded disc (p = 1 → 255).
  int white = 0;
  for (const Rgba8& p : preview.pixels()) white += p.r == 255 && p.g == 255 && p.b == 255;
  EXPECT_GT(white, 50);
}

}  // namespace
}  // namespace urushi
