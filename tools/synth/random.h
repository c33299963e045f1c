// The synthetic camera's noise and the makie item's sprinkles come from a counter-based generator: every random
// number is a pure function of (seed, stream, index), so any pixel can be drawn by any thread in any order and the
// fixtures are bit-identical at every thread count and on every standard library. (std::normal_distribution is
// not specified bit for bit, so two libraries give two different fixtures; we do not use it.)
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace urushi::synth {

// splitmix64's finaliser (Steele, Lea & Flood 2014): a bijection on 64 bits with full avalanche, good enough
// for noise and placement; it is not a cryptographic hash.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The key of one random draw: (seed, stream, index) hashed in sequence, so streams never overlap by accident.
constexpr std::uint64_t random_key(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return mix64(mix64(mix64(seed) ^ stream) ^ index);
}

// Uniform in (0, 1): the top 53 bits, offset by half a step so that 0 never occurs (Box–Muller takes a log).
inline double uniform_open(std::uint64_t key) {
  return (static_cast<double>(key >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// A standard normal deviate by Box–Muller from two uniforms derived from one key. Only std::log, std::sqrt and
// std::cos are involved: the same C library gives the same values on every run and thread count. (Another libm
// may differ in the last ulp, which moves an 8-bit code only when it sits on a rounding boundary.)
inline double standard_normal(std::uint64_t key) {
  const double u1 = uniform_open(mix64(key ^ 0x5851f42d4c957f2dull));
  const double u2 = uniform_open(mix64(key ^ 0x14057b7ef767814full));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace urushi::synth
