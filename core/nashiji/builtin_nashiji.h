// The built-in nashiji piece (issue 8): the lid of a box, 10 × 6 cm, with a nashiji ground of the default coat
// (three layers of gold and electrum flakes under a yellowish varnish) around a gold makie full moon on the
// ground, which the density map keeps clear of flakes — so nashiji and makie share the piece, as on real lids —
// with the lights and the camera it is shown with.
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <string_view>
#include <vector>

#include "core/nashiji/nashiji_tracer.h"

namespace urushi {

// What `urushi nashiji` and the kiosk trace: the flat panel, or — when `surfaces` is not empty — curved pieces
// (the panel is then unused), with the lights and the camera's orbit.
struct NashijiScene {
  NashijiPanel panel;
  std::vector<NashijiSurface> surfaces;
  std::vector<TraceLight> lights;  // room space, +y up
  glm::vec3 target{0.0f};          // the camera orbits this point
  float distance = 0.22f, pitch_deg = 55.0f, fov_deg = 30.0f;
};

NashijiScene builtin_nashiji_scene();

// The built-in curved pieces by name (builtin_nashiji_piece_names(): "lid" is the flat lid above, "natsume" a
// lathe-turned tea caddy 6.8 cm across and 7.2 cm tall — core/geometry's make_natsume — in the default coat's
// three layers at the lid's density, with a gold makie moon on the top, where the chart's pole is, kept clear of
// flakes by the density map). Errors name the valid pieces.
Result<NashijiScene> builtin_nashiji_piece(std::string_view name);
std::span<const std::string_view> builtin_nashiji_piece_names();

// The tracer of a scene: the panel's, or the curved pieces'.
Result<std::unique_ptr<NashijiTracer>> make_nashiji_tracer(const NashijiScene& scene, const NashijiOptions& options,
                                                           ThreadPool& pool);

// The camera of the scene at a pose: orbiting the target by yaw (about +y) and pitch, at `distance`.
glm::mat4 nashiji_view(const NashijiScene& scene, float yaw_deg, float pitch_deg, float distance);

}  // namespace urushi
