// The MERL reader, writer and lookups, checked against the test's own encoder, decoder and Rusinkiewicz
// mapping (written differently from merl.cpp's, so that a mistake shared by the two cannot hide), at every
// bin.
#include "core/brdf/merl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace urushi {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kBins = 90 * 90 * 180;
constexpr std::size_t kFileBytes = 12 + 3 * std::size_t{kBins} * 8;
// BRDFRead.cpp's RED_SCALE, GREEN_SCALE, BLUE_SCALE, written out again rather than taken from merl.h.
constexpr double kScale[3] = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};

int index_of(int ih, int id, int ip) {
  return ip + 180 * (id + 90 * ih);
}

// An empty folder named after the running test, under the build's test-output folder.
std::filesystem::path test_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto folder =
      std::filesystem::path(URUSHI_TEST_OUTPUT) / "brdf" / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

void write_bytes(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::byte> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::transform(chars.begin(), chars.end(), bytes.begin(), [](char c) { return static_cast<std::byte>(c); });
  return bytes;
}

void put_le(std::byte* out, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out[k] = static_cast<std::byte>(v >> (8 * k));
}

std::uint64_t get_le(const std::byte* in, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= std::to_integer<std::uint64_t>(in[k]) << (8 * k);
  return v;
}

// A MERL file, byte by byte: dimensions, then stored(channel, bin index) channel after channel.
template <class Stored>
std::vector<std::byte> merl_bytes(std::int32_t d0, std::int32_t d1, std::int32_t d2, Stored stored) {
  std::vector<std::byte> bytes(kFileBytes);
  put_le(&bytes[0], static_cast<std::uint32_t>(d0), 4);
  put_le(&bytes[4], static_cast<std::uint32_t>(d1), 4);
  put_le(&bytes[8], static_cast<std::uint32_t>(d2), 4);
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < kBins; ++i) {
      put_le(&bytes[12 + 8 * (static_cast<std::size_t>(c) * kBins + i)], std::bit_cast<std::uint64_t>(stored(c, i)), 8);
    }
  }
  return bytes;
}

double stored_in(const std::vector<std::byte>& bytes, int c, int i) {
  return std::bit_cast<double>(get_le(&bytes[12 + 8 * (static_cast<std::size_t>(c) * kBins + i)], 8));
}

struct Pair {
  glm::vec3 wi;
  glm::vec3 wo;
  bool above;  // both comfortably above the horizon, so that float rounding cannot move them below
};

// The directions at continuous bin coordinates (bin i spans [i, i + 1)), for a half vector at azimuth phi_h:
// ωi in the frame (t, b, h) of the half vector, ωo its mirror image through h.
Pair pair_at(double uh, double ud, double up, double phi_h) {
  double theta_h = (uh / 90) * (uh / 90) * kPi / 2;
  double theta_d = ud / 90 * kPi / 2;
  double phi_d = up / 180 * kPi;
  glm::dvec3 h(std::sin(theta_h) * std::cos(phi_h), std::sin(theta_h) * std::sin(phi_h), std::cos(theta_h));
  glm::dvec3 t(std::cos(theta_h) * std::cos(phi_h), std::cos(theta_h) * std::sin(phi_h), -std::sin(theta_h));
  glm::dvec3 b(-std::sin(phi_h), std::cos(phi_h), 0.0);
  glm::dvec3 wi =
      std::sin(theta_d) * std::cos(phi_d) * t + std::sin(theta_d) * std::sin(phi_d) * b + std::cos(theta_d) * h;
  glm::dvec3 wo = 2.0 * glm::dot(wi, h) * h - wi;
  return {glm::vec3(wi), glm::vec3(wo), wi.z > 1e-4 && wo.z > 1e-4};
}

