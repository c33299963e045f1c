// The flat faces of a mesh: triangles that lie on one plane and face one way, found by grouping the triangles by
// their plane. A piece marked as a mirror in an exhibit (issue 21, planar reflections) reflects the others in
// its largest flat face that looks up — the tray's floor, a box lid's top — and a piece with none is refused.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "core/geometry/mesh.h"

namespace urushi {

struct FlatRegion {
  glm::vec3 normal{0, 1, 0};  // unit: the side the face looks to
  float offset = 0;           // the plane dot(normal, p) = offset
  double area = 0;            // square metres
  double share = 0;           // of the whole mesh's area
  Bounds bounds;              // of the region's vertices
};

// The flat regions of `mesh` after `model` (placed in the room), largest first. Triangles belong to one region
// when their normals agree within about 0.1° and their planes within 1e-5 of the mesh's size.
std::vector<FlatRegion> flat_regions(const Mesh& mesh, const glm::mat4& model = glm::mat4(1.0f));

// The largest region whose normal is within 60° of `up` and which covers at least `min_share` of the mesh, or
// none.
std::optional<FlatRegion> mirror_face(const std::vector<FlatRegion>& regions, glm::vec3 up, double min_share);

}  // namespace urushi
