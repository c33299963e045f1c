#include "core/raytrace/bvh.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "core/base/simd.h"
#include "core/raytrace/triangle.h"

namespace urushi {
namespace {

constexpr int kBins = 32;
constexpr std::uint32_t kMaxLeaf = 4;
// SAH costs of one traversal step and one triangle test, relative; leaves are tested one triangle at a time.
constexpr float kTraversalCost = 1.0f;
constexpr float kTriangleCost = 1.0f;
// Past this depth nodes are split at the median, so that the traversal stack (kStackSize) always suffices.
constexpr int kMaxSahDepth = 48;
constexpr int kStackSize = 256;  // ≥ 3 × (kMaxSahDepth + 28) + 1: a 4-wide node pushes at most 3 more
// Subtrees below this many triangles are built as one task each. It depends on the scene only, never on the
// thread count, so that the node order is the same for any pool.
constexpr std::uint32_t kMinTaskTriangles = 1024;
constexpr std::uint32_t kTasksWanted = 64;

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Box {
  glm::vec3 lower{kInf};
  glm::vec3 upper{-kInf};
  void grow(const glm::vec3& p) {
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
  }
  void grow(const Box& b) {
    lower = glm::min(lower, b.lower);
    upper = glm::max(upper, b.upper);
  }
  float half_area() const {
    const glm::vec3 d = upper - lower;
    return d.x < 0.0f ? 0.0f : d.x * d.y + d.y * d.z + d.z * d.x;
  }
};

// The binary tree the builder makes, before it is collapsed: children adjacent (first, first + 1).
struct BinaryNode {
  glm::vec3 lower;
  std::uint32_t first;  // interior: the left child; leaf: the first triangle
  glm::vec3 upper;
  std::uint32_t count;  // 0: interior
};

struct Prim {
  Box box;
  glm::vec3 centre;
};

struct Split {
  int axis = -1;  // -1: no SAH split found
  int bin = 0;    // triangles in bins [0, bin] go left
  float cost = kInf;
};

struct Task {
  std::uint32_t slot, begin, end;
  int depth;
};

class Builder {
 public:
  Builder(const std::vector<Prim>& prims, std::vector<std::uint32_t>& order) : prims_(prims), order_(order) {}

  // Writes the subtree of order_[begin, end) into nodes[slot], appending its descendants to `nodes`; subtrees
  // of at most `defer_below` triangles are not built but listed in `deferred`.
  void build(std::vector<BinaryNode>& nodes, std::uint32_t slot, std::uint32_t begin, std::uint32_t end, int depth,
             std::uint32_t defer_below, std::vector<Task>* deferred) const {
    if (deferred != nullptr && end - begin <= defer_below) {
      deferred->push_back({slot, begin, end, depth});
      return;
    }
    Box box, centres;
    for (std::uint32_t i = begin; i < end; ++i) {
      box.grow(prims_[order_[i]].box);
      centres.grow(prims_[order_[i]].centre);
    }
    const std::uint32_t count = end - begin;
    nodes[slot].lower = box.lower;
    nodes[slot].upper = box.upper;
    if (count == 1) return make_leaf(nodes[slot], begin, count);

    std::uint32_t mid = begin;
    const Split split = depth < kMaxSahDepth ? find_split(begin, end, centres) : Split{};
    if (split.axis >= 0) {
      const float split_cost = kTraversalCost + kTriangleCost * split.cost / box.half_area();
      if (count <= kMaxLeaf && kTriangleCost * static_cast<float>(count) <= split_cost) {
        return make_leaf(nodes[slot], begin, count);
      }
      mid = partition(begin, end, split, centres);
    }
    if (mid == begin || mid == end) {
      // All centres in one bin (or no SAH split wanted): small enough for a leaf, or halved in order.
      if (count <= kMaxLeaf) return make_leaf(nodes[slot], begin, count);
      mid = begin + count / 2;
    }
    const auto left = static_cast<std::uint32_t>(nodes.size());
    nodes[slot].first = left;
    nodes[slot].count = 0;
    nodes.resize(nodes.size() + 2);
    build(nodes, left, begin, mid, depth + 1, defer_below, deferred);
    build(nodes, left + 1, mid, end, depth + 1, defer_below, deferred);
  }