// MERL's own route, in double: acos, then Rodrigues rotations about z and y. Continuous bin coordinates,
// before BRDFRead.cpp's truncation and clamping.
glm::dvec3 reference_coordinates(const glm::vec3& wi_f, const glm::vec3& wo_f) {
  glm::dvec3 wi(wi_f), wo(wo_f);
  glm::dvec3 h = glm::normalize(wi + wo);
  double theta_h = std::acos(std::clamp(h.z, -1.0, 1.0));
  double phi_h = std::atan2(h.y, h.x);
  auto rotate = [](glm::dvec3 v, glm::dvec3 axis, double angle) {
    return v * std::cos(angle) + axis * glm::dot(v, axis) * (1 - std::cos(angle)) +
           glm::cross(axis, v) * std::sin(angle);
  };
  glm::dvec3 d = rotate(rotate(wi, {0, 0, 1}, -phi_h), {0, 1, 0}, -theta_h);
  double theta_d = std::acos(std::clamp(d.z, -1.0, 1.0));
  double phi_d = std::atan2(d.y, d.x);
  if (phi_d < 0) phi_d += kPi;
  return {std::sqrt(theta_h / (kPi / 2)) * 90, theta_d / (kPi / 2) * 90, phi_d / kPi * 180};
}

int reference_bin(double u, int n) {
  return std::clamp(static_cast<int>(std::floor(u)), 0, n - 1);
}

