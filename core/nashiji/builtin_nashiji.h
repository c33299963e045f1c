// The built-in nashiji piece (issue 8): the lid of a box, 10 × 6 cm, with a nashiji ground of the default coat
// (three layers of gold and electrum flakes under a yellowish varnish) around a gold makie full moon on the
// ground, which the density map keeps clear of flakes — so nashiji and makie share the piece, as on real lids —
// with the lights and the camera it is shown with.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/nashiji/nashiji_tracer.h"

namespace urushi {

struct NashijiScene {
  NashijiPanel panel;
  std::vector<TraceLight> lights;  // room space, +y up
  glm::vec3 target{0.0f};          // the camera orbits this point
  float distance = 0.22f, pitch_deg = 55.0f, fov_deg = 30.0f;
};

NashijiScene builtin_nashiji_scene();

// The camera of the scene at a pose: orbiting the target by yaw (about +y) and pitch, at `distance`.
glm::mat4 nashiji_view(const NashijiScene& scene, float yaw_deg, float pitch_deg, float distance);

}  // namespace urushi
