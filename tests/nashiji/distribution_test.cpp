// The nashiji coat and its flakes (core/nashiji/coat.h, distribution.h). Each distribution is checked by a χ²
// goodness-of-fit test with a fixed seed against probabilities computed here from the closed-form CDFs (erf,
// erfc, the Poisson pmf), not from the generator's quantile code; each test also shows that a wrong
// hypothesis fails — a σ, mean or grey 20 % off (5 % for the Poisson(300) counts), a 10 % ripple for the
// azimuth, a Rayleigh tilt of the same RMS — so the test has the power to catch a wrong distribution. A test
// passes at p > 0.001 and a wrong hypothesis must give p < 1e-6. The flakes of any rectangle are the flakes
// of a larger one that fall inside it (the smooth zoom of §5); seeds reproduce and differ; every flake lies
// inside its layer; bad settings give one line naming the layer and the setting.
#include "core/nashiji/distribution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "core/image/image_io.h"

namespace urushi {
namespace {

constexpr double kPass = 1e-3;      // the right hypothesis must do better than this
constexpr double kRejected = 1e-6;  // the wrong one must do worse

// The regularised upper incomplete gamma Q(s, x) (series below s + 1, Lentz's continued fraction above, as
// Numerical Recipes §6.2 derives them): the χ² survival function is Q(dof/2, χ²/2).
double upper_gamma_q(double s, double x) {
  if (x <= 0) return 1.0;
  const double log_prefactor = s * std::log(x) - x - std::lgamma(s);
  if (x < s + 1) {
    double term = 1.0 / s, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-17 * std::abs(sum); ++n) {
      term *= x / (s + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1 - s, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - s);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(log_prefactor) * h;
}

struct ChiSquare {
  double chi2 = 0;
  int dof = 0;
  double p = 0;
  std::string text() const {
    char s[96];
    std::snprintf(s, sizeof s, "χ² = %.2f, %d degrees of freedom, p = %.3g", chi2, dof, p);
    return s;
  }
};

// χ² of observed bin counts against bin probabilities (summing to 1 over the bins given). Neighbouring bins
// are pooled until each expects at least 5, the usual condition for the χ² approximation (a wrong hypothesis
// can expect almost nothing where the flakes are).
ChiSquare chi_square(const std::vector<double>& observed, const std::vector<double>& probability) {
  double total = 0;
  for (double o : observed) total += o;
  std::vector<double> pooled_observed, pooled_expected;
  double o = 0, e = 0;
  for (std::size_t b = 0; b < observed.size(); ++b) {
    o += observed[b];
    e += probability[b] * total;
    if (e >= 5) {
      pooled_observed.push_back(o);
      pooled_expected.push_back(e);
      o = e = 0;
    }
  }
  if (e > 0 || o > 0) {
    if (pooled_expected.empty()) {
      pooled_observed.push_back(0);
      pooled_expected.push_back(0);
    }
    pooled_observed.back() += o;
    pooled_expected.back() += e;
  }
  ChiSquare result;
  for (std::size_t b = 0; b < pooled_observed.size(); ++b) {
    const double d = pooled_observed[b] - pooled_expected[b];
    result.chi2 += d * d / pooled_expected[b];
  }
  result.dof = static_cast<int>(pooled_observed.size()) - 1;
  result.p = upper_gamma_q(result.dof / 2.0, result.chi2 / 2.0);
  return result;
}

// Bins [edge[b], edge[b+1]) of `values`, with probabilities from a CDF (normalised over the outer edges).
struct Binned {
  std::vector<double> observed, probability;
};
Binned bin(const std::vector<double>& values, const std::vector<double>& edges,
           const std::function<double(double)>& cdf) {
  Binned binned;
  const std::size_t bins = edges.size() - 1;
  binned.observed.assign(bins, 0);
  for (double v : values) {
    const auto it = std::upper_bound(edges.begin(), edges.end(), v);
    EXPECT_TRUE(it != edges.begin() && it != edges.end()) << "value " << v << " outside the bins";
    if (it != edges.begin() && it != edges.end())
      binned.observed[static_cast<std::size_t>(it - edges.begin()) - 1] += 1;
  }
  const double span = cdf(edges.back()) - cdf(edges.front());
  for (std::size_t b = 0; b < bins; ++b) binned.probability.push_back((cdf(edges[b + 1]) - cdf(edges[b])) / span);
  return binned;
}

ChiSquare test_against(const std::vector<double>& values, const std::vector<double>& edges,
                       const std::function<double(double)>& cdf) {
  const Binned binned = bin(values, edges, cdf);
  return chi_square(binned.observed, binned.probability);
}

std::vector<double> linear_edges(double lo, double hi, int bins) {
  std::vector<double> edges;
  for (int b = 0; b <= bins; ++b) edges.push_back(lo + (hi - lo) * b / bins);
  return edges;
}

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

// One thick layer, so that no flake needs fitting and the distributions are seen as drawn.
NashijiCoat test_coat(double density_per_m2, double thickness_m = 5e-3) {
  NashijiCoat coat;
  coat.layers.resize(1);
  coat.layers[0].thickness_m = thickness_m;
  coat.layers[0].density_per_m2 = density_per_m2;
  coat.seed = 20021;
  return coat;
}

FlakeDistribution make(const NashijiCoat& coat, double area_m2 = 1e-2) {
  Result<FlakeDistribution> made = FlakeDistribution::create(coat, area_m2);
  if (!made) {
    ADD_FAILURE() << made.error().message;
    std::abort();
  }
  return std::move(made).value();
}

// 20 000 flakes: 10 per mm² over 40 × 50 mm.
std::vector<Flake> sample(const NashijiCoat& coat) {
  return make(coat).flakes_in(0, 0, 0, 0.04, 0.05);
}

glm::dvec3 flake_normal(const Flake& f) {
  return glm::dvec3(f.orientation * glm::vec3(0, 0, 1));
}
double tilt_of(const Flake& f) {
  const glm::dvec3 n = flake_normal(f);
  return std::atan2(std::hypot(n.x, n.y), n.z);
}
// The tilted bounding box's half-height, from the stored flake (coat.h's fitting rule).
double half_height_of(const Flake& f) {
  const glm::dmat3 r = glm::mat3_cast(glm::dquat(f.orientation));
  return std::abs(r[0][2]) * f.half_axes.x + std::abs(r[1][2]) * f.half_axes.y + std::abs(r[2][2]) * f.half_axes.z;
}

bool same_flake(const Flake& a, const Flake& b) {
  return a.centre == b.centre && a.orientation == b.orientation && a.half_axes == b.half_axes && a.alloy == b.alloy &&
         a.layer == b.layer;
}

TEST(NormalQuantile, InvertsTheNormalCdfToDoublePrecision) {
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
  for (double u : {1e-300, 1e-100, 1e-12, 1e-6, 0.001, 0.02425, 0.1, 0.3, 0.5 + 1e-12, 0.7, 0.97575, 0.999}) {
    const double x = standard_normal_quantile(u);
    EXPECT_NEAR(normal_cdf(x) / u, 1.0, 1e-13) << "u = " << u;
    if (u >= 1e-6) {  // 1 − u is exact enough in double only there
      EXPECT_NEAR(standard_normal_quantile(1 - u), -x, 1e-9 * std::max(1.0, std::abs(x))) << "symmetry at u = " << u;
    }
  }
}

TEST(FlakeDistribution, TiltIsHalfNormal) {
  NashijiCoat coat = test_coat(1e7);
  const double sigma = coat.layers[0].tilt.sigma_rad;
  const std::vector<Flake> flakes = sample(coat);
  ASSERT_GT(flakes.size(), 19000u);
  std::vector<double> tilts;
  for (const Flake& f : flakes) tilts.push_back(tilt_of(f));
  auto edges = linear_edges(0, 3 * sigma, 15);
  edges.push_back(std::numbers::pi / 2);
  auto half_normal = [](double s) { return [s](double t) { return std::erf(t / (s * std::numbers::sqrt2)); }; };
  const ChiSquare right = test_against(tilts, edges, half_normal(sigma));
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = test_against(tilts, edges, half_normal(1.2 * sigma));
  EXPECT_LT(wrong.p, kRejected) << "σ 20 % too large must fail: " << wrong.text();
  // A Rayleigh-type model (the normal Gaussian in slope space) of the same RMS angle is another law, and
  // fails.
  const ChiSquare rayleigh = test_against(tilts, edges, [sigma](double t) {
    const double s = std::tan(t) / (sigma / std::numbers::sqrt2);
    return 1 - std::exp(-s * s / 2);
  });
  EXPECT_LT(rayleigh.p, kRejected) << "a Rayleigh tilt must fail: " << rayleigh.text();
  std::printf("tilt, half-normal σ = %.3f rad: %s; σ × 1.2: %s\n", sigma, right.text().c_str(), wrong.text().c_str());
}

TEST(FlakeDistribution, TiltTruncatesAtNinetyDegrees) {
  NashijiCoat coat = test_coat(1e7, 0.5);  // a layer far thicker than the flakes, so none is laid flatter
  coat.layers[0].tilt.sigma_rad = 1.2;
  const double sigma = 1.2;
  std::vector<double> tilts;
  for (const Flake& f : sample(coat)) tilts.push_back(tilt_of(f));
  const auto edges = linear_edges(0, std::numbers::pi / 2 + 1e-6, 20);
  const ChiSquare right =
      test_against(tilts, edges, [sigma](double t) { return std::erf(t / (sigma * std::numbers::sqrt2)); });
  EXPECT_GT(right.p, kPass) << right.text();
}

TEST(FlakeDistribution, SizesAreLogNormal) {
  NashijiCoat coat = test_coat(1e7);
  const FlakeSize size = coat.layers[0].size;
  const std::vector<Flake> flakes = sample(coat);
  std::vector<double> log_a;
  for (const Flake& f : flakes) {
    log_a.push_back(std::log(f.half_axes.x));
    EXPECT_NEAR(f.half_axes.y / f.half_axes.x, size.aspect, 1e-6);
    EXPECT_NEAR(f.half_axes.z / f.half_axes.x, size.thickness_ratio, 1e-6);
  }
  const double mu = std::log(size.median_half_width_m);
  auto edges = linear_edges(mu - 3 * size.sigma_ln, mu + 3 * size.sigma_ln, 18);
  edges.insert(edges.begin(), mu - 10 * size.sigma_ln);
  edges.push_back(mu + 10 * size.sigma_ln);
  auto log_normal = [mu](double s) { return [mu, s](double x) { return normal_cdf((x - mu) / s); }; };
  const ChiSquare right = test_against(log_a, edges, log_normal(size.sigma_ln));
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = test_against(log_a, edges, log_normal(0.8 * size.sigma_ln));
  EXPECT_LT(wrong.p, kRejected) << "σ 20 % too small must fail: " << wrong.text();
  std::printf("ln a, σ = %.2f: %s; σ × 0.8: %s\n", size.sigma_ln, right.text().c_str(), wrong.text().c_str());
}

// The depth fraction f of each flake within the height range where it fits (coat.h).
std::vector<double> depth_fractions(const std::vector<Flake>& flakes, double bottom, double thickness) {
  std::vector<double> f;
  for (const Flake& flake : flakes) {
    const double h = half_height_of(flake);
    f.push_back(std::clamp((flake.centre.z - bottom - h) / (thickness - 2 * h), 0.0, 1.0 - 1e-12));
  }
  return f;
}

auto truncated_normal_cdf(double mean, double spread) {
  return [mean, spread](double f) { return normal_cdf((f - mean) / spread); };
}

TEST(FlakeDistribution, DepthIsUniformWithinTheLayer) {
  NashijiCoat coat = test_coat(1e7);
  const std::vector<double> f = depth_fractions(sample(coat), 0, coat.layers[0].thickness_m);
  const auto edges = linear_edges(0, 1, 20);
  const ChiSquare right = test_against(f, edges, [](double x) { return x; });
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = test_against(f, edges, truncated_normal_cdf(0.5, 0.5));
  EXPECT_LT(wrong.p, kRejected) << "a broad normal (edges at 61 % of the centre) is not uniform: " << wrong.text();
  std::printf("depth, uniform: %s\n", right.text().c_str());
}

TEST(FlakeDistribution, DepthIsTruncatedNormalWithinTheLayer) {
  NashijiCoat coat = test_coat(1e7);
  coat.layers.insert(coat.layers.begin(), coat.layers[0]);           // the layer under test lies on another
  coat.layers[1].depth = {DepthModel::kTruncatedNormal, 0.15, 0.2};  // settling flakes, cut off at the bottom
  const std::vector<Flake> flakes = make(coat).flakes_in(1, 0, 0, 0.04, 0.05);
  for (const Flake& flake : flakes) ASSERT_EQ(flake.layer, 1);
  const std::vector<double> f = depth_fractions(flakes, coat.layers[0].thickness_m, coat.layers[1].thickness_m);
  auto edges = linear_edges(0, 0.75, 15);
  edges.push_back(1.0);
  const ChiSquare right = test_against(f, edges, truncated_normal_cdf(0.15, 0.2));
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = test_against(f, edges, truncated_normal_cdf(0.15, 0.24));
  EXPECT_LT(wrong.p, kRejected) << "spread 20 % too large must fail: " << wrong.text();
  std::printf("depth, normal 0.15 ± 0.2 truncated to [0, 1]: %s; spread × 1.2: %s\n", right.text().c_str(),
              wrong.text().c_str());
}

TEST(FlakeDistribution, AzimuthAndSpinAreUniform) {
  const std::vector<Flake> flakes = sample(test_coat(1e7));
  std::vector<double> azimuths, spins;
  for (const Flake& f : flakes) {
    const glm::dvec3 n = flake_normal(f);
    const double azimuth = std::atan2(n.y, n.x) + (n.y < 0 ? 2 * std::numbers::pi : 0);
    azimuths.push_back(azimuth);
    // The platelet's long axis, turned back by the measured tilt, gives the in-plane rotation ψ.
    const glm::dvec3 axis = glm::dquat(f.orientation) * glm::dvec3(1, 0, 0);
    const glm::dquat untilt = glm::angleAxis(-tilt_of(f), glm::dvec3(-std::sin(azimuth), std::cos(azimuth), 0.0));
    const glm::dvec3 flat = untilt * axis;
    spins.push_back(std::atan2(flat.y, flat.x) + (flat.y < 0 ? 2 * std::numbers::pi : 0));
  }
  const ChiSquare azimuth =
      test_against(azimuths, linear_edges(0, 2 * std::numbers::pi, 24), [](double x) { return x; });
  EXPECT_GT(azimuth.p, kPass) << azimuth.text();
  const ChiSquare wrong = test_against(azimuths, linear_edges(0, 2 * std::numbers::pi, 24),
                                       [](double x) { return x + 0.1 * std::sin(x); });  // density ∝ 1 + 0.1 cos φ
  EXPECT_LT(wrong.p, kRejected) << "a 10 % cosine ripple must fail: " << wrong.text();
  const ChiSquare spin = test_against(spins, linear_edges(0, 2 * std::numbers::pi, 24), [](double x) { return x; });
  EXPECT_GT(spin.p, kPass) << spin.text();
  std::printf("azimuth: %s; in-plane rotation: %s\n", azimuth.text().c_str(), spin.text().c_str());
}

// The Poisson pmf in logs, exact for any mean here.
double poisson_pmf(double mean, int k) {
  return std::exp(k * std::log(mean) - mean - std::lgamma(k + 1.0));
}

ChiSquare counts_against_poisson(const std::vector<std::uint64_t>& counts, double mean, int lo, int hi, int width) {
  // Bins: (−∞, lo), [lo, lo + width), …, [hi, ∞).
  std::vector<double> observed, probability;
  std::vector<int> starts;
  for (int k = lo; k <= hi; k += width) starts.push_back(k);
  observed.assign(starts.size() + 1, 0);
  for (std::uint64_t c : counts) {
    const auto it = std::upper_bound(starts.begin(), starts.end(), static_cast<int>(c));
    observed[static_cast<std::size_t>(it - starts.begin())] += 1;
  }
  auto cdf_below = [mean](int k) {
    double sum = 0;
    for (int j = 0; j < k; ++j) sum += poisson_pmf(mean, j);
    return sum;
  };
  probability.push_back(cdf_below(lo));
  for (std::size_t b = 0; b + 1 < starts.size(); ++b)
    probability.push_back(cdf_below(starts[b + 1]) - cdf_below(starts[b]));
  probability.push_back(1 - cdf_below(starts.back()));
  return chi_square(observed, probability);
}

TEST(FlakeDistribution, CountsPerPatchArePoisson) {
  const FlakeDistribution distribution = make(test_coat(5e6));  // 5 per 1 mm patch
  std::vector<std::uint64_t> counts;
  for (int j = 0; j < 50; ++j) {
    for (int i = 0; i < 80; ++i) {
      std::vector<Flake> flakes;
      distribution.append_patch(0, i, j, flakes);
      counts.push_back(flakes.size());
      ASSERT_EQ(flakes.size(), distribution.patch_count_before_thinning(0, i, j));
      for (const Flake& f : flakes) {
        ASSERT_TRUE(f.centre.x >= i * 1e-3 - 1e-9 && f.centre.x <= (i + 1) * 1e-3 + 1e-9);
        ASSERT_TRUE(f.centre.y >= j * 1e-3 - 1e-9 && f.centre.y <= (j + 1) * 1e-3 + 1e-9);
      }
    }
  }
  const ChiSquare right = counts_against_poisson(counts, 5.0, 1, 11, 1);
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = counts_against_poisson(counts, 6.0, 1, 11, 1);
  EXPECT_LT(wrong.p, kRejected) << "mean 20 % off must fail: " << wrong.text();
  std::printf("count per patch, Poisson(5): %s; Poisson(6): %s\n", right.text().c_str(), wrong.text().c_str());
}

// Means above kPoissonChunkMean are sums of chunks: still Poisson, same variance as mean.
TEST(FlakeDistribution, LargeCountsArePoissonToo) {
  NashijiCoat coat = test_coat(3e6);
  coat.patch_side_m = 1e-2;  // mean 300 per patch: five chunks of 60
  const FlakeDistribution distribution = make(coat, 1.0);
  std::vector<std::uint64_t> counts;
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 60; ++i) counts.push_back(distribution.patch_count_before_thinning(0, i, j));
  const ChiSquare right = counts_against_poisson(counts, 300.0, 265, 335, 5);
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = counts_against_poisson(counts, 300.0 * 1.05, 265, 335, 5);
  EXPECT_LT(wrong.p, kRejected) << "mean 5 % off must fail: " << wrong.text();
  std::printf("count per patch, Poisson(300) in chunks: %s\n", right.text().c_str());
}

// A map with the left half white and the right half at ¼: counts in each half match density × area × value.
TEST(FlakeDistribution, DensityMapScalesCountsByItsGrey) {
  auto picture = std::make_shared<ImageRgbaF>(64, 64, RgbaF{1, 1, 1, 1});
  for (int y = 0; y < 64; ++y)
    for (int x = 32; x < 64; ++x) picture->at(x, y) = RgbaF{0.25f, 0.25f, 0.25f, 1};
  NashijiCoat coat = test_coat(5e6);
  coat.layers[0].density_map = DensityMapSource{picture, {0.064, 0.064}};  // one texel per millimetre
  // Away from the bilinear blend across the middle texel pair (x from 31.5 to 32.5 mm).
  const double area = 0.031 * 0.064;
  const FlakeDistribution distribution = make(coat);
  const double left = static_cast<double>(distribution.flakes_in(0, 0, 0, 0.031, 0.064).size());
  const double right = static_cast<double>(distribution.flakes_in(0, 0.033, 0, 0.064, 0.064).size());
  auto poisson_chi2 = [&](double value_left, double value_right) {
    const double el = 5e6 * area * value_left, er = 5e6 * area * value_right;
    ChiSquare r;
    r.chi2 = (left - el) * (left - el) / el + (right - er) * (right - er) / er;  // two Poisson counts
    r.dof = 2;
    r.p = upper_gamma_q(1.0, r.chi2 / 2);
    return r;
  };
  const ChiSquare fits = poisson_chi2(1.0, 0.25);
  EXPECT_GT(fits.p, kPass) << fits.text() << " (" << left << " and " << right << " flakes)";
  const ChiSquare wrong = poisson_chi2(1.0, 0.3);
  EXPECT_LT(wrong.p, kRejected) << "a grey 20 % off must fail: " << wrong.text();
  // The ratio alone, given the total: binomial with p = 0.8.
  const ChiSquare ratio = chi_square({left, right}, {0.8, 0.2});
  EXPECT_GT(ratio.p, kPass) << ratio.text();
  std::printf("density map, counts %g and %g against %g and %g: %s; ratio 4:1: %s\n", left, right, 5e6 * area,
              5e6 * area / 4, fits.text().c_str(), ratio.text().c_str());
}

// Thinning keeps or drops flakes; it never moves one: the mapped layer's flakes are a subset of the plain
// one's.
TEST(FlakeDistribution, DensityMapThinsWithoutMovingFlakes) {
  auto picture = std::make_shared<ImageRgbaF>(8, 8, RgbaF{0.5f, 0.5f, 0.5f, 1});
  NashijiCoat plain = test_coat(1e7);
  NashijiCoat mapped = plain;
  mapped.layers[0].density_map = DensityMapSource{picture, {0.01, 0.01}};
  const std::vector<Flake> all = make(plain).flakes_in(0, 0, 0, 0.01, 0.01);
  const std::vector<Flake> kept = make(mapped).flakes_in(0, 0, 0, 0.01, 0.01);
  ASSERT_LT(kept.size(), all.size());
  std::size_t next = 0;
  for (const Flake& f : kept) {
    while (next < all.size() && !same_flake(all[next], f)) ++next;
    ASSERT_LT(next, all.size()) << "a kept flake that the plain layer does not have, or out of order";
  }
}

// A PNG painted top-down: white in its top half, black below. v = 0 is the picture's bottom row, so flakes
// appear only at large y.
TEST(FlakeDistribution, DensityMapFromAFileFollowsTheTextureConvention) {
  const auto dir = std::filesystem::path(URUSHI_TEST_OUTPUT) / "nashiji";
  std::filesystem::create_directories(dir);
  ImageRgba8 picture(16, 16, Rgba8{0, 0, 0, 255});
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) picture.at(x, y) = Rgba8{255, 255, 255, 255};
  ASSERT_TRUE(write_image(dir / "top_half.png", picture));
  NashijiCoat coat = test_coat(1e7);
  coat.layers[0].density_map = DensityMapSource{dir / "top_half.png", {0.016, 0.016}};
  const FlakeDistribution distribution = make(coat);
  EXPECT_EQ(distribution.flakes_in(0, 0, 0, 0.016, 0.0075).size(), 0u);  // below the blend between rows
  EXPECT_GT(distribution.flakes_in(0, 0, 0.0085, 0.016, 0.016).size(), 500u);
}

TEST(FlakeDistribution, ZoomShowsTheSameFlakes) {
  const FlakeDistribution distribution = make(default_nashiji_coat());
  for (std::size_t layer = 0; layer < 3; ++layer) {
    const std::vector<Flake> full = distribution.flakes_in(layer, 0, 0, 0.02, 0.02);
    ASSERT_GT(full.size(), 1000u);
    // A 4× zoom, a rectangle with edges nowhere near the patch grid, one exactly on it, and a sliver.
    const double rectangles[][4] = {{0.005, 0.005, 0.01, 0.01},
                                    {0.003217, 0.0111, 0.0075003, 0.0149},
                                    {0.002, 0.004, 0.009, 0.013},
                                    {0.0, 0.0123456, 0.02, 0.0123999}};
    for (const auto& r : rectangles) {
      std::vector<Flake> expected;
      for (const Flake& f : full)
        if (f.centre.x >= r[0] && f.centre.x < r[2] && f.centre.y >= r[1] && f.centre.y < r[3]) expected.push_back(f);
      const std::vector<Flake> zoomed = distribution.flakes_in(layer, r[0], r[1], r[2], r[3]);
      ASSERT_EQ(zoomed.size(), expected.size()) << "layer " << layer << ", rectangle from x = " << r[0];
      for (std::size_t k = 0; k < zoomed.size(); ++k)
        ASSERT_TRUE(same_flake(zoomed[k], expected[k])) << "flake " << k << " differs, layer " << layer;
      if (r[0] == 0.005) {
        EXPECT_GT(zoomed.size(), 50u) << "the 4× zoom";
      }
    }
  }
}

TEST(FlakeDistribution, SameSeedSameFlakesOtherSeedOthers) {
  NashijiCoat coat = default_nashiji_coat();
  const std::vector<Flake> a = make(coat).flakes_in(1, 0, 0, 0.01, 0.01);
  const std::vector<Flake> b = make(coat).flakes_in(1, 0, 0, 0.01, 0.01);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Flake)), 0);
  coat.seed += 1;
  const std::vector<Flake> c = make(coat).flakes_in(1, 0, 0, 0.01, 0.01);
  std::size_t shared = 0;
  for (const Flake& f : c)
    for (const Flake& g : a) shared += f.centre == g.centre;
  EXPECT_EQ(shared, 0u);
  // Layers are keyed apart too.
  const std::vector<Flake> other_layer = make(default_nashiji_coat()).flakes_in(0, 0, 0, 0.01, 0.01);
  for (const Flake& f : other_layer) EXPECT_NE(f.centre.x, a.front().centre.x);
}

