#include "core/brdf/merl.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <span>
#include <utility>

#include "core/base/atomic_file.h"
#include "core/base/read_file.h"

namespace urushi {
namespace {

constexpr std::size_t kHeaderBytes = 3 * sizeof(std::int32_t);
constexpr std::size_t kValueCount = 3 * static_cast<std::size_t>(kMerlBinCount);
constexpr std::size_t kFileBytes = kHeaderBytes + kValueCount * sizeof(double);  // 34,992,012

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kHalfPi = kPi / 2;
constexpr const char* kChannelNames[3] = {"red", "green", "blue"};

// Continuous bin coordinates: bin i spans [i, i + 1), its centre is at i + 0.5.
struct BinCoordinates {
  float theta_h;
  float theta_d;
  float phi_d;
};

BinCoordinates bin_coordinates(const glm::vec3& wi, const glm::vec3& wo) {
  HalfDiffAngles a = half_diff_angles(wi, wo);
  // Reciprocity: (φd, φd + π) are one bin; atan2's (−π, 0) folds onto (0, π).
  float phi_d = a.phi_d < 0.0f ? a.phi_d + kPi : a.phi_d;
  return {std::sqrt(a.theta_h / kHalfPi) * kMerlThetaHBins, a.theta_d / kHalfPi * kMerlThetaDBins,
          phi_d / kPi * kMerlPhiDBins};
}

// floor(u) clamped to [0, n − 1]; written so that NaN lands in bin 0 rather than in undefined behaviour.
int nearest_bin(float u, int n) {
  if (!(u > 0.0f)) return 0;
  if (u >= static_cast<float>(n - 1)) return n - 1;
  return static_cast<int>(u);
}

// The two bins whose centres bracket u, and the weight t of the second.
struct Bracket {
  int i0;
  int i1;
  float t;
};

// θh and θd: constant beyond the first and last centres (there is nothing measured beyond them to lean on).
Bracket clamped_bracket(float u, int n) {
  float x = u - 0.5f;
  if (!(x > 0.0f)) return {0, 0, 0.0f};
  if (x >= static_cast<float>(n - 1)) return {n - 1, n - 1, 0.0f};
  int i = static_cast<int>(x);
  return {i, i + 1, x - static_cast<float>(i)};
}

// φd: period π, so bin n − 1 neighbours bin 0. u may exceed n by float π's rounding; clamping x first also
// keeps NaN defined.
Bracket periodic_bracket(float u, int n) {
  float x = u - 0.5f;
  const float last = static_cast<float>(n) - 0.5f;
  x = x > -0.5f ? (x < last ? x : last) : -0.5f;
  float lower = std::floor(x);
  int i = lower < 0.0f ? n - 1 : static_cast<int>(lower);
  return {i, i + 1 == n ? 0 : i + 1, x - lower};
}

bool above_horizon(const glm::vec3& wi, const glm::vec3& wo) {
  return wi.z > 0.0f && wo.z > 0.0f;
}

// ωi and ωo at (θh, θd, φd) with φh = 0: d in the half-vector frame, rotated by θh about y; ωo is d mirrored
// through h, which in that frame is (−dx, −dy, dz).
std::pair<glm::vec3, glm::vec3> directions_from_half_diff(double theta_h, double theta_d, double phi_d) {
  double dx = std::sin(theta_d) * std::cos(phi_d);
  double dy = std::sin(theta_d) * std::sin(phi_d);
  double dz = std::cos(theta_d);
  double c = std::cos(theta_h);
  double s = std::sin(theta_h);
  glm::vec3 wi(static_cast<float>(c * dx + s * dz), static_cast<float>(dy), static_cast<float>(-s * dx + c * dz));
  glm::vec3 wo(static_cast<float>(-c * dx + s * dz), static_cast<float>(-dy), static_cast<float>(s * dx + c * dz));
  return {wi, wo};
}

std::uint64_t load_le(const std::byte* p, int bytes) {
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | std::to_integer<std::uint64_t>(p[k]);
  return v;
}

void store_le(std::byte* p, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) p[k] = static_cast<std::byte>((v >> (8 * k)) & 0xff);
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string bin_name(std::size_t value_index) {
  std::size_t channel = value_index / kMerlBinCount;
  std::size_t bin = value_index % kMerlBinCount;
  std::size_t phi_d = bin % kMerlPhiDBins;
  std::size_t theta_d = bin / kMerlPhiDBins % kMerlThetaDBins;
  std::size_t theta_h = bin / kMerlPhiDBins / kMerlThetaDBins;
  return std::string(kChannelNames[channel]) + " bin theta_h " + std::to_string(theta_h) + ", theta_d " +
         std::to_string(theta_d) + ", phi_d " + std::to_string(phi_d);
}

}  // namespace

HalfDiffAngles half_diff_angles(const glm::vec3& wi, const glm::vec3& wo) {
  glm::vec3 h = glm::normalize(wi + wo);
  // atan2 of the sine rather than acos of h.z: the first θh bin ends at 1.9e-4 rad, finer than acos resolves
  // near 1 in float.
  float sin_h = std::sqrt(h.x * h.x + h.y * h.y);
  float cos_h = h.z;
  float cos_phi = 1.0f;
  float sin_phi = 0.0f;
  if (sin_h > 0.0f) {
    cos_phi = h.x / sin_h;
    sin_phi = h.y / sin_h;
  }
  // d = Ry(−θh) Rz(−φh) ωi, with the sines and cosines taken from h itself.
  float x = cos_phi * wi.x + sin_phi * wi.y;
  float y = -sin_phi * wi.x + cos_phi * wi.y;
  float dx = cos_h * x - sin_h * wi.z;
  float dz = sin_h * x + cos_h * wi.z;
  return {std::atan2(sin_h, cos_h), std::atan2(std::sqrt(dx * dx + y * y), dz), std::atan2(y, dx)};
}

MerlBrdf::MerlBrdf(std::shared_ptr<const std::vector<Rgb>> bins, std::string name, MerlLookup lookup)
    : bins_(std::move(bins)), name_(std::move(name)), lookup_(lookup) {
  assert(bins_ && bins_->size() == static_cast<std::size_t>(kMerlBinCount));
}

Rgb MerlBrdf::eval(const glm::vec3& wi, const glm::vec3& wo) const {
  return lookup_ == MerlLookup::kNearest ? eval_nearest(wi, wo) : eval_trilinear(wi, wo);
}

Rgb MerlBrdf::eval_nearest(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!above_horizon(wi, wo)) return Rgb(0.0f);
  BinCoordinates u = bin_coordinates(wi, wo);
  const Rgb& v = bin(nearest_bin(u.theta_h, kMerlThetaHBins), nearest_bin(u.theta_d, kMerlThetaDBins),
                     nearest_bin(u.phi_d, kMerlPhiDBins));
  return glm::max(v, Rgb(0.0f));
}