 private:
  static void make_leaf(BinaryNode& node, std::uint32_t begin, std::uint32_t count) {
    node.first = begin;
    node.count = count;
  }

  static int bin_of(float c, float lower, float scale) {
    return std::min(kBins - 1, static_cast<int>((c - lower) * scale));
  }
  static float bin_scale(const Box& centres, int axis) {
    const float extent = centres.upper[axis] - centres.lower[axis];
    return extent > 0.0f ? static_cast<float>(kBins) / extent : 0.0f;
  }

  // The cheapest split between bins on any axis, by Σ half-area × count; ties go to the lower axis and bin.
  Split find_split(std::uint32_t begin, std::uint32_t end, const Box& centres) const {
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float scale = bin_scale(centres, axis);
      if (scale == 0.0f) continue;
      std::array<Box, kBins> boxes;
      std::array<std::uint32_t, kBins> counts{};
      for (std::uint32_t i = begin; i < end; ++i) {
        const Prim& p = prims_[order_[i]];
        const int b = bin_of(p.centre[axis], centres.lower[axis], scale);
        boxes[b].grow(p.box);
        ++counts[b];
      }
      std::array<float, kBins> right_cost{};
      Box right;
      std::uint32_t right_count = 0;
      for (int b = kBins - 1; b > 0; --b) {
        right.grow(boxes[b]);
        right_count += counts[b];
        right_cost[b] = right.half_area() * static_cast<float>(right_count);
      }
      Box left;
      std::uint32_t left_count = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        left.grow(boxes[b]);
        left_count += counts[b];
        if (left_count == 0 || left_count == end - begin) continue;
        const float cost = left.half_area() * static_cast<float>(left_count) + right_cost[b + 1];
        if (cost < best.cost) best = {axis, b, cost};
      }
    }
    return best;
  }

  std::uint32_t partition(std::uint32_t begin, std::uint32_t end, const Split& split, const Box& centres) const {
    const float scale = bin_scale(centres, split.axis);
    const float lower = centres.lower[split.axis];
    auto* first = order_.data() + begin;
    auto* middle = std::partition(first, order_.data() + end, [&](std::uint32_t i) {
      return bin_of(prims_[i].centre[split.axis], lower, scale) <= split.bin;
    });
    return begin + static_cast<std::uint32_t>(middle - first);
  }

  const std::vector<Prim>& prims_;
  std::vector<std::uint32_t>& order_;
};

using simd::f32x4;
using simd::i32x4;

f32x4 min4(f32x4 a, f32x4 b) {
  return a < b ? a : b;
}
f32x4 max4(f32x4 a, f32x4 b) {
  return a > b ? a : b;
}

// The ray's slab test against a node's four child boxes, with the far distances widened by 2γ₃ = 6u/(1 − 3u)
// (u = 2⁻²⁴): the three roundings of (bound − origin)·(1/direction) cannot make a box the ray touches look
// missed. The near and far slab of each axis are picked by the direction's sign once per ray, which also
// makes the inverted boxes of empty children come out missed (near = +∞, far = −∞).
struct BoxRay {
  f32x4 origin[3], inverse[3];
  std::size_t near[3], far[3];  // byte offsets of the near and far slab's array in a Bvh4Node
  float t_min;

