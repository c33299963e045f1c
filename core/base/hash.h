// A small, well-mixed integer hash of a 2-D position, for procedural patterns that must come out the same on
// every machine (the gold grains of the demo makie texture, the noise of the conformance textures).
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

}  // namespace urushi
