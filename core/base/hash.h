// Small, well-mixed integer hashes that come out the same on every machine: of a 2-D position, for procedural
// patterns (the gold grains of the demo makie texture, the noise of the conformance textures), and a 64-bit
// finaliser for keys that need more bits (the nashiji flakes' generator and its thinning on curved pieces).
#pragma once

#include <cstdint>

namespace urushi {

inline std::uint32_t hash2(std::uint32_t x, std::uint32_t y) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u;
  h ^= h >> 13;
  h *= 0x85ebca6bu;
  h ^= h >> 16;
  return h;
}

// MurmurHash3's fmix64 finaliser (Appleby): every input bit reaches every output bit.
inline std::uint64_t mix64(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace urushi
