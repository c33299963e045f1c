// The vertex stage of the fixed-function pipeline: model-view and projection transforms, the normal matrix and
// GL_NORMALIZE, per-vertex lighting (the Gouraud colour) and sphere-map texture coordinate generation
// and eye-linear texgen (docs/fixed_function.md §6, §7, §18). Each vertex is independent, so ranges run on any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/raster/state.h"

namespace urushi {

// What a draw reads per vertex: positions and the triangles are required; normals are needed for lighting and
// sphere-map texgen; uvs feed units without texgen; colours (glColorPointer) replace the current colour when
// lighting is off. Spans that are empty are absent.
struct VertexArrays {
  std::span<const glm::vec3> positions;
  std::span<const glm::vec3> normals;
  std::span<const glm::vec2> uvs;
  std::span<const glm::vec4> colours;
  std::span<const glm::uvec3> triangles;
};

// A vertex in window coordinates: float position, window z, 1/w, and the position snapped to fixed point
// (setup.h); then the values whose planes setup makes — window z, 1/w and each attribute the draw reads times
// 1/w — in AttributeLayout's order, so that setup finds them in vectors of four, worked out once per vertex
// rather than once per triangle using it.
inline constexpr int kMaxPlaneValues = 16;  // ≥ 1 + AttributeLayout's largest plane_count, a multiple of 4
struct WindowVertex {
  float x, y, z, oow;
  std::int32_t fx, fy;
  alignas(16) float plane_values[kMaxPlaneValues];
};

struct ClipVertex {
  glm::vec4 clip;
  unsigned clip_codes;  // planes this vertex is outside of (setup.h); set after the vertex stage
  WindowVertex window;  // valid when the vertex is inside the view volume (setup.h, project_vertex)
  glm::vec4 colour;
  glm::vec2 tex[kMaxTextureUnits];
  glm::vec2 rq;  // r and q of the draw's eye-linear unit (at most one; AttributeLayout::projective_unit)
};

// Per-draw constants of the vertex stage. Per light, what does not depend on the vertex is worked out once —
// a directional light's unit vector and the ambient product — with exactly the arithmetic the per-vertex
// formula would do, so the colours keep their bits.
struct VertexProgram {
  explicit VertexProgram(const DrawState& state);
  const DrawState& state;
  glm::mat4 model_view_projection;
  glm::mat3 normal_matrix;
  bool needs_eye;     // lighting or texgen reads the eye-space position
  bool needs_normal;  // lighting or texgen reads the eye-space normal
  struct LightTerms {
    bool directional;
    glm::vec3 to_light;  // directional: normalised; point: the position (divided by w)
    glm::vec3 ambient;   // light ambient × material ambient
    glm::vec3 diffuse;   // light diffuse (the material's is applied after n·l, in GL's order)
  };
  std::vector<LightTerms> lights;
  glm::vec3 base_colour;  // emission + model ambient × material ambient
};

void run_vertex_stage(const VertexProgram& program, const VertexArrays& in, std::size_t begin, std::size_t end,
                      ClipVertex* out);

}  // namespace urushi
