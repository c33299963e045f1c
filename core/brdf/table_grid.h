// The grid interpolator behind every BRDF table (the specular-frame table of §3.1 and its two foils): RGB
// values at the nodes of three graded axes, axis 2 varying fastest, looked up at any point between them.
//
// An axis holds `count` nodes on [lo, hi], graded as u^grading so that nodes crowd towards lo (the pole of a
// polar angle, where a lobe is sharp), either on both ends or at the centres of equal cells. Past its ends an
// axis clamps, mirrors (f even about an azimuth of 0 or π, or about ψ = 0) or crosses a pole, where the
// azimuth of axis 2 turns by π (AxisEnd). A lookup is tensor-product Catmull–Rom in the graded coordinates —
// cubic in the node index, not in the angle — or multilinear, on log(f + ε) or on f itself; docs/brdf.md
// "Table accuracy" has the measurements behind the default, cubic on log f (a lobe is close to a Gaussian in
// θ, whose log is a parabola; linear values overshoot in the tails between nodes, and multilinear lookups
// flatten the peak). Every lookup is clamped to ≥ 0 and finite.
//
// The cubic lookup runs on a padded copy of the values: kGhosts more nodes before and after each axis hold
// what the axis's ends make of the nodes, so a lookup reads one 4×4×4 block at fixed strides with the three
// axes' taps computed at once in the lanes of a vector (core/base/simd.h), nothing resolved per tap. The
// general path (multilinear lookups, or an axis of a single node) resolves each tap as it goes; on a cubic
// lookup it would sum the same taps in the same order as the padded block, so the two give the same bits.
//
// Nodes below the horizon. A BRDF is zero below the horizon by convention, but a zero node would drag the
// cells that straddle the horizon towards zero, where the true BRDF is not. sample_grid() therefore evaluates
// a node whose directions lie below the horizon at the nearest direction just above it (z = kHorizonZ); a
// table may first move such a node somewhere better along its own coordinates (specular_frame_table.h).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/base/simd.h"
#include "core/brdf/brdf.h"
#include "core/brdf/table_error.h"  // DirectionPair

namespace urushi {

// Directions this close to the horizon (ω·n = kHorizonZ) stand in for the nodes below it.
inline constexpr float kHorizonZ = 1e-3f;

enum class Interpolation { kMultilinear, kCubic };  // cubic = Catmull–Rom, C1, in each axis's graded index
enum class ValueSpace { kLinear, kLog };            // interpolate f, or log(f + ε) with ε = 1e-6 of the top entry

struct TableOptions {
  Interpolation interpolation = Interpolation::kCubic;
  ValueSpace values = ValueSpace::kLog;
};

// One axis: `count` nodes on [lo, hi], node k at lo + (hi − lo)·u_k^grading with u_k = k/(count − 1) — nodes
// on both ends — or, `centred`, u_k = (k + ½)/count, the centres of `count` equal cells as MERL's bins are.
// One node (at lo, or at the middle when centred) makes the table constant along the axis.
struct GradedAxis {
  int count = 1;
  float lo = 0.0f;
  float hi = 1.0f;
  float grading = 1.0f;
  bool centred = false;

  float node(int k) const;
  float position(float x) const;  // continuous node index of x, clamped to [0, count − 1]; NaN → 0
};

// What a cubic lookup finds past an end of an axis.
enum class AxisEnd {
  kClamp,   // the end node repeats
  kMirror,  // f is even about the end node: an azimuth at 0 or π, ψ at 0 (ψ → −ψ is ωi turned by π)
  kPole,    // the lower end is the pole of a polar angle whose azimuth is axis 2 (uniform on [0, π], folded):
            // crossing the pole at azimuth φ arrives at azimuth π − φ
};

struct GridShape {
  std::array<GradedAxis, 3> axes;
  std::array<AxisEnd, 3> lower{AxisEnd::kClamp, AxisEnd::kClamp, AxisEnd::kClamp};
  std::array<AxisEnd, 3> upper{AxisEnd::kClamp, AxisEnd::kClamp, AxisEnd::kClamp};
  int entries() const { return axes[0].count * axes[1].count * axes[2].count; }
};

// Three-dimensional table of RGB entries, axis 2 varying fastest, interpolated as TableOptions says.
class TableGrid {
 public:
  TableGrid() = default;
  TableGrid(const GridShape& shape, TableOptions options, std::vector<Rgb> entries);

  Rgb lookup(float x0, float x1, float x2) const;  // coordinates in the axes' own units
  const GridShape& shape() const { return shape_; }
  TableOptions options() const { return options_; }
  const std::vector<Rgb>& entries() const { return entries_; }
  std::size_t index(int i0, int i1, int i2) const {
    return (static_cast<std::size_t>(i0) * shape_.axes[1].count + i1) * shape_.axes[2].count + i2;
  }

 private:
  GridShape shape_;
  TableOptions options_;
  std::vector<Rgb> entries_;            // f at the nodes, as tabulated and stored in files
  Rgb value_of(simd::f32x4 sum) const;  // f from an interpolated sum of stored values
  // What is interpolated: f, or log(f + ε), as four floats per node (RGB and a zero), so that a tap is one
  // vector multiply-add. Released once padded_ below holds the values.
  std::vector<simd::f32x4> stored_;
  // The same nodes with kGhosts more before and after each axis, holding the nodes that the axes' ends
  // (AxisEnd, across the pole with the azimuth turned) make of them: a cubic lookup then reads a 4×4×4 block
  // at fixed strides, nothing to resolve per tap — the same values summed in the same order as from stored_.
  // Empty unless the lookup is cubic with at least two nodes on every axis.
  static constexpr int kGhosts = 2;
  std::vector<simd::f32x4> padded_;
  int padded1_ = 0, padded2_ = 0;  // padded node counts of axes 1 and 2
  // The axes as the padded lookup finds its taps, all three at once in the lanes of a vector (lane a: axis a,
  // lane 3 a copy of axis 2): GradedAxis::position's arithmetic lane by lane.
  struct CubicAxes {
    float lo[4], span[4], count[4], last[4], inverse_grading[4];  // span = hi − lo, last = count − 1
    std::int32_t last_cell[4], centred[4], graded[4];             // count − 2; −1 (true) or 0
    bool any_graded = false;
  };
  CubicAxes cubic_{};
  Rgb epsilon_{0.0f};
};

// The direction just above the horizon nearest to ω (ω itself when it is above): what a node below the
// horizon holds instead of the zero of the convention.
glm::vec3 lift_above_horizon(const glm::vec3& w);

// The source at every node of `shape`; `node_pair(x0, x1, x2)` gives the directions of the node at those
// coordinates, which are moved to the nearest direction just above the horizon where they lie below it.
std::vector<Rgb> sample_grid(const GridShape& shape, const Brdf& source,
                             const std::function<DirectionPair(float, float, float)>& node_pair);

}  // namespace urushi
