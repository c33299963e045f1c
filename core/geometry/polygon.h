// Splits one OBJ polygon into triangles. Most polygons are convex (quads from modelling tools) and a fan is
// exact for those, so the fan is the fast path. A concave polygon (an L-shaped panel, a notched rim) is
// projected onto its best-fit plane (Newell's normal, robust for slightly non-planar faces) and ear-clipped
// there. If ear clipping cannot finish — a self-intersecting or degenerate outline has no valid answer — the
// rest is fanned rather than dropped, so no surface silently vanishes. Triangles keep the polygon's winding.
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <vector>

namespace urushi {

// Appends triangles as triples of indices into `corners` (0 .. corners.size() - 1), corners.size() - 2 of
// them for a polygon of three or more corners; nothing for fewer.
void triangulate_polygon(std::span<const glm::vec3> corners, std::vector<glm::uvec3>& triangles);

}  // namespace urushi
