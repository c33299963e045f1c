#include "core/raster/vertex_stage.h"

#include <algorithm>
#include <cmath>

namespace urushi {
namespace {

glm::vec4 clamp01(const glm::vec4& c) {
  return glm::clamp(c, glm::vec4(0.0f), glm::vec4(1.0f));
}

// OpenGL 1.3 §2.13.1, front face, no specular term, no colour material.
glm::vec4 light_vertex(const VertexProgram& program, const glm::vec3& eye, const glm::vec3& normal) {
  const Material& m = program.state.lighting.material;
  glm::vec3 colour = program.base_colour;
  for (const VertexProgram::LightTerms& light : program.lights) {
    glm::vec3 to_light = light.to_light;
    float attenuation = 1.0f;
    if (!light.directional) {
      const Light& l = program.state.lighting.lights[static_cast<std::size_t>(&light - program.lights.data())];
      to_light = light.to_light - eye;
      float d = glm::length(to_light);
      attenuation = 1.0f / (l.constant_attenuation + l.linear_attenuation * d + l.quadratic_attenuation * d * d);
      float length = glm::length(to_light);
      if (length > 0.0f) to_light /= length;
    }
    float n_dot_l = std::max(0.0f, glm::dot(normal, to_light));
    colour += attenuation * (light.ambient + n_dot_l * light.diffuse * glm::vec3(m.diffuse));
  }
  return {colour, m.diffuse.a};
}

// GL_SPHERE_MAP: reflect the unit eye vector about the normal, then map the reflection onto the sphere map's disc.
glm::vec2 sphere_map(const glm::vec3& eye, const glm::vec3& normal) {
  float length = glm::length(eye);
  glm::vec3 u = length > 0.0f ? eye / length : glm::vec3(0, 0, -1);
  glm::vec3 r = u - 2.0f * normal * glm::dot(normal, u);
  float m = 2.0f * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0f) * (r.z + 1.0f));
  if (!(m > 0.0f)) return {0.5f, 0.5f};
  return {r.x / m + 0.5f, r.y / m + 0.5f};
}

// GL_EYE_LINEAR: the plane's DP4 with the eye-space position, summed in the order of its components.
float eye_linear(const glm::vec4& plane, const glm::vec4& eye) {
  return plane.x * eye.x + plane.y * eye.y + plane.z * eye.z + plane.w * eye.w;
}

}  // namespace

VertexProgram::VertexProgram(const DrawState& s)
    : state(s),
      model_view_projection(s.projection * s.model_view),
      normal_matrix(glm::transpose(glm::inverse(glm::mat3(s.model_view)))) {
  bool texgen = false;
  bool eye_linear = false;
  for (const TextureUnit& unit : s.units) {
    texgen |= unit.texture && unit.texgen == TexGen::kSphereMap;
    eye_linear |= unit.texture && unit.texgen == TexGen::kEyeLinear;
  }
  needs_normal = s.lighting.enabled || texgen;
  needs_eye = needs_normal || eye_linear;
  const Material& m = s.lighting.material;
  base_colour = glm::vec3(m.emission) + glm::vec3(s.lighting.model_ambient) * glm::vec3(m.ambient);
  for (const Light& light : s.lighting.lights) {
    LightTerms t;
    t.directional = light.position.w == 0.0f;
    if (t.directional) {
      t.to_light = glm::vec3(light.position);
      float length = glm::length(t.to_light);
      if (length > 0.0f) t.to_light /= length;
    } else {
      t.to_light = glm::vec3(light.position) / light.position.w;
    }
    t.ambient = glm::vec3(light.ambient) * glm::vec3(m.ambient);
    t.diffuse = glm::vec3(light.diffuse);
    lights.push_back(t);
  }
}

void run_vertex_stage(const VertexProgram& program, const VertexArrays& in, std::size_t begin, std::size_t end,
                      ClipVertex* out) {
  const DrawState& state = program.state;
  const bool has_normals = !in.normals.empty();
  for (std::size_t i = begin; i < end; ++i) {
    ClipVertex& v = out[i];
    const glm::vec4 position(in.positions[i], 1.0f);
    v.clip = program.model_view_projection * position;
    glm::vec4 eye4(0.0f);
    glm::vec3 eye(0.0f), normal(0.0f, 0.0f, 1.0f);
    if (program.needs_eye) eye4 = state.model_view * position, eye = glm::vec3(eye4);
    if (program.needs_normal && has_normals) {
      normal = program.normal_matrix * in.normals[i];
      if (state.normalize) {
        float length = glm::length(normal);
        if (length > 0.0f) normal /= length;
      }
    }
    if (state.lighting.enabled)
      v.colour = light_vertex(program, eye, normal);
    else
      v.colour = in.colours.empty() ? state.colour : in.colours[i];
    if (state.clamp_vertex_colour) v.colour = clamp01(v.colour);
    bool sphere_done = false;  // units sharing sphere-map texgen share its coordinates
    glm::vec2 sphere{0.0f};
    for (int u = 0; u < kMaxTextureUnits; ++u) {
      const TextureUnit& unit = state.units[static_cast<std::size_t>(u)];
      if (!unit.texture) continue;
      if (unit.texgen == TexGen::kSphereMap) {
        if (!sphere_done) sphere = sphere_map(eye, normal), sphere_done = true;
        v.tex[u] = sphere;
      } else if (unit.texgen == TexGen::kEyeLinear) {
        v.tex[u] = {eye_linear(unit.eye_planes[0], eye4), eye_linear(unit.eye_planes[1], eye4)};
        v.rq = {eye_linear(unit.eye_planes[2], eye4), eye_linear(unit.eye_planes[3], eye4)};
      } else {
        v.tex[u] = in.uvs.empty() ? glm::vec2(0.0f) : in.uvs[i];
      }
    }
  }
}

}  // namespace urushi
