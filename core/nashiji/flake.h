// One metal flake of nashiji (paper §2.2, §5): an explicit superquadric — a superellipsoid (Barr 1981), the
// paper's "implicit superquadric functions" — lying in the lacquer at some depth, tilted a little from the
// surface, made of gold, silver or the gold–silver alloy with "a faint bluish green tinge".
//
// Frames. Flakes live in the coat's slab frame: x and y along the surface (metres), z the height above the dark
// urushi ground (0 at the ground, the coat's thickness at the top surface). A flake's own frame has its
// platelet in the x–y plane and its normal along z; `orientation` turns the flake frame into the slab frame.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace urushi {

// The superellipsoid |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1 in the flake frame: e2 shapes the
// outline in the platelet's plane (1: an ellipse, → 0: a rectangle with sharp corners), e1 the profile across
// it (→ 0: flat faces with sharp edges, as a beaten flake has). All flakes of a layer share the exponents.
struct FlakeShape {
  float e1 = 0.2f;
  float e2 = 0.6f;
};

enum class Alloy : std::uint8_t { kGold, kSilver, kElectrum };

struct Flake {
  glm::vec3 centre{0.0f};                    // slab frame, metres
  glm::quat orientation{1, 0, 0, 0};         // flake frame → slab frame
  glm::vec3 half_axes{1e-4f, 1e-4f, 2e-6f};  // a, b in the platelet's plane, c ≪ a across it, metres
  Alloy alloy = Alloy::kGold;
  std::uint8_t layer = 0;  // index into the coat's layers, bottom first
};

}  // namespace urushi
