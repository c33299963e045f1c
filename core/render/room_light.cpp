#include "core/render/room_light.h"

#include <algorithm>

namespace urushi {
namespace {

SphereLight as_sphere_light(const DistantLight& l, const glm::mat3& to_eye, const glm::mat3& turn) {
  SphereLight s;
  s.kind = SphereLight::Kind::kDirectional;
  s.direction = glm::normalize(to_eye * (turn * l.direction));
  const float peak = std::max({l.irradiance.r, l.irradiance.g, l.irradiance.b});
  s.intensity = peak;
  s.colour = l.irradiance / peak;
  return s;
}

}  // namespace

RoomLightCut cut_room_light(const EnvironmentMap& map, int lamps, int glossy_lights) {
  RoomLightCut cut;
  cut.glossy = median_cut(map, glossy_lights);
  const int free = kFixedFunctionLights - lamps;
  if (free > 0) {
    cut.diffuse = median_cut(map, free);
  } else {
    // The mean of max(cos θ, 0) over the sphere of normals is 1/4: the mean irradiance is a quarter of Σ L dω.
    for (const DistantLight& l : cut.glossy) cut.ambient += 0.25f * l.irradiance;
  }
  return cut;
}

RoomLight room_light_in_eye(const RoomLightCut& cut, const glm::mat3& to_eye, const glm::mat3& turn) {
  RoomLight out;
  for (const DistantLight& l : cut.glossy) out.glossy.push_back(as_sphere_light(l, to_eye, turn));
  for (const DistantLight& l : cut.diffuse) out.diffuse.push_back(as_sphere_light(l, to_eye, turn));
  out.ambient = cut.ambient;
  return out;
}

}  // namespace urushi
