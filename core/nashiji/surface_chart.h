// Nashiji over a curved piece, through its UV parameterisation (issue 8: "distributions … over the parametric
// shapes and meshes of the exhibit (through their UV parameterisation)").
//
// The coat is under a millimetre thick and a lacquer piece's curvature radii are centimetres, so the coat is
// treated as a *locally flat shell*: at each point of the piece it is the flat slab of paper §5 laid on the
// tangent plane. The flakes live in one flat 2-D field in *chart coordinates* (s, t) = (u·Lu, v·Lv), metres,
// with Lu and Lv the chart's lengths (below), and z the height in the coat as for the flat panel (flake.h). The
// tracer maps each ray from the tangent plane at its hit into the field with the chart's local Jacobian, and
// the field's answers back (nashiji_tracer.h).
//
// Density per area of the real surface. A patch du dv of the chart is Lu·Lv du dv of field but |∂P/∂u × ∂P/∂v|
// du dv of surface: their ratio, the chart's area ratio j = |∂P/∂u × ∂P/∂v| / (Lu·Lv), varies over a turned
// piece (|∂P/∂u| is 2π times the radius). So the flakes are generated in the field at density ρ·j_max (ρ the
// coat's density per m², j_max the largest j over the chart) and each is then kept with probability j/j_max
// at its centre (a hashed uniform of the flake itself, so the same flake is kept or dropped from whatever
// region it is made): thinning a Poisson process gives the Poisson process of intensity ρ·j per field area,
// which is ρ per area of the real surface. tests/nashiji/curved_test.cpp counts them.
//
// Lu and Lv are the 99th percentiles, by surface area, of |∂P/∂u| and |∂P/∂v| over the triangles (the largest
// lengths but for a few badly mapped slivers), so that field metres are at most about one metre of surface:
// flakes are made at their size in the field, and where the chart is shorter than Lu (a turned piece near its
// axis) they lie narrower on the surface by |∂P/∂u|/Lu in that direction — the rule's known cost
// (docs/nashiji.md measures it on the built-in natsume). Their tilt is drawn from the local shading normal.
//
// Seams and degenerate parts of the chart, the documented rules:
//  - A chart that wraps in u (a turned piece: vertices at u = 0 and u = 1 at the same position) repeats the
//    flakes lying within a flake's reach of one edge beyond the other, so that a flake across the seam is whole
//    from both sides and the seam shows no line.
//  - Where the UV map degenerates (a pole, a triangle of zero UV area) j → 0 and the coat holds no flakes:
//    the clear lacquer and its ground only. Triangles whose UV area is under kMinChartAreaRatio of their
//    surface's (relative to Lu·Lv) are treated so.
//  - Overlapping UV islands share the same flakes (the chart is the map of the mesh, as a texture is).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/geometry/mesh.h"
#include "core/nashiji/coat.h"
#include "core/nashiji/distribution.h"

namespace urushi {

// Below this area ratio j a triangle's chart is taken as degenerate (no flakes; see above).
inline constexpr double kMinChartAreaRatio = 1e-4;
// The side of the grid of j over the unit UV square that flake thinning looks j up in (nearest texel).
inline constexpr int kChartGridSize = 1024;

class SurfaceChart {
 public:
  // The chart of `mesh` placed by `model` (room metres). Errors, prefixed by `where` (the file or piece): a
  // mesh without UVs (none given, or every UV the same point), UVs that are not finite.
  static Result<SurfaceChart> make(const Mesh& mesh, const glm::mat4& model, const std::string& where);

  glm::dvec2 lengths() const { return lengths_; }  // Lu, Lv: the field spans [0, Lu] × [0, Lv]
  bool wraps_u() const { return wraps_u_; }
  double max_area_ratio() const { return j_max_; }
  // j = |∂P/∂u × ∂P/∂v| / (Lu·Lv) at field point (s, t): that of the triangle under it in the UV map, 0 off it.
  double area_ratio(double s, double t) const;
  // ∂P/∂u and ∂P/∂v of triangle i, room space, constant over it; zero where its UV area is degenerate.
  glm::vec3 dp_du(std::size_t i) const { return dp_du_[i]; }
  glm::vec3 dp_dv(std::size_t i) const { return dp_dv_[i]; }

 private:
  SurfaceChart() = default;
  glm::dvec2 lengths_{1.0};
  bool wraps_u_ = false;
  double j_max_ = 0.0;
  std::vector<glm::vec3> dp_du_, dp_dv_;
  std::vector<float> grid_;  // j per texel, kChartGridSize², row 0 at v = 0
};

// The flakes of `coat` over the chart, in field coordinates: generated over [0, Lu) × [0, Lv) at density ρ·j_max,
// thinned by j/j_max, and repeated across a wrapping seam (see the header comment). Deterministic: the same
// flakes in the same order at any thread count.
Result<PieceFlakes> flakes_of_chart(const NashijiCoat& coat, const SurfaceChart& chart,
                                    std::size_t flake_budget = kDefaultFlakeBudget, ThreadPool* pool = nullptr);

// Whether a flake generated at field point `centre` of `layer` survives the chart's thinning: the flake's own
// hashed uniform against j/j_max. Exposed for the tests.
bool kept_by_chart(const SurfaceChart& chart, std::uint64_t seed, std::size_t layer, const glm::vec3& centre);

}  // namespace urushi