Rgb MerlBrdf::eval_trilinear(const glm::vec3& wi, const glm::vec3& wo) const {
  if (!above_horizon(wi, wo)) return Rgb(0.0f);
  BinCoordinates u = bin_coordinates(wi, wo);
  const Bracket h = clamped_bracket(u.theta_h, kMerlThetaHBins);
  const Bracket d = clamped_bracket(u.theta_d, kMerlThetaDBins);
  const Bracket p = periodic_bracket(u.phi_d, kMerlPhiDBins);
  const std::vector<Rgb>& bins = *bins_;
  Rgb sum(0.0f);
  Rgb weight(0.0f);
  for (int corner = 0; corner < 8; ++corner) {
    const bool hi = corner & 4, di = corner & 2, pi = corner & 1;
    float w = (hi ? h.t : 1.0f - h.t) * (di ? d.t : 1.0f - d.t) * (pi ? p.t : 1.0f - p.t);
    const Rgb& v = bins[bin_index(hi ? h.i1 : h.i0, di ? d.i1 : d.i0, pi ? p.i1 : p.i0)];
    for (int c = 0; c < 3; ++c) {
      if (v[c] >= 0.0f) {
        sum[c] += w * v[c];
        weight[c] += w;
      }
    }
  }
  Rgb f(0.0f);
  for (int c = 0; c < 3; ++c) f[c] = weight[c] > 0.0f ? sum[c] / weight[c] : 0.0f;
  return f;
}

bool looks_like_merl(std::span<const std::byte> bytes) {
  if (bytes.size() < 12) return false;
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t d = load_le(bytes.data() + 4 * k, 4);
    if (d < 1 || d > 180) return false;
  }
  return true;
}