  explicit BoxRay(const Ray& ray) : t_min(ray.t_min) {
    static_assert(offsetof(Bvh4Node, upper_x) == 16 && offsetof(Bvh4Node, lower_y) == 32 &&
                  offsetof(Bvh4Node, lower_z) == 64);
    for (int a = 0; a < 3; ++a) {
      // A zero component would give 0·∞ = NaN on a slab through the origin; ±1e-30 gives ±1e30 instead, exact
      // for any scene that is not 1e-30 m wide.
      const float d = ray.direction[a];
      const float inv = 1.0f / (std::abs(d) < 1e-30f ? std::copysign(1e-30f, d) : d);
      origin[a] = f32x4{} + ray.origin[a];
      inverse[a] = f32x4{} + inv;
      near[a] = 32 * static_cast<std::size_t>(a) + (inv >= 0.0f ? 0 : 16);
      far[a] = near[a] ^ 16;
    }
  }

  // Bit k set when child k's box meets [t_min, t_max]; t_near gets the entry distances.
  int hits(const Bvh4Node& node, float t_max, f32x4& t_near) const {
    const char* base = reinterpret_cast<const char*>(&node);
    auto slab = [&](std::size_t offset, int a) {
      f32x4 v;
      std::memcpy(&v, base + offset, sizeof v);
      return (v - origin[a]) * inverse[a];
    };
    const f32x4 t0 = max4(max4(slab(near[0], 0), slab(near[1], 1)), max4(slab(near[2], 2), f32x4{} + t_min));
    const f32x4 t1 = min4(min4(slab(far[0], 0), slab(far[1], 1)), min4(slab(far[2], 2), f32x4{} + t_max));
    t_near = t0;
    return simd::lane_bits(t0 <= t1 * 1.0000003576f);
  }
};

// The binary tree as 4-wide nodes, in depth-first order from the root.
class Collapser {
 public:
  Collapser(const std::vector<BinaryNode>& binary, std::vector<Bvh4Node>& out) : binary_(binary), out_(out) {}

  std::uint32_t collapse(std::uint32_t b) {
    std::array<std::uint32_t, 4> children{};
    int count = 0;
    if (binary_[b].count > 0) {
      children[count++] = b;  // a root that is a leaf
    } else {
      children[count++] = binary_[b].first;
      children[count++] = binary_[b].first + 1;
    }
    // Open the interior child with the largest box until there are four: big boxes are the ones rays enter.
    while (count < 4) {
      int open = -1;
      float area = -1.0f;
      for (int k = 0; k < count; ++k) {
        const BinaryNode& c = binary_[children[k]];
        if (c.count > 0) continue;
        Box box{c.lower, c.upper};
        if (box.half_area() > area) {
          area = box.half_area();
          open = k;
        }
      }
      if (open < 0) break;
      const std::uint32_t first = binary_[children[open]].first;
      for (int k = count; k > open + 1; --k) children[k] = children[k - 1];
      children[open] = first;
      children[open + 1] = first + 1;
      ++count;
    }
    const auto index = static_cast<std::uint32_t>(out_.size());
    out_.emplace_back();
    std::array<std::uint32_t, 4> links;
    for (int k = 0; k < 4; ++k) {
      if (k >= count) {
        links[k] = kBvh4Empty;
        continue;
      }
      const BinaryNode& c = binary_[children[k]];
      links[k] = c.count > 0 ? kBvh4Leaf | (c.count - 1) << 28 | c.first : collapse(children[k]);
    }
    Bvh4Node& node = out_[index];
    for (int k = 0; k < 4; ++k) {
      const bool used = k < count;
      const BinaryNode& c = binary_[children[used ? k : 0]];
      node.lower_x[k] = used ? c.lower.x : kInf;
      node.lower_y[k] = used ? c.lower.y : kInf;
      node.lower_z[k] = used ? c.lower.z : kInf;
      node.upper_x[k] = used ? c.upper.x : -kInf;
      node.upper_y[k] = used ? c.upper.y : -kInf;
      node.upper_z[k] = used ? c.upper.z : -kInf;
      node.child[k] = links[k];
      node.unused[k] = 0;
    }
    return index;
  }

 private:
  const std::vector<BinaryNode>& binary_;
  std::vector<Bvh4Node>& out_;
};

