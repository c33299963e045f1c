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
#include <memory>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/brdf/clear_coat.h"
#include "core/room/median_cut.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// How many lights the environment becomes in the sphere maps: docs/fidelity.md, "Room light", measures 16 to 128.
inline constexpr int kRoomGlossyLights = 64;
inline constexpr int kFixedFunctionLights = 8;  // GL_MAX_LIGHTS

// The coat's reflection of the room, by the split sum (Karis 2013): the coat is a near mirror (GGX α ≈ 0.06), so
// its sphere-map texel with normal n reflects the room around r = reflect(−v, n) blurred by its lobe, times the
// coat's directional albedo at n·v: L(n) ≈ L̃(r) · A(n·v). L̃ is the environment convolved once with the lobe
// (D(h) · cos about r, h between r and ω) on a 128×64 panorama, A a table over n·v from the coat's own BRDF. Made
// once per exhibit; a map then costs one look-up a texel, where the median cut's lights left the room's light as
// spots wherever the lobe is narrower than their spacing (the tray's mirror, docs/fidelity.md "Room light").
class CoatRoom {
 public:
  CoatRoom(const EnvironmentMap& map, const ClearCoat& coat, ThreadPool& pool);
  // The coat's radiance at sphere-map normal n (eye space, v = +z); `eye_to_room` the view's rotation inverted.
  glm::vec3 radiance(const glm::vec3& n, const glm::mat3& eye_to_room) const;
  // The whole map, rows bottom-up as a Framebuffer holds them, the rim extended.
  void render(std::span<RgbaF> pixels, int size, const glm::mat3& eye_to_room, ThreadPool& pool) const;

 private:
  glm::vec3 blurred(const glm::vec3& room_direction) const;
  static constexpr int kWidth = 128, kHeight = 64, kAlbedoSteps = 64;
  std::vector<glm::vec3> blurred_;  // kWidth × kHeight, rows top (+y) down, in the map's own frame
  std::vector<float> albedo_;       // A(μ) at μ = (i + ½)/kAlbedoSteps
  const EnvironmentMap* map_;       // for its rotation only
};

// Eye space, ready for ExhibitRenderer (RenderLook::room).
struct RoomLight {
  std::vector<SphereLight> glossy;       // added to the lamps in the sphere maps
  std::vector<SphereLight> diffuse;      // added to the lamps in the Gouraud lighting
  glm::vec3 ambient{0.0f};               // irradiance added to every urushi texel, when no light was free
  std::shared_ptr<const CoatRoom> coat;  // the coat's share, by the split sum; nullptr: by the glossy lights
  glm::mat3 eye_to_room{1.0f};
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