// Generation keeps no state: threads asking for interleaved rows of one distribution at once get what one
// thread gets, bit for bit, so a tracer may fetch flakes from its workers.
TEST(FlakeDistribution, ThreadsGetTheSameFlakes) {
  const FlakeDistribution distribution = make(default_nashiji_coat());
  constexpr int kRows = 16;
  auto row = [&](int r) { return distribution.flakes_in(2, 0, r * 1e-3, 0.02, (r + 1) * 1e-3); };
  std::vector<std::vector<Flake>> serial(kRows), parallel(kRows);
  for (int r = 0; r < kRows; ++r) serial[r] = row(r);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int r = t; r < kRows; r += 4) parallel[r] = row(r);
    });
  for (std::thread& t : threads) t.join();
  for (int r = 0; r < kRows; ++r) {
    ASSERT_EQ(serial[r].size(), parallel[r].size());
    EXPECT_EQ(std::memcmp(serial[r].data(), parallel[r].data(), serial[r].size() * sizeof(Flake)), 0) << "row " << r;
  }
}

TEST(FlakeDistribution, EveryFlakeFitsItsLayer) {
  NashijiCoat coat = default_nashiji_coat();
  for (NashijiLayer& layer : coat.layers) layer.tilt.sigma_rad = 0.35;  // 20°: steep enough that some lie flatter
  const FlakeDistribution distribution = make(coat);
  std::size_t flattened = 0, count = 0;
  for (std::size_t layer = 0; layer < 3; ++layer) {
    const double bottom = layer_bottom_m(coat, layer), top = bottom + coat.layers[layer].thickness_m;
    for (const Flake& f : distribution.flakes_in(layer, 0, 0, 0.02, 0.02)) {
      const double h = half_height_of(f);
      ASSERT_GE(f.centre.z - h, bottom - 1e-9) << "layer " << layer;
      ASSERT_LE(f.centre.z + h, top + 1e-9) << "layer " << layer;
      ASSERT_EQ(f.layer, layer);
      flattened += h > coat.layers[layer].thickness_m / 2 * (1 - 1e-5);
      ++count;
    }
  }
  EXPECT_GT(flattened, 10u) << "of " << count << ": the test should exercise the laying flat";
  EXPECT_LT(flattened, count / 5);
}

