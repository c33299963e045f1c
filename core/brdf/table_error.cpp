#include "core/brdf/table_error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDegree = kPi / 180.0f;

// splitmix64 (Steele, Lea & Flood 2014): integer-only, so the sets are the same on every machine.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  float next() {  // uniform in [0, 1), 24 bits
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
  }

 private:
  std::uint64_t state_;
};

// A direction at polar angle acos(cos_theta) and azimuth phi about `axis`.
glm::vec3 around(const glm::vec3& axis, float cos_theta, float phi) {
  const glm::vec3 helper = std::abs(axis.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
  const glm::vec3 t = glm::normalize(glm::cross(helper, axis));
  const glm::vec3 b = glm::cross(axis, t);
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  return glm::normalize(cos_theta * axis + sin_theta * (std::cos(phi) * t + std::sin(phi) * b));
}

// Fractions of each incidence's samples (the first, the specular direction itself, aside): the uniform part,
// then the cones. Stated in table_error.h.
constexpr float kUniformFraction = 0.4f;
constexpr float kConeDegrees[] = {1.0f, 3.0f, 10.0f, 30.0f};

DirectionSet make_set(const char* name, float incidence_offset, int per_incidence, std::uint64_t seed) {
  DirectionSet set;
  set.name = name;
  set.per_incidence = per_incidence;
  SplitMix rng(seed);
  const int uniform = static_cast<int>(std::lround(kUniformFraction * static_cast<float>(per_incidence - 1)));
  const int per_cone = (per_incidence - 1 - uniform) / 4;
  for (int j = 0; j < kIncidences; ++j) {
    const float psi = (static_cast<float>(j) + incidence_offset) * 9.0f * kDegree;
    set.incidences.push_back(psi);
    const float azimuth = 2.0f * kPi * rng.next();
    const glm::vec3 wi(std::sin(psi) * std::cos(azimuth), std::sin(psi) * std::sin(azimuth), std::cos(psi));
    const glm::vec3 s = mirror(wi);
    set.pairs.push_back({wi, s});
    for (int k = 1; k < per_incidence; ++k) {
      const int part = k - 1 < uniform ? -1 : std::min(3, (k - 1 - uniform) / std::max(1, per_cone));
      glm::vec3 wo;
      do {  // rejection of the cone samples below the horizon: deterministic, as the generator is
        const float u1 = rng.next(), u2 = rng.next();
        if (part < 0) {
          const float z = 1.0f - u1;  // (0, 1]: uniform in solid angle
          const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
          wo = {r * std::cos(2.0f * kPi * u2), r * std::sin(2.0f * kPi * u2), z};
        } else {
          const float cos_w = std::cos(kConeDegrees[part] * kDegree);
          wo = around(s, 1.0f - u1 * (1.0f - cos_w), 2.0f * kPi * u2);
        }
      } while (wo.z <= 0.0f);
      set.pairs.push_back({wi, wo});
    }
  }
  return set;
}

}  // namespace

DirectionSet validation_directions() {
  return make_set("validation", 0.25f, kValidationPairsPerIncidence, 0x5eed0001u);
}

DirectionSet training_directions(int per_incidence) {
  return make_set("training", 0.75f, per_incidence, 0x5eed0002u);
}

ErrorReference make_reference(const Brdf& source, const DirectionSet& set) {
  ErrorReference ref;
  ref.set = &set;
  ref.values.reserve(set.pairs.size());
  for (const auto& p : set.pairs) ref.values.push_back(source.eval(p.wi, p.wo));
  for (std::size_t j = 0; j < set.incidences.size(); ++j) {
    Rgb peak(0.0f);
    for (int k = 0; k < set.per_incidence; ++k) peak = glm::max(peak, ref.values[j * set.per_incidence + k]);
    // A channel that is zero everywhere has a zero floor; the tiny constant keeps 0/0 out of the error.
    ref.floors.push_back(glm::max(kErrorFloor * peak, Rgb(1e-30f)));
  }
  return ref;
}

float relative_error(const Rgb& approx, const Rgb& source, const Rgb& floor) {
  float e = 0.0f;
  for (int c = 0; c < 3; ++c) {
    const float ec = std::abs(approx[c] - source[c]) / std::max(source[c], floor[c]);
    if (!(ec <= e)) e = ec;  // written so that a NaN channel makes the error NaN instead of being skipped
  }
  return e;
}

TableError measure_error(const Brdf& approx, const ErrorReference& reference) {
  std::vector<Rgb> values;
  values.reserve(reference.set->pairs.size());
  for (const auto& p : reference.set->pairs) values.push_back(approx.eval(p.wi, p.wo));
  return measure_error(values, reference);
}

TableError measure_error(std::span<const Rgb> approx, const ErrorReference& reference) {
  const DirectionSet& set = *reference.set;
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < set.pairs.size(); ++i) {
    float e = relative_error(approx[i], reference.values[i], reference.floors[i / set.per_incidence]);
    if (!std::isfinite(e)) e = 1e30f;  // a NaN from the table must count as the worst error, not vanish
    sum += static_cast<double>(e) * e;
    worst = std::max(worst, static_cast<double>(e));
  }
  return {std::sqrt(sum / static_cast<double>(set.pairs.size())), worst};
}

TableError validation_error(const Brdf& approx, const Brdf& source) {
  const DirectionSet set = validation_directions();
  return measure_error(approx, make_reference(source, set));
}

}  // namespace urushi
