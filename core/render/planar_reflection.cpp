#include "core/render/planar_reflection.h"

#include <algorithm>
#include <cmath>

#include "core/brdf/clear_coat.h"

namespace urushi {

glm::vec4 plane_of(const glm::vec3& normal, float offset) {
  return {normal, -offset};
}

glm::vec4 transform_plane(const glm::mat4& m, const glm::vec4& plane) {
  // A plane is a covector: q on it after m when dot(plane, m⁻¹·q) = 0, i.e. the plane m⁻ᵀ·plane.
  glm::vec4 out = glm::transpose(glm::inverse(m)) * plane;
  const float length = glm::length(glm::vec3(out));
  return length > 0.0f ? out / length : out;
}

glm::mat4 reflection_matrix(const glm::vec4& plane) {
  const glm::vec3 n(plane);
  const float d = plane.w;
  glm::mat4 r(1.0f);
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) r[c][row] -= 2.0f * n[row] * n[c];
  r[3] = glm::vec4(-2.0f * d * n, 1.0f);  // p − 2(n·p + d)n
  return r;
}

Mesh face_on_plane(const Mesh& mesh, const glm::vec4& plane, float tolerance) {
  Mesh face;
  face.positions = mesh.positions;
  face.normals = mesh.normals;
  face.uvs = mesh.uvs;
  const glm::vec3 n(plane);
  const auto on = [&](std::uint32_t i) { return std::abs(glm::dot(n, mesh.positions[i]) + plane.w) <= tolerance; };
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    if (on(t.x) && on(t.y) && on(t.z) && glm::dot(glm::cross(b - a, c - a), n) > 0.0f) face.triangles.push_back(t);
  }
  return face;
}

std::optional<MirrorView> mirror_view(const glm::mat4& model_view, const glm::vec4& plane, float margin) {
  MirrorView v;
  v.plane = transform_plane(model_view, plane);
  // The eye is the origin of eye space: its signed distance is the plane's d.
  if (!(v.plane.w > 0.0f)) return std::nullopt;
  v.reflect = reflection_matrix(v.plane);
  v.clip = -v.plane - glm::vec4(0, 0, 0, margin);  // −(n·p + d) − margin ≥ 0: beneath the face by the margin
  return v;
}

std::vector<SphereLight> mirrored_lights(std::span<const SphereLight> lights, const glm::mat4& reflect) {
  const glm::mat3 turn(reflect);
  std::vector<SphereLight> out(lights.begin(), lights.end());
  for (SphereLight& l : out) {
    l.direction = turn * l.direction;
    l.position = glm::vec3(reflect * glm::vec4(l.position, 1.0f));
  }
  return out;
}

RoomLight mirrored_room(const RoomLight& room, const glm::mat4& reflect) {
  RoomLight out = room;
  out.glossy = mirrored_lights(room.glossy, reflect);
  out.diffuse = mirrored_lights(room.diffuse, reflect);
  // A direction of the mirrored scene's eye space is the real room's in the mirrored direction.
  out.eye_to_room = room.eye_to_room * glm::mat3(reflect);
  return out;
}

void mirror_weights(const Mesh& face, const glm::mat4& model_view, const glm::vec4& plane, float ior, float strength,
                    std::vector<glm::vec4>& out) {
  const glm::vec3 n(plane);
  out.assign(face.positions.size(), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  // Only the face's own vertices are drawn; the others keep alpha 1 (no weight) and are never read.
  for (const glm::uvec3& t : face.triangles)
    for (std::uint32_t i : {t.x, t.y, t.z}) {
      const glm::vec3 eye = glm::vec3(model_view * glm::vec4(face.positions[i], 1.0f));
      const float length = glm::length(eye);
      const float n_v = length > 0.0f ? std::clamp(-glm::dot(n, eye) / length, 0.0f, 1.0f) : 1.0f;
      out[i].a = 1.0f - strength * coat_reflectance(ior, n_v);
    }
}

}  // namespace urushi