TEST(FlakeDistribution, AlloyFollowsTheMix) {
  NashijiCoat coat = test_coat(1e7);
  coat.layers[0].alloy = {0.5, 0.2, 0.3};
  std::vector<double> observed(3, 0);
  for (const Flake& f : sample(coat)) observed[static_cast<std::size_t>(f.alloy)] += 1;
  const ChiSquare right = chi_square(observed, {0.5, 0.2, 0.3});
  EXPECT_GT(right.p, kPass) << right.text();
  const ChiSquare wrong = chi_square(observed, {0.5, 0.24, 0.26});
  EXPECT_LT(wrong.p, kRejected) << wrong.text();
  coat.layers[0].alloy = {0, 1, 0};
  for (const Flake& f : sample(coat)) ASSERT_EQ(f.alloy, Alloy::kSilver);
}

TEST(FlakeDistribution, BoxLidAndItsMemory) {
  Result<PieceFlakes> lid = flakes_of_rectangle(default_nashiji_coat(), {0.1, 0.06});
  ASSERT_TRUE(lid) << lid.error().message;
  const double expected = (3e6 + 4e6 + 6e6) * 0.006;
  EXPECT_NEAR(static_cast<double>(lid->flakes.size()), expected, 5 * std::sqrt(expected));
  EXPECT_EQ(lid->bytes, lid->flakes.capacity() * sizeof(Flake));
  for (std::size_t k = 1; k < lid->flakes.size(); ++k) ASSERT_LE(lid->flakes[k - 1].layer, lid->flakes[k].layer);
  std::printf(
      "box lid 10 × 6 cm: %zu flakes, %.2f MB; %zu bytes per flake, %.1f MB per million (%zu MB with the "
      "tracer's index)\n",
      lid->flakes.size(), lid->bytes / 1e6, sizeof(Flake), kFlakeListBytesPerMillion / 1e6, kBytesPerFlake);
}

