// The flakes of a nashiji coat, indexed for rays that cross the coat (paper §5; issue 8's speed goal).
//
// Why not a general BVH. The coat is a slab well under a millimetre thick over a surface centimetres wide, and a
// ray that enters it has been refracted towards the normal (at most 42° from it for n = 1.5), so inside the coat
// it travels at most ~0.9 × the slab's thickness sideways: it meets the flakes of a handful of neighbouring
// places on the surface, never a tree's worth of boxes. So the index is a uniform grid over the surface (x, y of
// the slab frame, flake.h) whose cells are about a flake wide; each cell lists every flake whose footprint
// overlaps it, and a ray walks the cells under its path (a 2-D DDA) from where it comes down (or up) to the
// heights the flakes span to where it leaves them — not through the clear varnish above the flakes — testing the
// cells' flakes and stopping as soon as the next cell starts beyond the nearest hit.
//
// Flakes are tested as thin platelets (superellipsoid.h's intersect_platelet: one plane and one inside test),
// four at a time — each cell keeps its flakes in blocks of four lanes, every quantity of the test precomputed,
// the blocks ordered from the top of the coat down and each knowing the heights it spans, so that a ray skips the
// blocks above or below its own path through the cell, and a ray going down stops at the first block below its
// nearest hit —
// or, with `exact`, one by one as superellipsoids; nashiji.md compares the two. Memory: a 240-byte block per
// four (flake, cell) pairs — a flake overlaps about four cells, and a cell's last block is partly empty — plus
// the flakes themselves (sizeof(Flake)) and 4 bytes per cell; memory_bytes() gives the exact figure.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/nashiji/flake.h"

namespace urushi {

struct FlakeFieldHit {
  float t = 0.0f;
  std::uint32_t flake = 0;             // index into the flakes given to the field
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  // slab frame, unit, facing the ray's origin
  Alloy alloy = Alloy::kGold;          // the flake's, kept in the index: shading needs no trip to the flake list
};

class FlakeField {
 public:
  // `shapes[layer]` are the exponents of each layer's flakes; flakes are in the slab frame (metres).
  FlakeField(std::vector<Flake> flakes, std::span<const FlakeShape> shapes, bool exact = false);

  // The nearest flake the segment origin + t·direction, t in (t_min, t_max], meets (slab frame; direction need
  // not be unit length).
  bool intersect(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max,
                 FlakeFieldHit& hit) const;
  // Whether any flake lies on the segment (shadow rays between flakes and towards the top surface).
  bool occluded(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max) const;

  const std::vector<Flake>& flakes() const { return flakes_; }
  std::size_t memory_bytes() const;
  float cell_size() const { return cell_; }

 private:
  // Four flakes, lane k of each member the k-th: the centre, the normal, and the in-plane axes divided by the
  // half-axes, so that a point's superellipse coordinates are dot(p − c, u) and dot(p − c, v). Empty lanes have
  // a zero normal: their plane is never met.
  struct alignas(16) Block {
    float cx[4], cy[4], cz[4], nx[4], ny[4], nz[4], ux[4], uy[4], uz[4], vx[4], vy[4], vz[4];
    float exponent[4];  // 2 / e2
    std::uint32_t index[4];
    float z_low, z_high;  // the heights the block's four flakes span
    Alloy alloy[4];
    float pad;
  };
  struct RayLanes;  // a ray's origin and direction, each coordinate in all four lanes (flake_field.cpp)
  template <bool kAny>
  bool walk(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max, FlakeFieldHit* hit) const;
  // The nearest hit among a block's flakes in (t_min, best]; updates best and hit: platelets four at a time,
  // or the exact superellipsoids one by one.
  template <bool kAny>
  bool test_block(const Block& b, const RayLanes& ray, float t_min, float& best, FlakeFieldHit& hit) const;
  template <bool kAny>
  bool test_block_exact(const Block& b, const glm::vec3& origin, const glm::vec3& direction, float t_min, float& best,
                        FlakeFieldHit& hit) const;
  bool test_exact(std::uint32_t index, const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max,
                  FlakeFieldHit& hit) const;

  std::vector<Flake> flakes_;
  std::vector<FlakeShape> shapes_;
  std::vector<Block> blocks_;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell c's blocks are blocks_[cell_start_[c] … [c + 1])
  glm::vec2 origin_{0.0f}, corner_{0.0f};  // the grid's lower and upper corners
  float cell_ = 1.0f, inv_cell_ = 1.0f;
  float z_low_ = 0.0f, z_high_ = 0.0f;  // the heights all flakes span: a walk goes only where the ray is in them
  int nx_ = 0, ny_ = 0;
  bool exact_ = false;
};

}  // namespace urushi
