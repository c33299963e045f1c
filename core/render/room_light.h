// The room's light in the kiosk's frame (issue 21, item 5): the exhibit's environment (core/room) as distant
// lights, kept apart from the exhibit's own lamps so that each lamp's share stays its own (a shadow masks one
// lamp, not the room).
//
// The sphere maps hold the radiance for any distant illumination (paper §3.2), so the environment reaches the
// metal and the coat through them, as the median cut's many lights (`glossy`): the maps are remade only when the
// room turns relative to the camera (the camera's pitch, the light gesture), not when the piece turns. The
// urushi's Gouraud lighting has eight lights (GL 1.x's GL_MAX_LIGHTS); what the lamps leave free carries the
// same environment cut into that many regions (`diffuse`), which keeps its irradiance on every normal close
// (a region's light gives exactly its irradiance to a surface facing it); with no light free, the mean
// irradiance over all normals becomes ambient.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/room/median_cut.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// How many lights the environment becomes in the sphere maps: docs/fidelity.md, "Room light", measures 16 to 128.
inline constexpr int kRoomGlossyLights = 64;
inline constexpr int kFixedFunctionLights = 8;  // GL_MAX_LIGHTS

// Eye space, ready for ExhibitRenderer (RenderLook::room).
struct RoomLight {
  std::vector<SphereLight> glossy;   // added to the lamps in the sphere maps
  std::vector<SphereLight> diffuse;  // added to the lamps in the Gouraud lighting
  glm::vec3 ambient{0.0f};           // irradiance added to every urushi texel, when no light was free
  bool empty() const { return glossy.empty() && diffuse.empty() && ambient == glm::vec3(0.0f); }
};

// The environment cut once, in the room's frame.
struct RoomLightCut {
  std::vector<DistantLight> glossy, diffuse;
  glm::vec3 ambient{0.0f};
};

// `lamps`: how many Gouraud lights the exhibit uses itself.
RoomLightCut cut_room_light(const EnvironmentMap& map, int lamps, int glossy_lights = kRoomGlossyLights);

// Into eye space: `to_eye` the view's rotation, `turn` the light gesture's turn of the room.
RoomLight room_light_in_eye(const RoomLightCut& cut, const glm::mat3& to_eye, const glm::mat3& turn);

}  // namespace urushi
