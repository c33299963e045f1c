// The triangle mesh every other module consumes. A Mesh is indexed with ONE index per vertex shared by
// position, normal and uv, because that is what the rasterizer interpolates directly: a corner where the
// normal or the uv jumps (a crease, a texture seam) is simply two vertices at the same position. Front faces
// are counter-clockwise seen from outside. UVs follow OpenGL: v = 0 is the BOTTOM row of a texture image.
// Distances are metres throughout urushi; the shapes stand on y = 0 with +y up.
//
// The helpers are the few operations callers kept rewriting: smooth normals, bounds, validation of meshes
// that came from outside, placing a mesh in a scene and merging meshes. validate() is the gate for anything
// not built by urushi itself; the other helpers assume a valid mesh.
#pragma once

#include <cstddef>
#include <glm/glm.hpp>
#include <string_view>
#include <vector>

#include "core/base/result.h"

namespace urushi {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // unit length, same size as positions
  std::vector<glm::vec2> uvs;      // same size as positions
  std::vector<glm::uvec3> triangles;
};

struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
};

inline std::size_t triangle_count(const Mesh& mesh) {
  return mesh.triangles.size();
}

// Area-weighted smooth normals: each triangle adds its unnormalised cross product to its three vertices, so
// big faces dominate and a degenerate triangle adds nothing. A vertex no valid face touches gets (0, 0, 1).
// Works per index, so vertices duplicated at a crease keep their crease. Resizes normals to fit positions.
void compute_normals(Mesh& mesh);

// Axis-aligned box around the positions; an empty mesh gives a zero box at the origin.
Bounds bounds(const Mesh& mesh);

// Sizes agree, every index is in range, every number is finite. `where` starts the error message, e.g. a
// file name; the message names the first offending element.
Status validate(const Mesh& mesh, std::string_view where = "mesh");

// Applies an affine (or projective: positions are divided by w) transform. Normals go through the inverse
// transpose and are renormalised. A mirroring transform (negative determinant) would turn the mesh inside
// out, so the triangle winding is reversed to keep front faces counter-clockwise from outside.
void transform(Mesh& mesh, const glm::mat4& matrix);

// Appends `other`'s vertices and triangles, offsetting its indices.
void append(Mesh& mesh, const Mesh& other);

// Whether the mesh is a closed, consistently wound surface: every edge, taken by its end positions (vertices
// split at UV seams count as one), is used exactly once in each direction. Only such a mesh may have its back
// faces culled — a single-sided shell (a bowl modelled without thickness) shows its back faces from inside.
bool is_closed(const Mesh& mesh);

}  // namespace urushi