constexpr std::uint32_t kNoHit = std::numeric_limits<std::uint32_t>::max();

}  // namespace

std::uint32_t TriangleScene::add(const Mesh& mesh, const glm::mat4& model) {
  const auto instance = static_cast<std::uint32_t>(instance_starts_.size());
  instance_starts_.push_back(static_cast<std::uint32_t>(triangles_.size()));
  std::vector<glm::vec3> world(mesh.positions.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    const glm::vec4 p = model * glm::vec4(mesh.positions[i], 1.0f);
    world[i] = glm::vec3(p) / p.w;
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3& tri = mesh.triangles[t];
    triangles_.push_back({world[tri.x], world[tri.y], world[tri.z]});
    ids_.push_back({instance, static_cast<std::uint32_t>(t)});
  }
  built_ = false;
  return instance;
}

void TriangleScene::build(ThreadPool& pool) {
  const auto n = static_cast<std::uint32_t>(triangles_.size());
  // A scene built before is in leaf order: start again from the order of add(), so that the tree depends only
  // on what was added, not on earlier builds.
  {
    std::vector<Triangle> triangles(n);
    std::vector<Ids> ids(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t original = instance_starts_[ids_[k].instance] + ids_[k].triangle;
      triangles[original] = triangles_[k];
      ids[original] = ids_[k];
    }
    triangles_ = std::move(triangles);
    ids_ = std::move(ids);
  }
  nodes_.clear();
  built_ = true;
  if (n == 0) return;
  assert(n <= kBvh4MaxTriangles);

  std::vector<Prim> prims(n);
  pool.parallel_for((n + 4095) / 4096, [&](std::size_t chunk, unsigned) {
    const std::uint32_t end = std::min<std::uint32_t>(n, static_cast<std::uint32_t>(chunk + 1) * 4096);
    for (auto i = static_cast<std::uint32_t>(chunk) * 4096; i < end; ++i) {
      Box box;
      box.grow(triangles_[i].p0);
      box.grow(triangles_[i].p1);
      box.grow(triangles_[i].p2);
      prims[i] = {box, (box.lower + box.upper) * 0.5f};
    }
  });
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;

  const Builder builder(prims, order);
  const std::uint32_t defer_below = std::max(kMinTaskTriangles, n / kTasksWanted);
  std::vector<Task> tasks;
  std::vector<BinaryNode> binary;
  binary.reserve(n);
  binary.resize(1);
  builder.build(binary, 0, 0, n, 0, defer_below, &tasks);

  std::vector<std::vector<BinaryNode>> subtrees(tasks.size());
  pool.parallel_for(tasks.size(), [&](std::size_t i, unsigned) {
    const Task& task = tasks[i];
    subtrees[i].reserve(task.end - task.begin);
    subtrees[i].resize(1);
    builder.build(subtrees[i], 0, task.begin, task.end, task.depth, 0, nullptr);
  });
  // Splice in task order: a subtree's root goes to the slot reserved for it, the rest are appended and their
  // child indices moved by the same offset.
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const std::vector<BinaryNode>& sub = subtrees[i];
    const auto base = static_cast<std::uint32_t>(binary.size()) - 1;  // local index k ≥ 1 goes to base + k
    auto relocate = [base](BinaryNode node) {
      if (node.count == 0) node.first += base;
      return node;
    };
    binary[tasks[i].slot] = relocate(sub[0]);
    for (std::size_t k = 1; k < sub.size(); ++k) binary.push_back(relocate(sub[k]));
  }
  nodes_.reserve(binary.size() / 3 + 1);
  Collapser(binary, nodes_).collapse(0);
  nodes_.shrink_to_fit();
  // Freed before the triangles are copied into leaf order, to keep the build's peak memory down.
  std::vector<BinaryNode>().swap(binary);
  std::vector<std::vector<BinaryNode>>().swap(subtrees);
  std::vector<Prim>().swap(prims);

  std::vector<Triangle> triangles(n);
  std::vector<Ids> ids(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    triangles[k] = triangles_[order[k]];
    ids[k] = ids_[order[k]];
  }
  triangles_ = std::move(triangles);
  ids_ = std::move(ids);
}