TEST(FlakeDistribution, PieceIsTheSameAtAnyThreadCount) {
  Result<PieceFlakes> serial = flakes_of_rectangle(default_nashiji_coat(), {0.03, 0.02});
  ThreadPool pool(3);
  Result<PieceFlakes> parallel = flakes_of_rectangle(default_nashiji_coat(), {0.03, 0.02}, kDefaultFlakeBudget, &pool);
  ASSERT_TRUE(serial && parallel);
  ASSERT_EQ(serial->flakes.size(), parallel->flakes.size());
  EXPECT_EQ(std::memcmp(serial->flakes.data(), parallel->flakes.data(), serial->flakes.size() * sizeof(Flake)), 0);
  // And it is the layers' flakes_in over the whole piece, flake for flake.
  const FlakeDistribution distribution = make(default_nashiji_coat());
  std::size_t count = 0;
  for (std::size_t layer = 0; layer < 3; ++layer) count += distribution.flakes_in(layer, 0, 0, 0.03, 0.02).size();
  EXPECT_EQ(count, serial->flakes.size());
}

std::string error_of(const NashijiCoat& coat, double area = 1e-2, std::size_t budget = kDefaultFlakeBudget) {
  const Status status = validate(coat, area, budget);
  if (status) return "";
  EXPECT_EQ(status.error().message.find('\n'), std::string::npos) << "one line";
  return status.error().message;
}