float max_abs(const Rgb& v) {
  return std::max({std::abs(v.r), std::abs(v.g), std::abs(v.b)});
}
double min_abs(const glm::dvec3& v) {
  return std::min({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}
double max_abs(const glm::dvec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

// Directions above the horizon by at least min_z, from a fixed seed.
class PairSampler {
 public:
  explicit PairSampler(double min_z, unsigned seed = 2003) : rng_(seed), z_(min_z, 1.0), phi_(0.0, 2 * kPi) {}
  Pair operator()() { return {direction(), direction(), true}; }

 private:
  glm::vec3 direction() {
    double z = z_(rng_), phi = phi_(rng_), r = std::sqrt(1 - z * z);
    return glm::vec3(glm::dvec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  std::mt19937 rng_;
  std::uniform_real_distribution<double> z_;
  std::uniform_real_distribution<double> phi_;
};

// Smooth, reciprocal and isotropic, varying with all three angles: a diffuse term tilted by cos θi cos θo and
// a Blinn-Phong lobe cos^20 θh. Different in each channel so that a channel mix-up shows.
class SmoothTestBrdf final : public Brdf {
 public:
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override {
    if (wi.z <= 0 || wo.z <= 0) return Rgb(0.0f);
    float cos_h = glm::normalize(wi + wo).z;
    float lobe = 22.0f / (2 * std::numbers::pi_v<float>)*std::pow(cos_h, 20.0f);
    float diffuse = (0.75f + 0.5f * wi.z * wo.z) / std::numbers::pi_v<float>;
    return Rgb(0.3f, 0.2f, 0.1f) * diffuse + Rgb(0.5f, 0.3f, 0.7f) * lobe;
  }
  std::string name() const override { return "smooth-test"; }
};

// A table whose every bin holds its own values: (i + 1, 2(i + 1), 3(i + 1)), exact in float.
std::shared_ptr<const std::vector<Rgb>> counting_bins() {
  auto bins = std::make_shared<std::vector<Rgb>>(kBins);
  for (int i = 0; i < kBins; ++i) (*bins)[i] = Rgb(1.0f, 2.0f, 3.0f) * static_cast<float>(i + 1);
  return bins;
}

std::string one_line_error_naming(const std::string& message, const std::filesystem::path& path) {
  if (message.find('\n') != std::string::npos || message.find('\r') != std::string::npos) return "not one line";
  if (message.rfind(path.string() + ": ", 0) != 0) return "does not start with the path";
  if (message.size() <= path.string().size() + 2) return "names no problem";
  return "";
}

// Stored values that say which channel and bin they belong to, not integers (so that a byte-order slip gives
// garbage), a column of unmeasured blue bins, and one unmeasured red bin whose −1e-300 a float scaling would
// round to −0, a measurement.
double synthetic_stored(int c, int i) {
  if (c == 2 && i % 180 == 7) return -2.0;
  if (c == 0 && i == index_of(10, 20, 30)) return -1e-300;
  return (i + 1.0) * (c + 1.0) + 0.375;
}

TEST(MerlRead, HandWrittenFileIsLookedUpAtEveryBinCentre) {
  auto folder = test_folder();
  auto path = folder / "synthetic.binary";
  write_bytes(path, merl_bytes(90, 90, 180, synthetic_stored));
  auto brdf = read_merl(path.string());
  ASSERT_TRUE(brdf.ok()) << brdf.error().message;
  const MerlBrdf& merl = **brdf;
  EXPECT_EQ(merl.name(), "merl synthetic.binary");

  // Written out once: bin (θh 1, θd 2, φd 3) is index 3 + 180 (2 + 90 · 1) = 16563.
  EXPECT_FLOAT_EQ(merl.bin(1, 2, 3).r, 16564.375f / 1500.0f);
  EXPECT_FLOAT_EQ(merl.bin(1, 2, 3).g, 33128.375f * 1.15f / 1500.0f);
  EXPECT_FLOAT_EQ(merl.bin(1, 2, 3).b, 49692.375f * 1.66f / 1500.0f);

  const MerlBrdf nearest = merl.with_lookup(MerlLookup::kNearest);
  int wrong_bins = 0, wrong_lookups = 0, looked_up = 0, moved = 0;
  for (int ih = 0; ih < 90; ++ih) {
    for (int id = 0; id < 90; ++id) {
      for (int ip = 0; ip < 180; ++ip) {
        const int i = index_of(ih, id, ip);
        Rgb expected;
        for (int c = 0; c < 3; ++c) expected[c] = static_cast<float>(synthetic_stored(c, i) * kScale[c]);
        const Rgb& got = merl.bin(ih, id, ip);
        for (int c = 0; c < 3; ++c) {
          // Unmeasured is all a negative value says.
          bool same =
              synthetic_stored(c, i) < 0 ? got[c] < 0 : std::abs(got[c] - expected[c]) <= 1e-6f * std::abs(expected[c]);
          if (!same) {
            if (++wrong_bins <= 5) ADD_FAILURE() << "bin " << ih << " " << id << " " << ip << " channel " << c;
          }
        }
        // A different half-vector azimuth at each bin: the lookup must not see φh.
        Pair p = pair_at(ih + 0.5, id + 0.5, ip + 0.5, 0.001 * i);
        if (!p.above) continue;
        // Near θh = 0 Rusinkiewicz's φd is ill-conditioned (it follows φh, which h.xy ≈ 0 barely fixes), and
        // at grazing θd, ωi + ωo cancels too: there, rounding the directions to float moves the pair itself
        // to another φd bin. Such a pair is checked against the bin it is in.
        glm::dvec3 u = reference_coordinates(p.wi, p.wo);
        if (min_abs(u - glm::round(u)) < 1e-3) continue;
        int jh = reference_bin(u.x, 90), jd = reference_bin(u.y, 90), jp = reference_bin(u.z, 180);
        if (jh != ih || jd != id || jp != ip) {
          ++moved;
          for (int c = 0; c < 3; ++c) {
            expected[c] = static_cast<float>(synthetic_stored(c, index_of(jh, jd, jp)) * kScale[c]);
          }
        }
        ++looked_up;
        Rgb f = nearest.eval(p.wi, p.wo);
        Rgb want = glm::max(expected, Rgb(0.0f));
        if (glm::any(glm::greaterThan(glm::abs(f - want), 1e-6f * want))) {
          if (++wrong_lookups <= 5) {
            ADD_FAILURE() << "lookup at centre of bin " << ih << " " << id << " " << ip << ": " << f.r << " " << f.g
                          << " " << f.b << ", expected " << want.r << " " << want.g << " " << want.b;
          }
        }
      }
    }
  }
  EXPECT_EQ(wrong_bins, 0);
  EXPECT_EQ(wrong_lookups, 0);
  EXPECT_GT(looked_up, kBins / 2);  // the bins whose centre is above the horizon, about 3/4
  EXPECT_LT(moved, kBins / 1000);
}

TEST(MerlRoundTrip, TabulateWriteReadKeepsEveryValue) {
  auto folder = test_folder();
  const SmoothTestBrdf source;
  auto table = tabulate_merl(source, "smooth");
  ASSERT_TRUE(table);
  EXPECT_EQ(table->name(), "smooth");

  // Tabulated at the bin centres, unmeasured exactly where a centre direction is below the horizon.
  int wrong = 0, unmeasured = 0;
  for (int ih = 0; ih < 90; ++ih) {
    for (int id = 0; id < 90; ++id) {
      for (int ip = 0; ip < 180; ++ip) {
        Pair p = pair_at(ih + 0.5, id + 0.5, ip + 0.5, 0.0);
        const Rgb& v = table->bin(ih, id, ip);
        double lowest = std::min(p.wi.z, p.wo.z);
        if (std::abs(lowest) < 1e-4) continue;  // too close to the horizon to say which side float puts it
        bool ok;
        if (lowest < 0) {
          ++unmeasured;
          ok = v.r < 0 && v.g < 0 && v.b < 0;
        } else {
          Rgb f = source.eval(p.wi, p.wo);
          ok = !glm::any(glm::greaterThan(glm::abs(v - f), 1e-5f * f));
        }
        if (!ok && ++wrong <= 5) ADD_FAILURE() << "bin " << ih << " " << id << " " << ip;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(unmeasured, kBins / 10);

  auto path = folder / "smooth.binary";
  ASSERT_TRUE(write_merl(path.string(), *table).ok());
  auto entries = std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator());
  EXPECT_EQ(entries, 1);  // no temporary left beside it

  // The bytes, by the test's own decoder.
  std::vector<std::byte> bytes = read_bytes(path);
  ASSERT_EQ(bytes.size(), kFileBytes);
  EXPECT_EQ(get_le(&bytes[0], 4), 90u);
  EXPECT_EQ(get_le(&bytes[4], 4), 90u);
  EXPECT_EQ(get_le(&bytes[8], 4), 180u);
  int wrong_stored = 0;
  for (int i = 0; i < kBins; ++i) {
    for (int c = 0; c < 3; ++c) {
      double want = table->bins()[i][c] / kScale[c];
      if (std::abs(stored_in(bytes, c, i) - want) > 1e-12 * std::abs(want) && ++wrong_stored <= 5) {
        ADD_FAILURE() << "stored value " << c << " " << i << ": " << stored_in(bytes, c, i) << ", expected " << want;
      }
    }
  }
  EXPECT_EQ(wrong_stored, 0);
  // The tabulation's unmeasured bins are MERL's −1, near enough (float scaled values, stored back as
  // doubles).
  EXPECT_NEAR(stored_in(bytes, 0, index_of(89, 89, 0)), -1.0, 1e-6);

  // Read back: double(v) / s · s rounds back to the float v exactly.
  auto back = read_merl(path.string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ((*back)->name(), "merl smooth.binary");
  int differ = 0;
  for (int i = 0; i < kBins; ++i) differ += (*back)->bins()[i] != table->bins()[i];
  EXPECT_EQ(differ, 0);
  PairSampler sample(0.05);
  for (int k = 0; k < 1000; ++k) {
    Pair p = sample();
    ASSERT_EQ((*back)->eval(p.wi, p.wo), table->eval(p.wi, p.wo));
  }
}

// The trilinear lookup's error on a smooth f is at most (1/8)(max|∂²f/∂uh²| + max|∂²f/∂ud²| + max|∂²f/∂up²|),
// with u the bin coordinates (bin spacing 1). For SmoothTestBrdf's blue channel, the largest lobe, finite
// differences on a half-bin grid with both directions above z = 0.15 give 6.1e-3 (near uh = 48, θh ≈ 26°),
// 1.0e-5 and 0.7e-5: a bound of 7.6e-4 against a peak of 2.5; red and green are smaller. The clamped halves
// of the first θh and θd bins add less (f is even in √θh and in θd at 0). Half-way between centres at uh = 48
// the error comes within 1 % of the bound, so 1e-3 leaves room for float rounding only; a lookup with its
// centres misplaced by half a bin errs to first order, like the nearest lookup (≈ 5e-2 here, checked to be
// ten times larger).
TEST(MerlLookup, TrilinearIsCloseToASmoothBrdfOffBinCentres) {
  const SmoothTestBrdf source;
  auto table = tabulate_merl(source, "smooth");
  const MerlBrdf nearest = table->with_lookup(MerlLookup::kNearest);
  EXPECT_EQ(table->lookup(), MerlLookup::kTrilinear);  // the default
  // z ≥ 0.2: every bin around the pair is measured, so the bound applies as it stands.
  PairSampler sample(0.2);
  float trilinear_error = 0, nearest_error = 0;
  for (int k = 0; k < 50000; ++k) {
    Pair p = sample();
    Rgb f = source.eval(p.wi, p.wo);
    trilinear_error = std::max(trilinear_error, max_abs(table->eval(p.wi, p.wo) - f));
    nearest_error = std::max(nearest_error, max_abs(nearest.eval(p.wi, p.wo) - f));
  }
  EXPECT_LT(trilinear_error, 1e-3f);
  EXPECT_GT(nearest_error, 10 * trilinear_error);

  // At bin centres the interpolation is the bin.
  for (int ih : {0, 5, 40, 89}) {
    for (int id : {0, 30, 60}) {
      for (int ip : {0, 90, 179}) {
        Pair p = pair_at(ih + 0.5, id + 0.5, ip + 0.5, 1.0);
        if (!p.above) continue;
        Rgb v = table->bin(ih, id, ip);
        EXPECT_LT(max_abs(table->eval(p.wi, p.wo) - v), 1e-5f * max_abs(v)) << ih << " " << id << " " << ip;
      }
    }
  }
}

TEST(MerlLookup, NearestReturnsTheBinAPairFallsIn) {
  const MerlBrdf merl(counting_bins(), "counting", MerlLookup::kNearest);
  PairSampler sample(0.0);
  int checked = 0;
  for (int k = 0; k < 100000; ++k) {
    Pair p = sample();
    if (p.wi.z <= 0 || p.wo.z <= 0) continue;
    glm::dvec3 u = reference_coordinates(p.wi, p.wo);
    // Float and double may disagree within rounding of a boundary; such pairs say nothing.
    if (min_abs(u - glm::round(u)) < 1e-3) continue;
    ++checked;
    const Rgb& want = merl.bin(reference_bin(u.x, 90), reference_bin(u.y, 90), reference_bin(u.z, 180));
    ASSERT_EQ(merl.eval(p.wi, p.wo), want) << "u " << u.x << " " << u.y << " " << u.z;
  }
  EXPECT_GT(checked, 99000);
  // Mirror pairs have θh = 0 exactly, and φd is then ωi's own azimuth.
  glm::vec3 wi = glm::normalize(glm::vec3(-0.3f, -0.4f, 0.6f));
  double theta_d = std::acos(static_cast<double>(wi.z)), phi_d = std::atan2(-0.4, -0.3) + kPi;
  EXPECT_EQ(merl.eval(wi, mirror(wi)),
            merl.bin(0, static_cast<int>(theta_d / (kPi / 2) * 90), static_cast<int>(phi_d / kPi * 180)));
}

TEST(MerlLookup, Reciprocity) {
  // A table steep in φd, across the wrap from bin 179 to bin 0 too, where swapping ωi and ωo moves φd by π.
  auto bins = std::make_shared<std::vector<Rgb>>(kBins);
  for (int ih = 0; ih < 90; ++ih) {
    for (int id = 0; id < 90; ++id) {
      for (int ip = 0; ip < 180; ++ip) {
        float v = 1.0f + ip + 0.1f * id + 0.01f * ih;
        (*bins)[index_of(ih, id, ip)] = Rgb(v, 2 * v, 200.0f - v);
      }
    }
  }
  const MerlBrdf steep(bins, "steep");
  auto smooth = tabulate_merl(SmoothTestBrdf(), "smooth");
  const MerlBrdf* tables[] = {&steep, smooth.get()};
  PairSampler sample(0.01);
  for (int k = 0; k < 20000; ++k) {
    Pair p = sample();
    for (const MerlBrdf* merl : tables) {
      Rgb a = merl->eval(p.wi, p.wo), b = merl->eval(p.wo, p.wi);
      ASSERT_LE(max_abs(a - b), 1e-4f * max_abs(a) + 1e-7f) << merl->name() << ": " << a.r << " " << b.r;
    }
  }
}

TEST(MerlLookup, UnmeasuredBinsAreLeftOut) {
  // Red measured everywhere, green on even φd bins only, blue at one bin only.
  auto bins = std::make_shared<std::vector<Rgb>>(kBins);
  for (int i = 0; i < kBins; ++i) (*bins)[i] = Rgb(0.5f, i % 2 == 0 ? 0.5f : -0.1f, -1.0f);
  (*bins)[index_of(40, 40, 90)].b = 0.25f;
  const MerlBrdf merl(bins, "holes");
  const MerlBrdf nearest = merl.with_lookup(MerlLookup::kNearest);

  PairSampler sample(0.05);
  int green_zero = 0, green_half = 0;
  for (int k = 0; k < 10000; ++k) {
    Pair p = sample();
    // At the very centre of an odd φd bin the interpolation weighs that bin alone, and green is unmeasured
    // there; float bin coordinates land on it within ±1e-5.
    glm::dvec3 u = reference_coordinates(p.wi, p.wo);
    double phi_bin = std::floor(u.z);
    if (static_cast<int>(phi_bin) % 2 == 1 && std::abs(u.z - phi_bin - 0.5) < 1e-4) continue;
    // Elsewhere every trilinear cell straddles an even and an odd φd bin: renormalised, green is 0.5
    // throughout.
    Rgb f = merl.eval(p.wi, p.wo);
    ASSERT_NEAR(f.r, 0.5f, 1e-6f);
    ASSERT_NEAR(f.g, 0.5f, 1e-6f);
    Rgb n = nearest.eval(p.wi, p.wo);
    ASSERT_EQ(n.r, 0.5f);
    ASSERT_TRUE(n.g == 0.0f || n.g == 0.5f) << n.g;
    (n.g == 0.0f ? green_zero : green_half)++;
    if (max_abs(u - glm::dvec3(40.5, 40.5, 90.5)) > 1.0) {
      ASSERT_EQ(f.b, 0.0f);  // no measured bin in reach
      ASSERT_EQ(n.b, 0.0f);
    }
  }
  EXPECT_GT(green_zero, 1000);
  EXPECT_GT(green_half, 1000);
  // Within the one measured blue bin's reach, the renormalised interpolation is that bin's value.
  for (glm::dvec3 u : {glm::dvec3(40.5, 40.5, 90.5), glm::dvec3(40.8, 40.3, 90.9), glm::dvec3(40.1, 41.2, 89.7)}) {
    Pair p = pair_at(u.x, u.y, u.z, 2.0);
    EXPECT_NEAR(merl.eval(p.wi, p.wo).b, 0.25f, 1e-6f) << u.x << " " << u.y << " " << u.z;
  }
  // Below the horizon is zero whatever the table says.
  EXPECT_EQ(merl.eval(glm::vec3(0.6f, 0, -0.8f), glm::vec3(0, 0, 1)), Rgb(0.0f));
  EXPECT_EQ(merl.eval(glm::vec3(0, 0, 1), glm::vec3(0, 0.6f, -0.8f)), Rgb(0.0f));
  EXPECT_EQ(nearest.eval(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1)), Rgb(0.0f));
}

TEST(MerlBadInput, EveryBadFileIsAOneLineErrorNamingIt) {
  auto folder = test_folder();
  auto ones = [](int, int) { return 1.0; };
  const std::vector<std::byte> good = merl_bytes(90, 90, 180, ones);
  auto with_value = [&](int c, int i, double v) {
    std::vector<std::byte> bytes = good;
    put_le(&bytes[12 + 8 * (static_cast<std::size_t>(c) * kBins + i)], std::bit_cast<std::uint64_t>(v), 8);
    return bytes;
  };
  struct Case {
    const char* file;
    std::vector<std::byte> bytes;
    std::vector<std::string> says;  // words the message must contain
  };
  std::vector<Case> cases;
  cases.push_back({"empty.binary", {}, {"0 bytes"}});
  cases.push_back({"short.binary", std::vector<std::byte>(good.begin(), good.begin() + 7), {"7 bytes"}});
  // Dimensions are judged before the length, so a header and a little data say enough.
  auto header = [&](std::int32_t d0, std::int32_t d1, std::int32_t d2) {
    std::vector<std::byte> bytes(good.begin(), good.begin() + 40);
    put_le(&bytes[0], static_cast<std::uint32_t>(d0), 4);
    put_le(&bytes[4], static_cast<std::uint32_t>(d1), 4);
    put_le(&bytes[8], static_cast<std::uint32_t>(d2), 4);
    return bytes;
  };
  cases.push_back({"dims.binary", header(90, 90, 179), {"90 x 90 x 179"}});
  cases.push_back({"zero.binary", header(0, 90, 180), {"0 x 90 x 180"}});
  cases.push_back({"negative.binary", header(-90, -90, 180), {"negative", "-90 x -90 x 180"}});
  const std::int32_t huge = std::numeric_limits<std::int32_t>::max();
  cases.push_back({"huge.binary", header(huge, huge, huge), {"2147483647"}});
  cases.push_back({"header-only.binary",
                   std::vector<std::byte>(good.begin(), good.begin() + 12),
                   {"truncated", "34992012", "found 12"}});
  cases.push_back({"truncated.binary",
                   std::vector<std::byte>(good.begin(), good.end() - 8),
                   {"truncated", "34992012", "found 34992004"}});
  std::vector<std::byte> trailing = good;
  trailing.push_back(std::byte{0});
  cases.push_back({"trailing.binary", trailing, {"1 trailing", "34992013"}});
  cases.push_back({"nan.binary",
                   with_value(1, index_of(3, 4, 5), std::numeric_limits<double>::quiet_NaN()),
                   {"nan", "green", "theta_h 3, theta_d 4, phi_d 5"}});
  cases.push_back({"inf.binary", with_value(2, 0, std::numeric_limits<double>::infinity()), {"inf", "blue"}});
  cases.push_back({"minus-inf.binary",
                   with_value(0, kBins - 1, -std::numeric_limits<double>::infinity()),
                   {"inf", "red", "theta_h 89, theta_d 89, phi_d 179"}});
  cases.push_back({"too-large.binary", with_value(0, 17, 1e300), {"too large"}});

  for (const Case& c : cases) {
    auto path = folder / c.file;
    write_bytes(path, c.bytes);
    auto result = read_merl(path.string());
    ASSERT_FALSE(result.ok()) << c.file;
    const std::string& message = result.error().message;
    EXPECT_EQ(one_line_error_naming(message, path), "") << message;
    for (const std::string& word : c.says) EXPECT_NE(message.find(word), std::string::npos) << message;
    std::filesystem::remove(path);
  }

  auto missing = folder / "missing.binary";
  auto result = read_merl(missing.string());
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(one_line_error_naming(result.error().message, missing), "") << result.error().message;

  // The reference reader only checks the product of the dimensions; a permuted header would put every value at
  // the wrong angles, so the exact shape is required.
  auto permuted = folder / "permuted.binary";
  write_bytes(permuted, merl_bytes(180, 90, 90, ones));
  auto read = read_merl(permuted.string());
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message,
            permuted.string() + ": MERL dimensions 180 x 90 x 90 are not 90 x 90 x 180 (theta_h x theta_d x phi_d)");
  const auto fixture = std::filesystem::path(URUSHI_FIXTURES) / "hostile" / "merl-180x90x90.binary";
  read = read_merl(fixture.string());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("180 x 90 x 90 are not 90 x 90 x 180"), std::string::npos);
}

TEST(MerlBadInput, WritesFailWithAOneLineErrorAndLeaveNothing) {
  auto folder = test_folder();
  auto table = tabulate_merl(SmoothTestBrdf(), "smooth");

  auto nowhere = folder / "no-such-folder" / "out.binary";
  Status status = write_merl(nowhere.string(), *table);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(one_line_error_naming(status.error().message, nowhere), "") << status.error().message;

  auto bins = std::make_shared<std::vector<Rgb>>(table->bins());
  (*bins)[123].g = std::numeric_limits<float>::infinity();
  auto path = folder / "inf.binary";
  status = write_merl(path.string(), MerlBrdf(bins, "broken"));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(one_line_error_naming(status.error().message, path), "") << status.error().message;
  EXPECT_TRUE(std::filesystem::is_empty(folder));
}

}  // namespace
}  // namespace urushi
