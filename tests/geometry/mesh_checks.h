// Measures and topology checks shared by the geometry tests. Closedness is checked after welding vertices
// by position, because shapes deliberately duplicate vertices at creases and uv seams.
#pragma once

#include <cstddef>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "core/geometry/mesh.h"

namespace urushi {

// For every vertex, the index of the first vertex at exactly the same position.
inline std::vector<unsigned> weld_by_position(const Mesh& mesh) {
  std::map<std::tuple<float, float, float>, unsigned> first;
  std::vector<unsigned> out(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p = mesh.positions[i] + glm::vec3(0.0f);  // -0 -> +0
    out[i] = first.try_emplace({p.x, p.y, p.z}, static_cast<unsigned>(i)).first->second;
  }
  return out;
}

struct EdgeReport {
  std::size_t edges = 0;
  std::size_t open = 0;         // used by one triangle only
  std::size_t overused = 0;     // used by more than two
  std::size_t misoriented = 0;  // used twice in the same direction
  std::size_t collapsed = 0;    // triangles with two corners at one position
  bool closed_manifold() const { return edges > 0 && open == 0 && overused == 0 && misoriented == 0 && collapsed == 0; }
};

inline EdgeReport edge_report(const Mesh& mesh) {
  const std::vector<unsigned> weld = weld_by_position(mesh);
  std::map<std::pair<unsigned, unsigned>, std::pair<int, int>> uses;  // (lo, hi) -> (lo->hi, hi->lo)
  EdgeReport report;
  for (const glm::uvec3& t : mesh.triangles) {
    const unsigned c[3] = {weld[t.x], weld[t.y], weld[t.z]};
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
      ++report.collapsed;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const unsigned a = c[k], b = c[(k + 1) % 3];
      auto& use = uses[{std::min(a, b), std::max(a, b)}];
      (a < b ? use.first : use.second) += 1;
    }
  }
  report.edges = uses.size();
  for (const auto& [edge, use] : uses) {
    const int total = use.first + use.second;
    if (total == 1) ++report.open;
    if (total > 2) ++report.overused;
    if (total == 2 && use.first != 1) ++report.misoriented;
  }
  return report;
}

// Positive for a closed mesh whose triangles are counter-clockwise seen from outside.
inline double signed_volume(const Mesh& mesh) {
  double volume = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return volume;
}

inline double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return area;
}

inline glm::dvec3 face_normal(const Mesh& mesh, const glm::uvec3& t) {
  const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
  return glm::cross(b - a, c - a);
}

inline bool meshes_equal(const Mesh& a, const Mesh& b) {
  return a.positions == b.positions && a.normals == b.normals && a.uvs == b.uvs && a.triangles == b.triangles;
}

}  // namespace urushi