TEST(NashijiCoat, DefaultIsValid) {
  EXPECT_EQ(error_of(default_nashiji_coat()), "");
}

TEST(NashijiCoat, ErrorsNameTheLayerAndTheSetting) {
  struct Case {
    std::function<void(NashijiCoat&)> spoil;
    std::string expected_start;
  };
  const std::vector<Case> cases = {
      {[](NashijiCoat& c) { c.layers[1].thickness_m = 0; }, "nashiji layers[1].thickness_m: must be > 0, got 0"},
      {[](NashijiCoat& c) { c.layers[2].thickness_m = -1e-4; }, "nashiji layers[2].thickness_m: must be > 0"},
      {[](NashijiCoat& c) { c.layers[0].density_per_m2 = -5; }, "nashiji layers[0].density_per_m2: must be ≥ 0"},
      {[](NashijiCoat& c) { c.layers[2].shape.e1 = 0; }, "nashiji layers[2].shape.e1: must be > 0"},
      {[](NashijiCoat& c) { c.layers[1].shape.e2 = -0.5f; }, "nashiji layers[1].shape.e2: must be > 0"},
      {[](NashijiCoat& c) { c.layers[1].size.median_half_width_m = 0; }, "nashiji layers[1].size.median_half_width_m"},
      {[](NashijiCoat& c) { c.layers[0].tilt.sigma_rad = -0.1; }, "nashiji layers[0].tilt.sigma_rad"},
      {[](NashijiCoat& c) {
         c.layers[1].depth = {DepthModel::kTruncatedNormal, 0.5, 0};
       },
       "nashiji layers[1].depth.spread"},
      {[](NashijiCoat& c) {
         c.layers[1].alloy = {0, 0, 0};
       },
       "nashiji layers[1].alloy: weights are all 0"},
      {[](NashijiCoat& c) { c.layers[0].index_of_refraction = 0.8; }, "nashiji layers[0].index_of_refraction"},
      {[](NashijiCoat& c) { c.varnish.absorption_per_m.g = -1; }, "nashiji varnish.absorption_per_m"},
      // 0.2 mm flakes tilted 12°: 0.1 mm high, in a 0.05 mm layer.
      {[](NashijiCoat& c) { c.layers[0].thickness_m = 0.05e-3; },
       "nashiji layers[0].thickness_m: 0.05 mm cannot hold flakes of median half-width 0.2 mm tilted by "
       "12.03°"},
      // Flat flakes 0.5 mm thick at the size tail, in a layer of 0.3 mm.
      {[](NashijiCoat& c) {
         c.layers[2].thickness_m = 0.3e-3;
         c.layers[2].size = {0.5e-3, 1.0, 0.7, 0.02};
         c.layers[2].tilt.sigma_rad = 0;
       },
       "nashiji layers[2].thickness_m: 0.3 mm is thinner than its largest flakes"},
      {[](NashijiCoat& c) {
         c.layers[1].density_map = DensityMapSource{std::filesystem::path("/no/such/map.png"), {0.1, 0.1}};
       },
       "nashiji layers[1].density_map: /no/such/map.png"},
      {[](NashijiCoat& c) {
         c.layers[1].density_map = DensityMapSource{std::shared_ptr<const ImageRgbaF>(), {0.1, 0.1}};
       },
       "nashiji layers[1].density_map: the in-memory picture is empty"},
      {[](NashijiCoat& c) {
         c.layers[0].density_map =
             DensityMapSource{std::make_shared<const ImageRgbaF>(4, 4, RgbaF{0, 0, 0, 1}), {0.1, 0.1}};
       },
       "nashiji layers[0].density_map: is black everywhere"},
      {[](NashijiCoat& c) {
         c.layers[0].density_map = DensityMapSource{std::make_shared<const ImageRgbaF>(4, 4), {0.1, 0}};
       },
       "nashiji layers[0].density_map.extent_m: must be > 0"},
      {[](NashijiCoat& c) { c.layers.clear(); }, "nashiji layers: none given"},
      {[](NashijiCoat& c) { c.patch_side_m = 0; }, "nashiji patch_side_m: must be > 0"},
  };
  for (const Case& c : cases) {
    NashijiCoat coat = default_nashiji_coat();
    c.spoil(coat);
    const std::string message = error_of(coat);
    EXPECT_EQ(message.rfind(c.expected_start, 0), 0u)
        << "got \"" << message << "\"\nwanted \"" << c.expected_start << "…\"";
  }
}

