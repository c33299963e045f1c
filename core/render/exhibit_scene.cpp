#include "core/render/exhibit_scene.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "core/demo/demo_assets.h"
#include "core/image/colour.h"
#include "core/render/planar_reflection.h"

namespace urushi {
namespace {

glm::vec3 orbit_eye(const Camera& camera, double pitch_deg, double distance) {
  const float yaw = glm::radians(camera.home_yaw_deg), pitch = glm::radians(static_cast<float>(pitch_deg));
  const glm::vec3 towards(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  return camera.target + static_cast<float>(distance) * towards;
}

// The light gesture's turn of the room's lights: about the room's vertical, then about the horizontal axis
// across the viewer's line of sight.
glm::mat3 light_offset(const Pose& pose, const Camera& camera) {
  const glm::mat4 yaw = glm::rotate(glm::mat4(1.0f), glm::radians(static_cast<float>(pose.light_yaw)), {0, 1, 0});
  const float home = glm::radians(camera.home_yaw_deg);
  const glm::vec3 across(std::cos(home), 0.0f, -std::sin(home));
  const glm::mat4 pitch = glm::rotate(glm::mat4(1.0f), glm::radians(static_cast<float>(-pose.light_pitch)), across);
  return glm::mat3(pitch * yaw);
}

Key chord_key(const std::string& key, int& code) {
  code = 0;
  if (key == "q") return Key::kQ;
  if (key == "escape") return Key::kEscape;
  // Other letters, digits and function keys arrive as kOther with the platform's code: GLFW's codes are the
  // ASCII capitals and digits, and 290 + n for F(n+1).
  if (key.size() == 1 && key[0] >= 'a' && key[0] <= 'z')
    code = key[0] - 'a' + 'A';
  else if (key.size() == 1 && key[0] >= '0' && key[0] <= '9')
    code = key[0];
  else if (key.size() >= 2 && key[0] == 'f')
    code = 289 + std::stoi(key.substr(1));
  return Key::kOther;
}

}  // namespace

Result<std::unique_ptr<ExhibitScene>> ExhibitScene::make(LoadedExhibit loaded, ThreadPool& pool) {
  std::unique_ptr<ExhibitScene> scene(new ExhibitScene(std::move(loaded)));
  std::shared_ptr<const Texture> builtin;
  std::map<const ImageRgba8*, std::shared_ptr<const Texture>> decoded;
  const Exhibit& e = scene->loaded_.exhibit;
  for (std::size_t i = 0; i < scene->loaded_.pieces.size(); ++i) {
    const LoadedPiece& piece = scene->loaded_.pieces[i];
    const std::string where = e.source.string() + ": pieces[" + std::to_string(i) + "].texture";
    std::shared_ptr<const Texture> texture;
    if (piece.builtin_texture) {
      if (!builtin) {
        auto t = Texture::from_image(to_rgba8(make_demo_makie_residual(kBuiltinMakieTextureSize, pool)), true, where);
        if (!t) return t.error();
        builtin = std::make_shared<const Texture>(std::move(*t));
      }
      texture = builtin;
    } else if (piece.texture) {
      auto& slot = decoded[piece.texture.get()];
      if (!slot) {
        // The file's RGB is sRGB (the makie texture's residual), its alpha the metal fraction, linear. Held as
        // linear 8-bit, which the rasterizer filters with its fixed-point path at a third of the float path's
        // cost; the dark urushi lose precision there (roiro black, ρ ≈ 0.01, is code 2–3), but a residual is
        // nearly uniform over each urushi patch, so it shifts a patch's brightness by a code at most and draws no
        // bands.
        auto t = Texture::from_image(to_rgba8(to_linear(*piece.texture)), true, where);
        if (!t) return t.error();
        slot = std::make_shared<const Texture>(std::move(*t));
      }
      texture = slot;
    } else {  // plain urushi, no metal
      const glm::vec3 c = e.pieces[i].urushi;
      auto t = Texture::from_image(to_rgba8(ImageRgbaF(4, 4, RgbaF{c.r, c.g, c.b, 0.0f})), true, where);
      if (!t) return t.error();
      texture = std::make_shared<const Texture>(std::move(*t));
    }
    scene->textures_.push_back(texture);
    scene->closed_.push_back(is_closed(*piece.mesh));
    scene->bounds_.push_back(bounds(*piece.mesh));
    std::shared_ptr<const Mesh> face;
    glm::vec4 plane(0.0f);
    if (piece.mirror) {
      // The face was found in room space (load.cpp); the renderer draws it with the piece's model, turned.
      plane = transform_plane(glm::inverse(piece.model), plane_of(piece.mirror->normal, piece.mirror->offset));
      const Bounds box = scene->bounds_.back();
      // flat_region.h's grouping tolerance: 1e-5 of the mesh's size.
      face = std::make_shared<const Mesh>(face_on_plane(*piece.mesh, plane, 1e-5f * glm::length(box.max - box.min)));
    }
    scene->mirror_faces_.push_back(face);
    scene->mirror_planes_.push_back(plane);
  }
  if (const Environment& env = e.environment; !env.file.empty()) {
    auto map = load_environment(env.file, env.rotation_deg, env.intensity);
    if (!map) return map.error();
    scene->environment_ = std::make_shared<const EnvironmentMap>(std::move(*map));
    scene->room_cut_ = cut_room_light(*scene->environment_, static_cast<int>(e.lights.size()));
    if (e.coat.strength > 0.0f)
      scene->coat_room_ = std::make_shared<const CoatRoom>(*scene->environment_, scene->coat(), pool);
  }
  return scene;
}

InteractionSettings ExhibitScene::interaction_settings() const {
  const Exhibit& e = loaded_.exhibit;
  InteractionSettings s;
  s.home = Pose{0.0, e.camera.home_pitch_deg, e.camera.home_distance, 0.0, 0.0};
  // The exhibit's yaw limits are the camera's azimuths; the visitor turns the piece instead, relative to home.
  const glm::vec2 yaw = e.camera.yaw_limits_deg;
  s.limits.yaw_limited = yaw.y - yaw.x < 360.0f;
  s.limits.min_yaw = std::min(0.0, static_cast<double>(e.camera.home_yaw_deg - yaw.y));
  s.limits.max_yaw = std::max(0.0, static_cast<double>(e.camera.home_yaw_deg - yaw.x));
  s.limits.min_pitch = e.camera.pitch_limits_deg.x;
  s.limits.max_pitch = e.camera.pitch_limits_deg.y;
  s.limits.min_distance = e.camera.distance_limits.x;
  s.limits.max_distance = e.camera.distance_limits.y;
  s.attract_speed_deg_s = e.attract.turntable_speed_deg_s;
  s.spin_ease_in_s = e.attract.spin_ramp_s;
  s.resume_delay_s = e.attract.resume_delay_s;
  s.idle_timeout_s = e.attract.idle_timeout_s;
  s.return_duration_s = e.attract.return_duration_s;
  const KeyChord& q = e.kiosk.quit;
  s.quit.key = chord_key(q.key, s.quit.code);
  s.quit.modifiers =
      (q.control ? kControl : 0u) | (q.alt ? kAlt : 0u) | (q.shift ? kShift : 0u) | (q.super ? kSuper : 0u);
  return s;
}

ClearCoat ExhibitScene::coat() const {
  const Coat& c = loaded_.exhibit.coat;
  ClearCoat layer;
  layer.ior = c.ior;
  layer.strength = c.strength;
  layer.tint = c.tint;
  return layer;
}

RenderLook ExhibitScene::look() const {
  const Exhibit& e = loaded_.exhibit;
  RenderLook look;
  look.background = {e.background.r, e.background.g, e.background.b, 1.0f};
  const ToneCurve curve = e.tone_mapping == ToneMapping::kAces       ? ToneCurve::kAces
                          : e.tone_mapping == ToneMapping::kReinhard ? ToneCurve::kReinhard
                                                                     : ToneCurve::kClamp;
  look.tone = ToneMapper(e.exposure_ev, curve);
  look.quality.samples = e.quality.samples;
  look.quality.anisotropy = e.quality.anisotropy;
  look.quality.shadows = e.quality.shadows;
  look.quality.shadow_map_size = e.quality.shadow_map_size;
  look.quality.coat_transmittance = e.quality.coat_transmittance;
  look.quality.shadow_every_light = e.quality.shadow_every_light;
  look.quality.shadow_min_share = e.quality.shadow_min_share;
  look.quality.reflections = e.quality.reflections;
  return look;
}

RenderLook ExhibitScene::look(const Pose& pose, const SceneView& view) const {
  RenderLook l = look();
  // The light gesture moves the exhibit's lamps, not the room around them (docs/exhibit.md, "environment").
  (void)pose;
  if (environment_) {
    l.room = room_light_in_eye(room_cut_, glm::mat3(view.view), glm::mat3(1.0f));
    l.room.coat = coat_room_;
    l.room.eye_to_room = glm::transpose(glm::mat3(view.view));
  }
  return l;
}

SceneView ExhibitScene::view(const Pose& pose, int width, int height) const {
  const Camera& camera = loaded_.exhibit.camera;
  SceneView v;
  const glm::vec3 eye = orbit_eye(camera, pose.pitch, pose.distance);
  v.view = glm::lookAt(eye, camera.target, glm::vec3(0, 1, 0));
  // Near and far around the pieces: the exhibit stands within a couple of metres of the target.
  const float distance = static_cast<float>(pose.distance);
  v.projection = glm::perspective(glm::radians(camera.fov_deg), static_cast<float>(width) / static_cast<float>(height),
                                  std::max(0.01f, distance * 0.2f), distance * 4.0f + 2.0f);
  return v;
}

std::vector<RenderPiece> ExhibitScene::pieces(const Pose& pose) const {
  const glm::vec3 target = loaded_.exhibit.camera.target;
  const glm::mat4 turn = glm::translate(glm::mat4(1.0f), glm::vec3(target.x, 0, target.z)) *
                         glm::rotate(glm::mat4(1.0f), glm::radians(static_cast<float>(pose.yaw)), {0, 1, 0}) *
                         glm::translate(glm::mat4(1.0f), glm::vec3(-target.x, 0, -target.z));
  std::vector<RenderPiece> out;
  for (std::size_t i = 0; i < loaded_.pieces.size(); ++i) {
    const LoadedPiece& p = loaded_.pieces[i];
    const bool metal = p.builtin_texture || p.texture;
    out.push_back({p.mesh.get(), textures_[i].get(), metal ? p.brdf.get() : nullptr, turn * p.model, closed_[i],
                   bounds_[i], mirror_faces_[i].get(), mirror_planes_[i]});
  }
  return out;
}

std::vector<SphereLight> ExhibitScene::lights(const Pose& pose, const SceneView& view) const {
  const Exhibit& e = loaded_.exhibit;
  const glm::mat3 to_eye(view.view);
  const glm::mat3 offset = light_offset(pose, e.camera);
  std::vector<SphereLight> out;
  for (const ExhibitLight& l : e.lights) {
    const bool room = l.frame == ExhibitLight::Frame::kRoom;
    SphereLight s;
    s.kind = SphereLight::Kind::kDirectional;  // distant: the piece is small against the light's distance
    s.colour = l.colour;
    s.intensity = l.intensity;
    glm::vec3 towards = l.direction;
    if (l.kind == ExhibitLight::Kind::kPoint) {
      // A distant point light: its direction from the target, its falloff at the target's distance.
      // (The camera looks at the target from pose.distance: in eye space it is exactly (0, 0, −distance).)
      const glm::vec3 target = room ? e.camera.target : glm::vec3(0.0f, 0.0f, -static_cast<float>(pose.distance));
      towards = l.position - target;
      const float d = glm::length(towards);
      s.intensity = l.intensity / (l.falloff.x + l.falloff.y * d + l.falloff.z * d * d);
    }
    towards = glm::normalize(room ? to_eye * (offset * towards) : towards);
    s.direction = towards;
    out.push_back(s);
  }
  return out;
}

MakieScene ExhibitScene::trace_scene(const Pose& pose, const SceneView& view) const {
  const Exhibit& e = loaded_.exhibit;
  MakieScene scene;
  for (const RenderPiece& p : pieces(pose))
    scene.pieces.push_back({p.mesh, p.model, p.residual, p.metal, p.mirror_face != nullptr});
  const glm::mat4 eye_to_room = glm::inverse(view.view);
  const glm::mat3 offset = light_offset(pose, e.camera);
  for (const ExhibitLight& l : e.lights) {
    const bool room = l.frame == ExhibitLight::Frame::kRoom;
    TraceLight t;
    t.irradiance = l.colour * l.intensity;
    t.falloff = l.falloff;
    if (l.kind == ExhibitLight::Kind::kPoint) {
      t.kind = TraceLight::Kind::kPoint;
      t.position = room ? e.camera.target + offset * (l.position - e.camera.target)
                        : glm::vec3(eye_to_room * glm::vec4(l.position, 1.0f));
    } else {
      t.direction = glm::normalize(room ? offset * l.direction : glm::mat3(eye_to_room) * l.direction);
    }
    scene.lights.push_back(t);
  }
  scene.coat = coat();
  const RenderLook l = look();
  scene.ambient = l.ambient;
  scene.background = l.background;
  scene.light_origin = e.camera.target;
  scene.environment = environment_.get();
  scene.environment_turn = glm::mat3(1.0f);  // as look(): the light gesture leaves the room where it is
  return scene;
}

}  // namespace urushi
