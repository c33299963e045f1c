// What an exhibit looks like from a pose, as the kiosk, `urushi trace`/`fidelity` and the benchmarks draw it:
// the pieces as the renderer takes them (textures decoded to linear reflectance, the built-in makie pattern
// made and decomposed once), the lights in eye space for a pose, the camera for a pose, and the interaction
// settings the exhibit's timings and limits give.
//
// How a pose becomes a view. The visitor turns the *piece* (a turntable: yaw about the vertical axis through the
// camera's target), raises or lowers the *camera* (pitch, an orbit about the target) and zooms (distance).
// Lights fixed in the room therefore stay put relative to the camera while the piece turns — the sphere maps
// keep until the pitch or the light gesture changes — and the gold's highlights travel over the turning
// surface, which is the flip-flop a visitor should see. The light gesture turns the room's lights about the
// vertical (light yaw) and tilts them towards or away from the viewer (light pitch).
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/exhibit/load.h"
#include "core/interaction/settings.h"
#include "core/raster/texture.h"
#include "core/raytrace/makie_tracer.h"
#include "core/render/exhibit_renderer.h"
#include "core/render/room_light.h"
#include "core/room/environment_map.h"

namespace urushi {

struct SceneView {
  glm::mat4 view{1.0f}, projection{1.0f};
};

class ExhibitScene {
 public:
  // Decodes the textures (errors name the exhibit and the piece), makes the built-in pattern if a piece uses it,
  // and reads the environment (errors name its file) and cuts it into the kiosk's lights.
  static Result<std::unique_ptr<ExhibitScene>> make(LoadedExhibit loaded, ThreadPool& pool);

  const Exhibit& exhibit() const { return loaded_.exhibit; }
  InteractionSettings interaction_settings() const;
  ClearCoat coat() const;
  RenderLook look() const;
  // The same with the room's light (room_light.h) as the pose and view see it; look() when there is none.
  RenderLook look(const Pose& pose, const SceneView& view) const;
  // The exhibit's environment (core/room), or nullptr.
  const EnvironmentMap* environment() const { return environment_.get(); }

  SceneView view(const Pose& pose, int width, int height) const;
  // The pieces, turned by the pose's yaw about the target's vertical axis.
  std::vector<RenderPiece> pieces(const Pose& pose) const;
  // Every light in eye space: room lights through the view (and the light gesture), camera lights as given.
  std::vector<SphereLight> lights(const Pose& pose, const SceneView& view) const;
  // The same pieces, lights and coat for the ray tracer (core/raytrace/makie_tracer.h), in room space: the
  // lights where they really are — point lights at their positions, with their falloff at each point lit —
  // not made distant as the sphere maps need them. The textures are the kiosk's own.
  MakieScene trace_scene(const Pose& pose, const SceneView& view) const;

 private:
  explicit ExhibitScene(LoadedExhibit loaded) : loaded_(std::move(loaded)) {}
  LoadedExhibit loaded_;
  std::vector<std::shared_ptr<const Texture>> textures_;   // per piece
  std::vector<bool> closed_;                               // per piece: is_closed(mesh), for back-face culling
  std::vector<Bounds> bounds_;                             // per piece: its mesh's, to draw the nearest first
  std::vector<std::shared_ptr<const Mesh>> mirror_faces_;  // per piece: a mirror's face (LoadedPiece::mirror)
  std::vector<glm::vec4> mirror_planes_;                   // per piece: its plane in the mesh's own space
  std::shared_ptr<const EnvironmentMap> environment_;      // the room's light, if the exhibit has one
  RoomLightCut room_cut_;                                  // it, as the kiosk's lights, in the room's frame
  std::shared_ptr<const CoatRoom> coat_room_;              // it, as the coat reflects it
};

}  // namespace urushi
