// The paper's BRDF table (§3.1, Fig. 3): an isotropic BRDF tabulated in a spherical coordinate system whose
// polar axis is the specular direction s = mirror(ωi), so that the sharp peak of a directional-diffuse BRDF
// sits at the pole, where the grid is dense:
//
//   f(ψi; θ, φ)   ψi  the incidence angle of ωi from the normal n,
//                 θ   the angle between ωo and s,
//                 φ   the azimuth of ωo about s, measured from t = the component of n perpendicular to s
//                     (normalised): φ = 0 leans from s towards the normal, φ = π towards the horizon on the
//                     far side; b = s × t is perpendicular to the plane of incidence. An isotropic BRDF is
//                     symmetric about the plane of incidence, f(ψ; θ, φ) = f(ψ; θ, −φ), so φ is folded to
//                     [0, π]. At ψi = 0, t is the direction of ωi's (vanishing) horizontal part, or x; f does
//                     not depend on φ there.
//
// The grid: ψ_j uniform on [0, π/2], either at the centres of Nψ equal cells, (j + ½)·90°/Nψ, or with nodes
// on both ends, j·90°/(Nψ − 1); θ_k = θmax·(k/(Nθ−1))^γ graded towards the pole (γ = 1 uniform), constant
// past θmax; φ_l uniform on [0, π]. tabulate() chooses Nψ, Nθ, Nφ, γ and the ψ placement within a budget of
// entries by the error on the training directions of table_error.h (disjoint from the validation directions
// of every report). Centred ψ nodes never sample grazing incidence itself, where Cook–Torrance's V-cavity
// model diverges as 1/cos²ψ at the specular direction; nodes on the ends cover ψ near 0 and 90° better for
// the Lafortune lobes.
//
// Nodes below the horizon. The BRDF is zero below the horizon by convention, but a zero node would drag the
// interpolated values of the cells that straddle the horizon towards zero, where the true BRDF is not. A node
// whose ωo is below the horizon holds instead the value at the same (θ, φ) and the largest incidence ψ* < ψ
// at which that ωo is still (just) above it — the lobe's own continuation, since in the specular frame the
// lobe hardly changes shape with ψ. Nodes that no incidence shows (θ > π/2 on the far side) hold the value at
// the nearest direction just above the horizon (z = kHorizonZ). Measured on gold-metallic-paint2 at 5000
// entries, validation RMS / max: 0.07 % / 0.7 % this way, 4 % / 250 % with every node moved to its nearest
// direction above the horizon (at grazing ψ that direction is near s, so the peak leaks into the cells of the
// next ψ row), and worse still moving nodes along their meridian of constant φ (the peak leaks across φ).
//
// Interpolation (TableGrid below) is tensor-product Catmull–Rom in the graded coordinates — cubic in k, not
// in θ — on log(f + ε): docs/brdf.md "Table accuracy" has the measurements behind that default (a lobe is
// close to a Gaussian in θ, whose log is a parabola; linear values overshoot in the tails between nodes, and
// multilinear lookups flatten the peak). Every lookup is clamped to ≥ 0 and finite.
//
// The comparison tables (comparison_tables.h) are the same TableGrid with other coordinates.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/base/simd.h"
#include "core/brdf/brdf.h"
#include "core/brdf/table_error.h"

namespace urushi {

// Directions this close to the horizon (ω·n = kHorizonZ) stand in for the nodes below it.
inline constexpr float kHorizonZ = 1e-3f;

enum class Interpolation { kMultilinear, kCubic };  // cubic = Catmull–Rom, C1, in each axis's graded index
enum class ValueSpace { kLinear, kLog };  // interpolate f, or log(f + ε) with ε = 1e-6 of the top entry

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
  kPole,  // the lower end is the pole of a polar angle whose azimuth is axis 2 (uniform on [0, π], folded):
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
  std::vector<Rgb> entries_;  // f at the nodes, as tabulated and stored in files
  Rgb value_of(simd::f32x4 sum) const;  // f from an interpolated sum of stored values
  // What is interpolated: f, or log(f + ε), as four floats per node (RGB and a zero), so that a tap is one
  // vector multiply-add (core/base/simd.h). Released
  // once padded_ below holds the values.
  std::vector<simd::f32x4> stored_;
  // The same nodes with kGhosts more before and after each axis, holding the nodes that the axes' ends
  // (AxisEnd, across the pole with the azimuth turned) make of them: a cubic lookup then reads a 4×4×4 block
  // at fixed strides, nothing to resolve per tap — the same values summed in the same order as from stored_.
  // Empty unless the lookup is cubic with at least two nodes on every axis.
  static constexpr int kGhosts = 2;
  std::vector<simd::f32x4> padded_;
  int padded1_ = 0, padded2_ = 0;  // padded node counts of axes 1 and 2
  // The axes as the padded lookup finds its taps, all three at once in the lanes of a vector (lane a: axis a, lane
  // 3 a copy of axis 2): GradedAxis::position's arithmetic lane by lane.
  struct CubicAxes {
    float lo[4], span[4], count[4], last[4], inverse_grading[4];  // span = hi − lo, last = count − 1
    std::int32_t last_cell[4], centred[4], graded[4];  // count − 2; −1 (true) or 0
    bool any_graded = false;
  };
  CubicAxes cubic_{};
  Rgb epsilon_{0.0f};
};

// The source at every node of `shape`; `node_pair(x0, x1, x2)` gives the directions of the node at those
// coordinates, which are moved to the nearest direction just above the horizon where they lie below it.
std::vector<Rgb> sample_grid(const GridShape& shape, const Brdf& source,
                             const std::function<DirectionPair(float, float, float)>& node_pair);

