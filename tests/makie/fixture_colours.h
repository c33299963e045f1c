// The truth behind fixtures/decompose (written by make_fixtures.cpp, read by makie_cli_test.cpp): linear RGB
// colours of the synthetic item, and where its fully gilded disc and bare red strip are.
#pragma once

#include <glm/glm.hpp>

namespace urushi::testing {

inline constexpr int kFixtureWidth = 96, kFixtureHeight = 64;
inline const glm::vec3 kFixtureRed{0.42f, 0.05f, 0.02f};
inline const glm::vec3 kFixtureGreen{0.04f, 0.22f, 0.03f};
inline const glm::vec3 kFixtureWhite{0.55f, 0.53f, 0.48f};
inline const glm::vec3 kFixtureGold{0.85f, 0.62f, 0.22f};
// Inside the gilded disc (p = 1) and inside the bare red strip (p = 0, patch 1), as X,Y,W,H.
inline constexpr const char* kFixtureGoldRect = "64,41,10,8";
inline constexpr const char* kFixtureRedRect = "0,10,7,40";

}  // namespace urushi::testing
