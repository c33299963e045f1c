// Measured BRDFs in the binary format of the MERL database (Matusik, Pfister, Brand & McMillan, "A
// Data-Driven Reflectance Model", SIGGRAPH 2003; the layout of their BRDFRead.cpp).
//
// A MERL table is indexed by Rusinkiewicz's half/difference angles (Rusinkiewicz, "A New Change of Variables
// for Efficient BRDF Representation", EGWR 1998): θh, the angle of the half vector h from the normal; θd and
// φd, the direction of ωi in a frame where h is the pole. An isotropic BRDF does not depend on φh, and
// reciprocity maps φd to φd + π, so 90 × 90 × 180 bins cover it: θh in 90 bins spaced by the square root of
// θh (dense near the specular peak), θd in 90 uniform bins of [0, π/2), φd in 180 uniform bins of [0, π).
//
// The file: three int32 dimensions whose product must be 90·90·180 (the layout is the standard one whatever
// their order, as in the reference reader), then 3 × 1,458,000 float64 values, all red, then all green, then
// all blue, index = φd + 180·(θd + 90·θh); everything little-endian. A stored value times the channel's scale
// (kMerlScale) is the BRDF in 1/sr; a negative value marks a bin the gantry never measured (below the
// horizon).
//
// MerlBrdf holds the scaled values as float RGB per bin, interleaved because every lookup reads all three
// channels of a bin, in a shared immutable buffer: copying a MerlBrdf (say, to change its lookup) is cheap.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/brdf/brdf.h"

namespace urushi {

inline constexpr int kMerlThetaHBins = 90;
inline constexpr int kMerlThetaDBins = 90;
inline constexpr int kMerlPhiDBins = 180;
inline constexpr int kMerlBinCount = kMerlThetaHBins * kMerlThetaDBins * kMerlPhiDBins;  // 1,458,000
// BRDF = stored value × scale, per channel (BRDFRead.cpp's RED_SCALE, GREEN_SCALE, BLUE_SCALE).
inline constexpr double kMerlScale[3] = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};

// Rusinkiewicz's coordinates of a pair of directions, in radians: θh, θd ∈ [0, π], φd ∈ [−π, π].
struct HalfDiffAngles {
  float theta_h;
  float theta_d;
  float phi_d;
};
HalfDiffAngles half_diff_angles(const glm::vec3& wi, const glm::vec3& wo);

enum class MerlLookup {
  // The bin a direction pair falls in, as BRDFRead.cpp looks up.
  kNearest,
  // Linear in the (√θh, θd, φd) bin coordinates between bin centres: continuous, as sphere maps need.
  kTrilinear,
};

class MerlBrdf final : public Brdf {
 public:
  // `bins` holds kMerlBinCount scaled RGB values at bin_index(); a negative channel is not measured.
  MerlBrdf(std::shared_ptr<const std::vector<Rgb>> bins, std::string name, MerlLookup lookup = MerlLookup::kTrilinear);

  // By lookup(). Zero when either direction is below the horizon.
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  // The reference lookup; an unmeasured channel reads as 0.
  Rgb eval_nearest(const glm::vec3& wi, const glm::vec3& wo) const;
  // Trilinear in bin coordinates, θh and θd clamped at the first and last bin centres, φd periodic with
  // period π. Unmeasured bins are left out and the other weights renormalised; a channel with no measured bin
  // of non-zero weight among the eight is 0 — so also at the very centre of an unmeasured bin, where the
  // renormalised interpolation has no single limit to take.
  Rgb eval_trilinear(const glm::vec3& wi, const glm::vec3& wo) const;

  std::string name() const override { return name_; }
  MerlLookup lookup() const { return lookup_; }
  // The same table (shared, not copied) looked up another way.
  MerlBrdf with_lookup(MerlLookup lookup) const { return MerlBrdf(bins_, name_, lookup); }

  static int bin_index(int theta_h, int theta_d, int phi_d) {
    return phi_d + kMerlPhiDBins * (theta_d + kMerlThetaDBins * theta_h);
  }
  // Scaled values of one bin, negative channels unmeasured.
  const Rgb& bin(int theta_h, int theta_d, int phi_d) const { return (*bins_)[bin_index(theta_h, theta_d, phi_d)]; }
  const std::vector<Rgb>& bins() const { return *bins_; }

 private:
  std::shared_ptr<const std::vector<Rgb>> bins_;
  std::string name_;
  MerlLookup lookup_;
};

// Whether `bytes` begin like a MERL file (three little-endian int32 dimensions, each from 1 to 180; read_merl
// checks their product), for load_brdf() to tell MERL files from files that are no BRDF at all.
bool looks_like_merl(std::span<const std::byte> bytes);

// Reads a MERL .binary file; the BRDF is named "merl <file name>". Errors are one line naming the file.
Result<std::shared_ptr<const MerlBrdf>> read_merl(const std::string& path);

// Writes the table in the exact MERL format (dimensions 90, 90, 180), atomically. Refuses non-finite values,
// which read_merl would refuse in turn.
Status write_merl(const std::string& path, const MerlBrdf& brdf);

// A MERL table of `source` evaluated at every bin centre (φh = 0, which an isotropic BRDF does not see); bins
// whose centre puts ωi or ωo below the horizon are unmeasured (stored −1), as on the gantry.
std::shared_ptr<MerlBrdf> tabulate_merl(const Brdf& source, std::string name);

}  // namespace urushi