bool TriangleScene::intersect(const Ray& ray, Hit& hit) const {
  assert(built_);
  if (nodes_.empty()) return false;
  const ShearedRay sheared(ray);
  const BoxRay box_ray(ray);
  float best_t = ray.t_max;
  std::uint32_t best = kNoHit;
  float best_b1 = 0.0f, best_b2 = 0.0f;

  struct Entry {
    std::uint32_t link;  // a Bvh4Node index or a leaf
    float t_near;
  };
  std::array<Entry, kStackSize> stack;
  int top = 0;
  stack[top++] = {0, ray.t_min};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t_near > best_t) continue;  // a closer hit was found since it was pushed
    if ((entry.link & kBvh4Leaf) == 0) {
      const Bvh4Node& node = nodes_[entry.link];
      f32x4 t_near;
      int mask = box_ray.hits(node, best_t, t_near);
      // Push the children hit, farthest first, so that the nearest is visited next.
      const int first_top = top;
      while (mask != 0) {
        const int k = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        Entry e{node.child[k], t_near[k]};
        int i = top++;
        for (; i > first_top && stack[i - 1].t_near < e.t_near; --i) stack[i] = stack[i - 1];
        stack[i] = e;
      }
      continue;
    }
    const std::uint32_t first = entry.link & (kBvh4MaxTriangles - 1);
    const std::uint32_t end = first + ((entry.link >> 28) & 3u) + 1;
    for (std::uint32_t k = first; k < end; ++k) {
      const Triangle& tri = triangles_[k];
      TriangleHit h;
      if (!intersect_triangle(sheared, tri.p0, tri.p1, tri.p2, best_t, h)) continue;
      // Equal t: the earlier-added triangle wins, as in a linear scan, whatever order the tree visits them
      // in.
      if (best == kNoHit || h.t < best_t || ids_[k].instance < ids_[best].instance ||
          (ids_[k].instance == ids_[best].instance && ids_[k].triangle < ids_[best].triangle)) {
        best = k;
        best_t = h.t;
        best_b1 = h.b1;
        best_b2 = h.b2;
      }
    }
  }
  if (best == kNoHit) return false;
  hit = {best_t, ids_[best].instance, ids_[best].triangle, best_b1, best_b2};
  return true;
}

bool TriangleScene::occluded(const Ray& ray) const {
  assert(built_);
  if (nodes_.empty()) return false;
  const ShearedRay sheared(ray);
  const BoxRay box_ray(ray);
  std::array<std::uint32_t, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t link = stack[--top];
    if ((link & kBvh4Leaf) == 0) {
      const Bvh4Node& node = nodes_[link];
      f32x4 t_near;
      int mask = box_ray.hits(node, ray.t_max, t_near);
      while (mask != 0) {
        const int k = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        stack[top++] = node.child[k];
      }
      continue;
    }
    const std::uint32_t first = link & (kBvh4MaxTriangles - 1);
    const std::uint32_t end = first + ((link >> 28) & 3u) + 1;
    for (std::uint32_t k = first; k < end; ++k) {
      const Triangle& tri = triangles_[k];
      TriangleHit h;
      if (intersect_triangle(sheared, tri.p0, tri.p1, tri.p2, ray.t_max, h)) return true;
    }
  }
  return false;
}

std::size_t TriangleScene::memory_bytes() const {
  return triangles_.capacity() * sizeof(Triangle) + ids_.capacity() * sizeof(Ids) +
         nodes_.capacity() * sizeof(Bvh4Node) + instance_starts_.capacity() * sizeof(std::uint32_t);
}

}  // namespace urushi