Result<std::shared_ptr<const MerlBrdf>> read_merl(const std::string& path) {
  auto file = read_file(path);
  if (!file) return file.error();
  const std::vector<std::byte>& bytes = *file;
  if (bytes.size() < kHeaderBytes) {
    return error_at(path, "too short for a MERL file: " + std::to_string(bytes.size()) +
                              " bytes, the header alone is " + std::to_string(kHeaderBytes));
  }
  std::int32_t dims[3];
  bool negative = false;
  for (int k = 0; k < 3; ++k) {
    dims[k] = std::bit_cast<std::int32_t>(static_cast<std::uint32_t>(load_le(bytes.data() + 4 * k, 4)));
    negative = negative || dims[k] < 0;
  }
  const std::string dims_text =
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  if (negative) return error_at(path, "negative MERL dimension in " + dims_text);
  // The exact shape, not only the product: the bins are indexed as theta_h x theta_d x phi_d below, so a
  // permuted header (180 x 90 x 90) would read every value from the wrong angles.
  if (dims[0] != kMerlThetaHBins || dims[1] != kMerlThetaDBins || dims[2] != kMerlPhiDBins) {
    return error_at(path, "MERL dimensions " + dims_text + " are not 90 x 90 x 180 (theta_h x theta_d x phi_d)");
  }
  if (bytes.size() < kFileBytes) {
    return error_at(path, "truncated MERL data: expected " + std::to_string(kFileBytes) + " bytes, found " +
                              std::to_string(bytes.size()));
  }
  if (bytes.size() > kFileBytes) {
    return error_at(path, std::to_string(bytes.size() - kFileBytes) + " trailing bytes after the MERL data (expected " +
                              std::to_string(kFileBytes) + " bytes, found " + std::to_string(bytes.size()) + ")");
  }

  auto bins = std::make_shared<std::vector<Rgb>>(kMerlBinCount);
  const std::byte* data = bytes.data() + kHeaderBytes;
  for (std::size_t k = 0; k < kValueCount; ++k) {
    double stored = std::bit_cast<double>(load_le(data + 8 * k, 8));
    if (!std::isfinite(stored)) {
      return error_at(path, "value " + number(stored) + " at " + bin_name(k) + " is not finite");
    }
    const std::size_t channel = k / kMerlBinCount;
    double scaled = stored * kMerlScale[channel];
    if (std::abs(scaled) > std::numeric_limits<float>::max()) {
      return error_at(path, "value " + number(stored) + " at " + bin_name(k) + " is too large for a BRDF");
    }
    float value = static_cast<float>(scaled);
    // A tiny negative value must not round to −0 and pass for a measurement.
    if (stored < 0.0 && !(value < 0.0f)) value = static_cast<float>(-kMerlScale[channel]);
    (*bins)[k % kMerlBinCount][static_cast<int>(channel)] = value;
  }
  return std::shared_ptr<const MerlBrdf>(
      std::make_shared<const MerlBrdf>(std::move(bins), "merl " + std::filesystem::path(path).filename().string()));
}

Status write_merl(const std::string& path, const MerlBrdf& brdf) {
  std::vector<std::byte> bytes(kFileBytes);
  const std::int32_t dims[3] = {kMerlThetaHBins, kMerlThetaDBins, kMerlPhiDBins};
  for (int k = 0; k < 3; ++k) store_le(bytes.data() + 4 * k, std::bit_cast<std::uint32_t>(dims[k]), 4);
  std::byte* data = bytes.data() + kHeaderBytes;
  const std::vector<Rgb>& bins = brdf.bins();
  for (std::size_t k = 0; k < kValueCount; ++k) {
    const std::size_t channel = k / kMerlBinCount;
    const float value = bins[k % kMerlBinCount][static_cast<int>(channel)];
    if (!std::isfinite(value)) {
      return error_at(path, "cannot write " + brdf.name() + ": value " + number(value) + " at " + bin_name(k));
    }
    store_le(data + 8 * k, std::bit_cast<std::uint64_t>(static_cast<double>(value) / kMerlScale[channel]), 8);
  }
  return write_file_atomically(path, bytes);
}

std::shared_ptr<MerlBrdf> tabulate_merl(const Brdf& source, std::string name) {
  auto bins = std::make_shared<std::vector<Rgb>>(kMerlBinCount);
  const Rgb unmeasured(static_cast<float>(-kMerlScale[0]), static_cast<float>(-kMerlScale[1]),
                       static_cast<float>(-kMerlScale[2]));
  const double half_pi = std::numbers::pi / 2;
  for (int ih = 0; ih < kMerlThetaHBins; ++ih) {
    const double sqrt_theta_h = (ih + 0.5) / kMerlThetaHBins;
    const double theta_h = sqrt_theta_h * sqrt_theta_h * half_pi;
    for (int id = 0; id < kMerlThetaDBins; ++id) {
      const double theta_d = (id + 0.5) / kMerlThetaDBins * half_pi;
      for (int ip = 0; ip < kMerlPhiDBins; ++ip) {
        const double phi_d = (ip + 0.5) / kMerlPhiDBins * std::numbers::pi;
        auto [wi, wo] = directions_from_half_diff(theta_h, theta_d, phi_d);
        (*bins)[MerlBrdf::bin_index(ih, id, ip)] = above_horizon(wi, wo) ? source.eval(wi, wo) : unmeasured;
      }
    }
  }
  return std::make_shared<MerlBrdf>(std::move(bins), std::move(name));
}

}  // namespace urushi
