// The triangle scene the ray tracer queries: every mesh is moved to world space once when it is added, and a
// bounding volume hierarchy is built over all triangles together (one level, no instancing: the exhibit has a
// handful of pieces, and one tree over all of them traverses faster than a tree of trees).
//
// The tree is built as a binary BVH, top-down with the binned surface area heuristic (32 bins per axis,
// leaves of at most 4 triangles), then collapsed into a 4-wide BVH (each node adopts the children of its
// largest interior children until it has four) that is traversed with SIMD box tests, nearest child first.
// The top of the binary tree is split on the calling thread until the pieces are small; those subtrees are
// then built on the pool, each into its own node list, and spliced in a fixed order — so the tree, node for
// node, does not depend on the thread count. Triangles are stored in leaf order and tested one by one
// (triangle.h).
//
// Queries are exact and order-independent: intersect() returns the smallest t, and among triangles hit at the
// same t the one added first (lowest instance, then triangle), so the answer equals a linear scan over all
// triangles whatever the tree. Box tests widen the far distance by 2γ₃ (Ize, "Robust BVH ray traversal",
// JCGT 2013) so that rounding never loses a triangle that touches its box; the triangle test is watertight
// (triangle.h).
//
// Memory: 36 bytes of world-space vertices + 8 of ids per triangle, plus the 128-byte nodes (about one
// per 4.3 triangles: leaves hold 2.2 triangles on average and many nodes have fewer than four children): ~75
// bytes per triangle in all (74.6 on the built-in exhibit; memory_bytes() gives the exact figure). The build
// needs up to ~100 bytes more per triangle while it runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/geometry/mesh.h"
#include "core/raytrace/ray.h"

namespace urushi {

// One node of the 4-wide tree in 128 bytes (two cache lines): its four children's boxes as a structure of
// arrays, so that one 4-lane operation tests a ray against all four (SSE2 on x86-64, NEON on ARM64, both
// baseline: no -march, no dispatch). A child is another node (its index), a leaf — a run of 1 to 4 triangles,
// encoded kBvh4Leaf | (count − 1) << 28 | first — or empty (kBvh4Empty, with an inverted box that no ray
// enters).
struct alignas(64) Bvh4Node {
  float lower_x[4], upper_x[4], lower_y[4], upper_y[4], lower_z[4], upper_z[4];
  std::uint32_t child[4];
  std::uint32_t unused[4];
};
static_assert(sizeof(Bvh4Node) == 128, "two cache lines");
inline constexpr std::uint32_t kBvh4Leaf = 0x80000000u;
inline constexpr std::uint32_t kBvh4Empty = 0xffffffffu;
inline constexpr std::uint32_t kBvh4MaxTriangles = 1u << 28;  // what the leaf encoding can address

class TriangleScene {
 public:
  // Adds the mesh's triangles moved by `model` (positions divided by w, as core/geometry's transform does)
  // and returns the instance id that hits will name; ids count up from 0 in the order of the calls.
  // Invalidates the tree until the next build().
  std::uint32_t add(const Mesh& mesh, const glm::mat4& model);

  void build(ThreadPool& pool);

  // The closest hit in [ray.t_min, ray.t_max]. Needs build().
  bool intersect(const Ray& ray, Hit& hit) const;
  // Whether anything lies in [ray.t_min, ray.t_max]: stops at the first hit found (shadow rays).
  bool occluded(const Ray& ray) const;

  std::size_t triangle_count() const { return triangles_.size(); }
  std::size_t instance_count() const { return instance_starts_.size(); }
  // What the built scene keeps: triangles, ids and nodes.
  std::size_t memory_bytes() const;
  // The tree, root first, for statistics and for tests of its determinism.
  std::span<const Bvh4Node> nodes() const { return nodes_; }
  bool built() const { return built_; }

 private:
  struct Triangle {
    glm::vec3 p0, p1, p2;
  };
  struct Ids {
    std::uint32_t instance, triangle;
  };

  std::vector<Triangle> triangles_;  // in leaf order once built
  std::vector<Ids> ids_;             // beside triangles_
  std::vector<Bvh4Node> nodes_;
  std::vector<std::uint32_t> instance_starts_;
  bool built_ = false;
};

}  // namespace urushi