// The node counts that the budget searches of tabulate() try for all but one axis (which takes what the
// budget leaves), a roughly geometric series.
std::span<const int> candidate_counts();

// The search behind every tabulate(): which candidate shape gives the table with the lowest RMS relative
// error on the training directions (table_error.h). rank() measures candidates on a coarse training set
// (kCoarseTrainingPairsPerIncidence); choose() ranks them so and measures the kFinalists best again on the
// full one. Ties go to the earlier candidate, so the choice is deterministic.
inline constexpr int kCoarseTrainingPairsPerIncidence = 80;
inline constexpr int kFinalists = 8;
using TableCoordinates =
    std::function<glm::vec3(const DirectionPair&)>;  // a pair's coordinates in the axes' units
using NodeDirections =
    std::function<DirectionPair(float, float, float)>;  // a node's directions (sample_grid)

class GridSearch {
 public:
  GridSearch(const Brdf& source, TableOptions options, TableCoordinates coordinates,
             NodeDirections node_pair);
  ~GridSearch();
  GridSearch(const GridSearch&) = delete;
  GridSearch& operator=(const GridSearch&) = delete;

  // (coarse RMS, index into shapes) of every candidate, best first.
  std::vector<std::pair<double, std::size_t>> rank(std::span<const GridShape> shapes) const;
  // The index of the best candidate.
  std::size_t choose(std::span<const GridShape> shapes) const;

 private:
  struct Pass;
  double score(const Pass& pass, const GridShape& shape) const;

  const Brdf& source_;
  TableOptions options_;
  NodeDirections node_pair_;
  std::unique_ptr<Pass> coarse_, full_;
};

// Coordinates of the specular frame (above) of a pair of directions above the horizon.
struct SpecularFrameCoordinates {
  float psi;    // ψi, [0, π/2]
  float theta;  // θ, [0, π]
  float phi;    // φ folded, [0, π]
};
SpecularFrameCoordinates specular_frame_coordinates(const glm::vec3& wi, const glm::vec3& wo);

// The pair with those coordinates, ωi in the xz-plane (azimuth 0). ωo may be below the horizon.
DirectionPair specular_frame_directions(float psi, float theta, float phi);
// The directions at which a node of the table is evaluated: its own, or, when ωo is below the horizon, the
// same (θ, φ) at the largest incidence ψ* < ψ that still shows it (ωo just above the horizon); see the header
// comment.
DirectionPair specular_frame_node_pair(float psi, float theta, float phi);

struct SpecularFrameLayout {
  int n_psi = 8;
  int n_theta = 16;
  int n_phi = 4;
  float theta_max = 3.14159265f;  // θ of the last node; the table is constant in θ beyond it
  float theta_grading = 2.0f;     // γ
  bool psi_centred = true;  // ψ nodes at cell centres, (j + ½)·90°/Nψ, or on both ends, j·90°/(Nψ − 1)
  TableOptions options;
  int entries() const { return n_psi * n_theta * n_phi; }
};

class SpecularFrameTable final : public Brdf {
 public:
  // Tabulates `source` on the layout's nodes.
  static SpecularFrameTable build(const Brdf& source, const SpecularFrameLayout& layout);
  // A table from stored entries (ψ-major, then θ, then φ fastest), as read_table() makes them.
  SpecularFrameTable(const SpecularFrameLayout& layout, std::vector<Rgb> entries, std::string source_name);

  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override;

  const SpecularFrameLayout& layout() const { return layout_; }
  const std::string& source_name() const { return source_name_; }
  const std::vector<Rgb>& entries() const { return grid_.entries(); }
  Rgb entry(int i_psi, int i_theta, int i_phi) const { return entries()[grid_.index(i_psi, i_theta, i_phi)]; }
  // The coordinates (ψ, θ, φ) of a node, as the axes define them (before any move above the horizon).
  SpecularFrameCoordinates node(int i_psi, int i_theta, int i_phi) const;
  // The directions at which the node's entry was evaluated: the node's own, or the nearest above the horizon.
  DirectionPair node_directions(int i_psi, int i_theta, int i_phi) const;

  static GridShape grid_shape(const SpecularFrameLayout& layout);

 private:
  SpecularFrameLayout layout_;
  TableGrid grid_;
  std::string source_name_;
};

// The best specular-frame table of at most `budget` RGB entries (16 ≤ budget ≤ 10^6), by RMS relative error
// on the training directions (GridSearch): every Nψ and Nφ of candidate_counts() with Nθ what the budget
// leaves (at least 3), ranked at γ ∈ {1, 2.5} with ψ centred or on the ends; then γ ∈ {1, 1.5, 2, 2.5, 3, 4}
// for the six best splits. θmax = π/2 (docs/brdf.md says why).
Result<SpecularFrameTable> tabulate(const Brdf& source, int budget, TableOptions options = {});

// The table file (docs/brdf.md "Table file format"): text, first line "urushi-specular-frame-table 1".
inline constexpr std::string_view kTableMagic = "urushi-specular-frame-table";
inline constexpr int kTableVersion = 1;

// Written atomically (core/base/atomic_file.h); entries round-trip bit-exactly.
Status write_table(const std::filesystem::path& path, const SpecularFrameTable& table);
// Errors are one line, "path:line: problem".
Result<SpecularFrameTable> read_table(const std::filesystem::path& path);
// Whether `bytes` begin like a table file (the magic word), for load_brdf() to tell tables from other files.
bool looks_like_table(std::span<const std::byte> bytes);

}  // namespace urushi