TEST(NashijiCoat, BudgetCountsFlakesBeforeAnyWork) {
  // 13 flakes per mm² over a square metre: 1.3e7, over a budget of a million.
  const std::string message = error_of(default_nashiji_coat(), 1.0, 1'000'000);
  EXPECT_EQ(message.rfind("nashiji: about 1.3e+07 flakes expected over 1 m²", 0), 0u) << message;
  // 1e6 flakes × kBytesPerFlake (396 bytes) = 0.396 GB.
  EXPECT_NE(message.find("budget of 1e+06 flakes (0.396 GB at " + std::to_string(kBytesPerFlake) + " bytes per flake"),
            std::string::npos)
      << message;
  // A map at ¼ grey on one layer takes that layer's share down accordingly.
  NashijiCoat coat = default_nashiji_coat();
  coat.layers[2].density_map =
      DensityMapSource{std::make_shared<const ImageRgbaF>(4, 4, RgbaF{0.25f, 0.25f, 0.25f, 1}), {1, 1}};
  EXPECT_EQ(error_of(coat, 1.0, 9'000'000), "") << "3e6 + 4e6 + 6e6/4 = 8.5e6 flakes fit 9e6";
  EXPECT_NE(error_of(coat, 1.0, 8'000'000), "");
}

}  // namespace
}  // namespace urushi
